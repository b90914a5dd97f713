"""A rigorous upper bound of one design's maximum steering error over the
continuous range (not a sample): adaptive bisection of [lo, hi] in phi1.

Each cell is bounded by :func:`kinsym.minimax.verify.cell_bound` (second-order
Taylor form in Arb, with the assembly and the transmission bound proven on the
cell); the cell with the largest bound is split until that bound is within
``tol`` of the largest proven midpoint value, so the result encloses the true
maximum in [lower, upper] with upper - lower <= tol.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field

import numpy as np
from flint import arb

from kinsym.minimax.verify import arb_kernels, cell_bound, check_precision, upper_float

__all__ = ["RangeBound", "range_bound", "TOL_RAD"]

TOL_RAD = 1e-9  # upper - lower of the maximum (rad), ~6e-8 deg
_MAX_CELLS = 20_000
_MIN_WIDTH_DEG = 1e-9


@dataclass
class RangeBound:
    """max |e| of one design over phi1 in [lo, hi] (deg), enclosed: ``lower``
    <= max <= ``upper``; ``cuts`` the cell breakpoints (deg) that prove
    ``upper``; ``status`` "proven" or what failed ("assembly",
    "transmission violated", ...), with upper None then."""

    upper_deg: float | None
    lower_deg: float
    cuts: list[float] = field(default_factory=list)
    status: str = "proven"
    argmax_deg: float | None = None

    @property
    def proven(self) -> bool:
        return self.status == "proven"


def range_bound(beta_deg: float, a2: float, rho: float,
                phi1_deg: tuple[float, float], *, cos_mu_max: float | None = None,
                tol_rad: float = TOL_RAD, start: int = 8,
                max_cells: int = _MAX_CELLS) -> RangeBound:
    """Bound max |e| of the design (beta_deg, a2) over the continuous range.

    ``cos_mu_max``: cos(mu_min) of the transmission bound, or None. Cells
    start uniform (``start`` of them); a cell whose assembly or transmission
    bound is not proven is split too, and a design that violates either
    somewhere comes back with status "assembly" / "transmission violated".
    """
    check_precision()
    k = arb_kernels()
    lo, hi = (float(v) for v in phi1_deg)
    cuts = [float(v) for v in np.linspace(lo, hi, start + 1)]
    cuts[0], cuts[-1] = lo, hi
    heap: list[tuple[float, float, float, object]] = []
    best_lower, arg = 0.0, None
    n = 0

    def push(p: float, q: float):
        nonlocal best_lower, arg, n
        n += 1
        got = cell_bound(k, p, q, beta_deg, a2, rho, cos_mu_max)
        if isinstance(got, str):
            if got == "transmission violated" or q - p < _MIN_WIDTH_DEG:
                return got
            heapq.heappush(heap, (-math.inf, p, q, got))
            return None
        up, low = got
        lowf = float(low.lower())
        if lowf > best_lower:
            best_lower, arg = lowf, 0.5 * (p + q)
        heapq.heappush(heap, (-upper_float(up), p, q, None))
        return None

    for p, q in zip(cuts, cuts[1:], strict=False):
        bad = push(p, q)
        if bad:
            return RangeBound(None, math.degrees(best_lower), status=bad)
    while True:
        neg, p, q, why = heap[0]
        if why is None and -neg - best_lower <= tol_rad:
            break
        if n >= max_cells or q - p < _MIN_WIDTH_DEG:
            status = why if why is not None else "not converged"
            return RangeBound(None, math.degrees(best_lower), status=status)
        heapq.heappop(heap)
        m = 0.5 * (p + q)
        for a, b in ((p, m), (m, q)):
            bad = push(a, b)
            if bad:
                return RangeBound(None, math.degrees(best_lower), status=bad)
    upper = -heap[0][0]
    edges = sorted({c for _n, p, q, _w in heap for c in (p, q)})
    # degrees, rounded up: the claim must stay above the proven radian bound
    up_deg = upper_float(arb(upper) * 180 / arb.pi() * (1 + arb(2) ** -40))
    return RangeBound(up_deg, math.degrees(best_lower), cuts=edges,
                      argmax_deg=arg)
