"""Report-only records (figures, kinsym-only tables); the side-by-side
records (:class:`Comparison`, :class:`Erratum`, the verdict rule) are data of
the domain and live in :mod:`kinsym.paper.records`."""

from __future__ import annotations

from dataclasses import dataclass

from kinsym.paper.records import (
    CLOSE_REL,
    KINDS,
    Comparison,
    Erratum,
    half_unit,
    verdict,
)

__all__ = ["CLOSE_REL", "KINDS", "Comparison", "Erratum", "Figure", "Table",
           "half_unit", "verdict"]


@dataclass
class Figure:
    """A report figure: file stem, matplotlib figure, caption and the paper
    figure it reproduces ("Fig. 4"), or "" for a figure beyond the paper.

    ``legend`` and ``quantity`` are what the caption says the figure draws,
    taken from the same variables as the drawing: one key per legend entry
    (e.g. "#1", "ϑ = 10.0°") and the plotted quantity as the y axis names it
    (e.g. "|θ2 - σ2|"). The report checks them against the figure itself
    (:func:`kinsym.report.figures.caption_problems`).
    """

    name: str
    figure: object
    caption: str
    paper_figure: str = ""
    legend: tuple[str, ...] = ()
    quantity: str = ""


@dataclass
class Table:
    """A kinsym-only table (the paper prints no value): a title, the column
    names, rows of cells and the alignment (l, r, c per column)."""

    title: str
    header: tuple[str, ...]
    rows: list[tuple]
    align: str = ""
    note: str = ""
