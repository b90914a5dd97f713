"""Reproduction report: records, per-section collection, Markdown/HTML output."""

from kinsym.report.records import Comparison, Erratum, verdict

__all__ = ["Comparison", "Erratum", "verdict"]
