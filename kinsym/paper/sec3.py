"""Sec. 3.3 audited: the maximum of the transmission quality over s (Fig. 11)."""

from __future__ import annotations

from functools import cache

from scipy.optimize import minimize_scalar

from kinsym.focal.synthesis import paper_example, synthesize
from kinsym.focal.transmission import quality

__all__ = ["q_max"]


@cache
def q_max() -> tuple[float, float]:
    """(s*, Q_l(s*)): the maximum over the pivot position s in [0.3, 0.7] m of
    the left loop's transmission quality (eq. 30) of the Sec. 3.1 example."""
    fb = paper_example().fourbar
    res = minimize_scalar(lambda s: -quality(synthesize(fb, s))[0], bounds=(0.3, 0.7),
                          method="bounded", options={"xatol": 1e-8})
    return float(res.x), float(-res.fun)
