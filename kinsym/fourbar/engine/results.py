"""The engine's typed results: the critical points of every case and, per
case, how they were found, ending with link lengths and structural errors."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from kinsym.fourbar.engine.links import Links
from kinsym.fourbar.engine.structural import Structural

__all__ = ["Points", "Solution"]


@dataclass
class Points:
    """Every real critical point of every case, one row each, sorted by
    (case, z). Floats; ``x_hp``/``y_hp`` hold decimal strings on the
    high-precision path."""

    case: np.ndarray
    x: np.ndarray
    y: np.ndarray
    residual: np.ndarray  # max |dz/dx|, |dz/dy| at the polished point
    z: np.ndarray  # eq. (10a) from the data, >= 0
    kind: np.ndarray  # index into KINDS
    ev_lo: np.ndarray  # Hessian eigenvalues
    ev_hi: np.ndarray
    ill: np.ndarray  # bool: Newton did not reach the requested precision
    x_hp: list = field(default_factory=list)
    y_hp: list = field(default_factory=list)

    def select(self, keep: np.ndarray) -> Points:
        """The rows where ``keep`` (bool mask) holds."""
        idx = np.flatnonzero(keep)
        return Points(**{k: (v[idx] if isinstance(v, np.ndarray)
                             else [v[i] for i in idx] if v else v)
                         for k, v in vars(self).items()})

    @staticmethod
    def cat(parts: list[Points]) -> Points:
        names = ("case", "x", "y", "residual", "z", "kind", "ev_lo", "ev_hi", "ill")
        empty = {"case": np.zeros(0, int), "kind": np.zeros(0, int),
                 "ill": np.zeros(0, bool)}
        cols = {k: np.concatenate([empty.get(k, np.zeros(0))]
                                  + [getattr(p, k) for p in parts]) for k in names}
        xh = [v for p in parts for v in (p.x_hp or [None] * p.x.size)]
        yh = [v for p in parts for v in (p.y_hp or [None] * p.x.size)]
        order = np.lexsort((cols["z"], cols["case"]))
        return Points(**{k: v[order] for k, v in cols.items()},
                      x_hp=[xh[i] for i in order], y_hp=[yh[i] for i in order])


@dataclass
class Solution:
    """Output of :func:`kinsym.fourbar.engine.solve`: the points, their
    linkages and structural errors and, per case, how they were found."""

    points: Points
    links: Links  # per point, eqs. (17)-(18)
    structural: Structural  # per point, and each case's optimum
    n_real: np.ndarray  # proven distinct real roots of the octic
    route: np.ndarray  # 0: inclusion discs (float64), 1: the Arb route
    digits: np.ndarray  # working digits of the case (0: float64)
    escalated: np.ndarray  # bit flags of ESCALATION (0: none)
    octic: np.ndarray  # (c, 9) r8..r0 as floats
    moments: np.ndarray  # (c, 10)
    failed: np.ndarray  # bool: the octic vanishes identically (no count)
    disc_y: np.ndarray  # (c, 8) real roots of the float route, +inf padded
    disc_radius: np.ndarray  # (c, 8) radii of their inclusion discs
    n_complex: np.ndarray  # proven non-real roots
    n_distinct: np.ndarray  # distinct y among the polished points, compared at
    # the case's own precision (equals n_real when every root gave its point)
    undecided: np.ndarray  # bool: failed for a reason other than an octic
    # that vanishes identically (e.g. no precision up to the cap proved the
    # count); notes say which
    certificates: dict = field(default_factory=dict)  # case -> Certificate (the
    # Arb route's; every case's with solve(certificates=True))
    notes: dict = field(default_factory=dict)  # case -> list[str]

