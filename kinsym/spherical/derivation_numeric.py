"""Numeric joint-axis unit vectors (Step 1 of :mod:`kinsym.spherical.derive_io`)."""

from __future__ import annotations

import numpy as np

from kinsym.spherical.kernels import kernels
from kinsym.spherical.position import output_angles, wrap

__all__ = ["axes_at", "check_closure"]


def axes_at(linkage, Th: float):
    """(eT, eW, u, v) at total input Th [rad], output on the branch nearest
    gamma0 when Th = theta0 (continuity assumed over small input ranges)."""
    br = output_angles(np.array([Th]), linkage.k).require()
    ref = linkage.gamma0
    Ga = br.plus[0] if abs(wrap(br.plus[0] - ref)) <= abs(wrap(br.minus[0] - ref)) \
        else br.minus[0]
    vec = kernels().axes((Th, Ga), linkage.alphas)
    return [np.asarray(x, dtype=float).ravel() for x in vec]


def check_closure(linkage, Th: float) -> float:
    """|u.v - cos(alpha3)| at Th (a simulation-side check of eq. 34)."""
    _eT, _eW, u, v = axes_at(linkage, Th)
    return float(abs(u @ v - np.cos(linkage.alpha3)))
