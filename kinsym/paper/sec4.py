"""Sec. 4 audited: Tables 2 and 3, the printed linkages simulated, and the
readings of the printed transmission qualities."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from kinsym.fourbar import paper
from kinsym.spherical import quality
from kinsym.spherical.offsets import linkage_at, optimize_offsets
from kinsym.spherical.pairs import IOPairs, io_pairs
from kinsym.spherical.synthesis import (
    SphericalLinkage,
    SynthesisResult,
    evaluate,
    synthesize,
    transmission_quality,
)

__all__ = ["Sec4Audit", "audit", "paper_linkage", "alternative_quality",
           "common_window", "WINDOW_STEP_DEG"]

WINDOW_STEP_DEG = 0.05  # the common-shift search of common_window


def paper_linkage(table: dict) -> SphericalLinkage:
    """The linkage of a printed table (Table 2 or 3), alpha1 = 45 deg."""
    r = math.radians
    return SphericalLinkage(r(45.0), r(table["alpha2"]), r(table["alpha3"]),
                            r(table["alpha4"]), r(table["theta0"]), r(table["gamma0"]))


def alternative_quality(result) -> float:
    """The quality with the input angle replaced by pi - Th (the sign slip)."""
    return quality.alternatives(result)["pi_minus_theta_dtheta"]


def common_window(t2: SynthesisResult, t3: SynthesisResult,
                  step_deg: float = WINDOW_STEP_DEG) -> tuple[float, float, float]:
    """(shift deg, Q2, Q3): the one shift of both input windows that comes
    closest to both printed qualities (a grid of ``step_deg`` over a full
    turn)."""
    def window(r):
        Th = r.pairs.total_input(r.linkage.theta0)
        return float(Th.min()), float(Th.max())

    (a2, b2), (a3, b3) = window(t2), window(t3)
    best = (math.inf, 0.0, 0.0, 0.0)
    for sd in np.arange(-180.0, 180.0, step_deg):
        sh = math.radians(sd)
        q2 = transmission_quality(t2.linkage, a2 + sh, b2 + sh)
        q3 = transmission_quality(t3.linkage, a3 + sh, b3 + sh)
        e = abs(q2 - paper.TABLE2["quality"]) + abs(q3 - paper.TABLE3["quality"])
        best = min(best, (e, float(sd), q2, q3))
    return best[1:]


@dataclass(frozen=True)
class Sec4Audit:
    """kinsym's side of Sec. 4.

    ``t2``: Table 2 (offsets 50, -80 deg as printed); ``t3``: kinsym's
    optimum of the offsets (Table 3); ``p2``, ``p3``: the printed linkages
    simulated on the same pairs; ``at_paper``: kinsym's least squares at
    Table 3's printed offsets. ``alts``: the quality readings of each
    (keys t2, t3, p2, p3); ``slip``: the sign-slip evidence of t2 and t3 and
    ``slip["window"]`` = :func:`common_window`.
    """

    pairs: IOPairs
    t2: SynthesisResult
    t3: SynthesisResult
    p2: SynthesisResult
    p3: SynthesisResult
    at_paper: SynthesisResult
    alts: dict
    slip: dict

    @property
    def at_paper_ratio(self) -> float:
        """Sum of squared errors at the printed offsets over kinsym's optimum."""
        return float(np.sum(self.at_paper.error**2) / np.sum(self.t3.error**2))


@cache
def audit() -> Sec4Audit:
    """Every kinsym number that Sec. 4 is compared against (cached)."""
    pairs = io_pairs()
    t2 = synthesize(50.0, -80.0, 45.0, pairs)
    t3 = optimize_offsets(pairs)[0]
    p2 = evaluate(paper_linkage(paper.TABLE2), pairs)
    p3 = evaluate(paper_linkage(paper.TABLE3), pairs)
    at_paper = evaluate(linkage_at(pairs, math.radians(paper.TABLE3["theta0"]),
                                   math.radians(paper.TABLE3["gamma0"]),
                                   math.radians(45)), pairs)
    alts = {name: quality.alternatives(r)
            for name, r in (("t2", t2), ("t3", t3), ("p2", p2), ("p3", p3))}
    slip = {name: quality.slip_evidence(r) for name, r in (("t2", t2), ("t3", t3))}
    slip["window"] = common_window(t2, t3)
    return Sec4Audit(pairs, t2, t3, p2, p3, at_paper, alts, slip)
