"""kinsym's one Markdown table writer.

Every Markdown table (the report, the design summary, the benchmarks) goes
through :func:`table`: cells are escaped once
(:func:`cell`), columns aligned by a one-letter spec, and a cell that is
already Markdown (a link, a verdict span) is passed with :class:`Raw`.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

__all__ = ["Raw", "cell", "table"]


class Raw(str):
    """Cell text that is already Markdown: written as is, never escaped."""


def cell(text) -> str:
    """Escape what would break a Markdown table cell or start emphasis; a
    :class:`Raw` value only loses its line breaks."""
    flat = " ".join(str(text).split())
    if isinstance(text, Raw):
        return flat
    return (flat.replace("\\", "\\\\").replace("|", "\\|").replace("*", "\\*")
            .replace("<", "&lt;").replace(">", "&gt;"))


_ALIGN = {"l": "---", "r": "---:", "c": ":---:"}


def table(header: Sequence[str], rows: Iterable[Sequence], align: str = ""
          ) -> list[str]:
    """Lines of a Markdown table. ``align``: one of l, r, c per column
    (default left); every row must have one cell per column."""
    n = len(header)
    align = align or "l" * n
    if len(align) != n or set(align) - set(_ALIGN):
        raise ValueError(f"align={align!r}: one of l, r, c per column ({n})")
    out = ["| " + " | ".join(cell(h) for h in header) + " |",
           "|" + "|".join(_ALIGN[a] for a in align) + "|"]
    for r in rows:
        r = list(r)
        if len(r) != n:
            raise ValueError(f"row {r!r} has {len(r)} cells; the header has {n}")
        out.append("| " + " | ".join(cell(c) for c in r) + " |")
    return out
