"""Reproduction report: records, per-section collection, Markdown/HTML output.

``kinsym.report.reproduce.reproduce`` executes the notebooks and then calls
:func:`write_report`; the sections live in :mod:`kinsym.report.sections`.
"""

from kinsym.report.build import collect_sections, write_report
from kinsym.report.records import Comparison, Erratum, Figure, verdict

__all__ = ["Comparison", "Erratum", "Figure", "verdict", "collect_sections",
           "write_report"]
