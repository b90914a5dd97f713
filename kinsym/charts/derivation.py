"""The design-chart range convention, derived from the steering condition (3a).

For a maximum inner-wheel angle m the range of phi1 is [lo, hi] with

* lo = -m: for a left turn (phi1 < 0) the wheel at A is the inner one;
* hi = the phi1 at which the inner wheel of a right turn, phi2, reaches m.

Both come from (3a) and its mirror symmetry (phi1, phi2) -> (-phi2, -phi1)
(a left turn is a right turn seen in a mirror), so hi = -phi2(-m) with the
derived phi2(phi1) of :func:`kinsym.fourbar.derive_steering.phi2_of_phi1`.
Equivalently cot(hi) = cot(m) + rho, hence 0 < hi < acot(rho) for 0 < m < 90
deg. Sympy only.
"""

from __future__ import annotations

import sympy as sp

from kinsym.fourbar.derive_steering import phi2_of_phi1, steering_condition
from kinsym.symbols import phi1, phi2

__all__ = ["m", "mirror_defect", "range_ends"]

m = sp.Symbol("m", positive=True)  # maximum inner-wheel angle (rad)


def mirror_defect() -> sp.Expr:
    """(3a) at (-phi2, -phi1) minus (3a) at (phi1, phi2); identically zero."""
    cond = steering_condition()
    mirrored = cond.subs({phi1: -phi2, phi2: -phi1}, simultaneous=True)
    return mirrored - cond


def range_ends() -> tuple[sp.Expr, sp.Expr]:
    """(lo, hi) of the phi1 range for maximum inner-wheel angle m (rad).

    hi = -phi2(-m): by the mirror symmetry, phi2(hi) = m (eq. 3a).
    """
    hi = -phi2_of_phi1().subs(phi1, -m)
    return -m, hi
