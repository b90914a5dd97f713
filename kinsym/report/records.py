"""Side-by-side records for the reproduction report.

Each paper section contributes ``comparisons()`` (paper value vs kinsym value)
and ``errata()`` (a printed formula or number that kinsym's derivation
contradicts, with the evidence). The report only formats these records.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

__all__ = ["Comparison", "Erratum", "verdict"]


def verdict(paper: float, ours: float, *, digits: int | None = None,
            close_rel: float = 5e-3) -> str:
    """'match' when ours rounds to the paper's printed digits (or agrees to
    half a unit in the last printed place), 'close' within ``close_rel``
    relative difference (0.5 % by default), else 'differs'."""
    if not (math.isfinite(paper) and math.isfinite(ours)):
        return "differs"
    diff = abs(ours - paper)
    if digits is not None and diff <= 0.5 * 10.0 ** (-digits) * (1 + 1e-9):
        return "match"
    if digits is None and diff <= 1e-12 * max(1.0, abs(paper)):
        return "match"
    scale = max(abs(paper), 1e-300)
    return "close" if diff / scale <= close_rel else "differs"


@dataclass
class Comparison:
    """One reproduced quantity.

    ``digits`` is the number of decimals the paper prints, so that 'match'
    means agreement to the printed precision. ``note`` explains any
    difference (an erratum id, a stated assumption, or 'unexplained').
    """

    section: str
    quantity: str
    ref: str  # where the paper prints it, e.g. "Table 1", "eq. (16)", "p. 5"
    paper: float
    kinsym: float
    digits: int | None = None
    unit: str = ""
    note: str = ""
    verdict: str = field(init=False)

    def __post_init__(self) -> None:
        self.paper = float(self.paper)
        self.kinsym = float(self.kinsym)
        self.verdict = verdict(self.paper, self.kinsym, digits=self.digits)

    @property
    def difference(self) -> float:
        return self.kinsym - self.paper

    def to_dict(self) -> dict:
        d = asdict(self)
        d["difference"] = self.difference
        return d


@dataclass
class Erratum:
    """A place where the printed paper disagrees with kinsym's derivation."""

    id: str  # e.g. "E1"
    where: str  # "eq. (18)", "Table 1, row 4", "Sec. 2.4.1 text"
    printed: str
    derived: str
    evidence: str
    section: str = ""

    def to_dict(self) -> dict:
        return asdict(self)
