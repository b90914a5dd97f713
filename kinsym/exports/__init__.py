"""The file faces of the domain: the ``kinsym design`` and ``kinsym chart``
subcommands and the files they write (Markdown, JSON, CSV, PNG, SVG, GIF).

They sit above plotting, which draws their figures; the domain below never
imports them.

>>> from kinsym.exports.design import FILES
>>> FILES[0]
'design.md'
"""

__all__: list[str] = []
