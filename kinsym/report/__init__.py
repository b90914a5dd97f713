"""Reproduction report: records, per-section collection, Markdown/HTML output.

``kinsym.report.reproduce.reproduce`` executes the notebooks and then calls
:func:`write_report`.
"""

from kinsym.report.build import collect_sections, write_report
from kinsym.report.records import Comparison, Erratum, verdict

__all__ = ["Comparison", "Erratum", "verdict", "collect_sections", "write_report"]
