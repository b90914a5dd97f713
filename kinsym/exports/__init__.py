"""The files a design is written to (Markdown, JSON, CSV, PNG, SVG, GIF): a
face above plotting, which draws the figures; the domain below never imports
it. ``kinsym design --out`` writes them.

>>> from kinsym.exports.design import FILES
>>> FILES[0]
'design.md'
"""

__all__: list[str] = []
