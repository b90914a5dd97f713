"""Lambdified kernels of :mod:`kinsym.refine.derive` (built once per process).

``slopes(phi1, phi2, x, y) -> [dphi2/dx, dphi2/dy]`` (rad per unit of x, y)
and ``weight(phi1, phi2, x, y) -> f_phi2``; phi1, phi2 in rad, arrays of equal
shape or scalars; x, y the dimensionless coordinates of eq. (8).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import Any

from kinsym.derived import kernel
from kinsym.refine.derive import sensitivities
from kinsym.symbols import phi1, phi2, x, y

__all__ = ["RefineKernels", "kernels"]


@dataclass(frozen=True)
class RefineKernels:
    slopes: Any  # (phi1, phi2, x, y) -> [dphi2/dx, dphi2/dy]
    weight: Any  # (phi1, phi2, x, y) -> f_phi2


@cache
def kernels() -> RefineKernels:
    s = sensitivities()
    args = (phi1, phi2, x, y)
    return RefineKernels(
        slopes=kernel(args, [s.dphi2_dx, s.dphi2_dy]),
        weight=kernel(args, s.f_phi2),
    )
