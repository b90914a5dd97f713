"""Numeric joint-axis unit vectors (lambdified from derivation Step 3)."""

from __future__ import annotations

from functools import cache

import numpy as np
import sympy as sp

from kinsym.spherical import derivation as d
from kinsym.spherical.position import output_angles, wrap

__all__ = ["axes_at", "check_closure"]


@cache
def _vectors():
    uv = d.unit_vectors()
    args = ((d.Th, d.Ga), (d.alpha1, d.alpha2, d.alpha3, d.alpha4))
    return sp.lambdify(args, [uv[n] for n in ("eT", "eW", "u", "v")], modules="numpy")


def axes_at(linkage, Th: float):
    """(eT, eW, u, v) at total input Th [rad], output on the branch nearest
    gamma0 when Th = theta0 (continuity assumed over small input ranges)."""
    br = output_angles(np.array([Th]), linkage.k).require()
    ref = linkage.gamma0
    Ga = br.plus[0] if abs(wrap(br.plus[0] - ref)) <= abs(wrap(br.minus[0] - ref)) \
        else br.minus[0]
    vec = _vectors()((Th, Ga), linkage.alphas)
    return [np.asarray(x, dtype=float).ravel() for x in vec]


def check_closure(linkage, Th: float) -> float:
    """|u.v - cos(alpha3)| at Th (a simulation-side check of eq. 34)."""
    _eT, _eW, u, v = axes_at(linkage, Th)
    return float(abs(u @ v - np.cos(linkage.alpha3)))
