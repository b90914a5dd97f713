"""Mobility (crank) conditions of the spherical four-bar (derive_io Step 4).

The input turns fully iff A^2 + B^2 - C^2 >= 0 for every Th.  As a quadratic
in x = cos(Th), g = -(A^2 + B^2 - C^2) has the leading coefficient
k2^2 + sin^2(alpha1) > 0 (convex), so the worst case is x = +-1: Zheng and
Angeles' conditions of Sec. 4.3, and their analogues for the output.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinsym.spherical.kernels import kernels
from kinsym.spherical.position import input_angles, output_angles

__all__ = ["Mobility", "mobility", "full_rotation"]


@dataclass(frozen=True)
class Mobility:
    """The four end-point values g(+-1) (<= 0 means satisfied) and verdicts."""

    in_plus: float
    in_minus: float
    out_plus: float
    out_minus: float

    @property
    def input_is_crank(self) -> bool:
        return self.in_plus <= 0 and self.in_minus <= 0

    @property
    def output_is_crank(self) -> bool:
        return self.out_plus <= 0 and self.out_minus <= 0


def mobility(k) -> Mobility:
    """Mobility conditions for k = (k1, k2, k3, k4)."""
    vals = kernels().mobility(tuple(float(t) for t in k))
    return Mobility(*(float(v) for v in vals))


def full_rotation(k, which: str = "input", n: int = 7201) -> bool:
    """Simulate a full turn of the input (or output): True iff every one of
    n equally spaced configurations assembles (a check of :func:`mobility`)."""
    t = np.linspace(-np.pi, np.pi, n)
    br = output_angles(t, k) if which == "input" else input_angles(t, k)
    return bool(np.all(br.ok))
