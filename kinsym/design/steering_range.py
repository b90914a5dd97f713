"""The steering range of a maximum inner-wheel angle, as numbers.

One kernel, lambdified from :mod:`kinsym.design.derive` (step 4 there), or
its printed code shipped as ``kinsym/_derived/design_kernels.py`` while the
deriving source is unchanged (then no sympy is imported): for a
maximum inner-wheel angle delta the phi1 range is [lo, hi] with lo = -delta
(the wheel at A is inner on a left turn) and hi the phi1 at which the inner
wheel of a right turn, phi2, reaches delta (cot hi = cot delta + rho, eq. 3a).
"""

from __future__ import annotations

from functools import cache

import numpy as np

from kinsym import cache as _cache

__all__ = ["MAX_INNER_RANGE", "range_for_max_inner", "phi1_range_deg",
           "GENERATED", "DERIVING", "fresh_kernels"]

MAX_INNER_RANGE = (0.0, 89.0)  # deg, open: the inner wheel stays short of 90


#: the shipped generated code of :func:`fresh_kernels`, keyed by these modules
GENERATED = "design_kernels"
DERIVING = ("kinsym.symbols", "kinsym.derived", "kinsym.fourbar.derive_steering",
            "kinsym.design.derive", "kinsym.design.steering_range")


def fresh_kernels() -> dict:
    """{"hi": hi(delta, rho)} in rad, lambdified from the derivation
    (arguments rad and dimensionless, broadcast)."""
    from kinsym.derived import kernel
    from kinsym.design.derive import delta, range_ends
    from kinsym.symbols import rho

    return {"hi": kernel((delta, rho), range_ends()[1])}


@cache
def _hi_kernel():
    gen = _cache.generated_kernels(GENERATED, DERIVING,
                                   lambda n: getattr(np, n))
    return (gen or fresh_kernels())["hi"]


def range_for_max_inner(rho, max_inner_deg) -> tuple[np.ndarray, np.ndarray]:
    """(lo_deg, hi_deg) for rho = b/a (eq. 3b) and the maximum inner-wheel
    angle (deg), broadcast against each other."""
    r = np.asarray(rho, dtype=float)
    m = np.asarray(max_inner_deg, dtype=float)
    hi = np.degrees(np.asarray(_hi_kernel()(np.radians(m), r), dtype=float))
    return np.broadcast_arrays(-m, hi)


def phi1_range_deg(rho_value: float, max_inner_deg: float) -> tuple[float, float]:
    """(lo, hi) in degrees of phi1 for one vehicle (see the module docstring)."""
    lo, hi = range_for_max_inner(rho_value, max_inner_deg)
    return float(lo), float(hi)
