"""Reproduction report: records, per-section collection, Markdown/HTML output.

``kinsym.report.reproduce.reproduce`` executes the notebooks and then calls
:func:`write_report`; the sections live in :mod:`kinsym.report.sections`,
every table is written by :mod:`kinsym.markdown_table` and every caption is
checked against its figure by :mod:`kinsym.report.figures`.
"""

from kinsym.report.build import collect_sections, write_report
from kinsym.report.records import Comparison, Erratum, Figure, Table, verdict

__all__ = ["Comparison", "Erratum", "Figure", "Table", "verdict",
           "collect_sections", "write_report"]
