"""The four-bar's derived expressions as one named bundle (cached on disk).

Keys: ``cA..cD`` (f = sum c_J J, eq. 9), ``p1..p4``, ``q1..q4`` (eqs. 12-13),
``r8..r0`` (eq. 16), ``z``, ``gx``, ``gy`` (eqs. 10-11), ``hxx, hxy, hyy``
(Hessian of z), ``k2, beta, a2, a3`` (eqs. 17-18, derived), ``P, Q, R`` (exact
output angle), ``phi2`` (steering condition, eq. 3a), ``A..D`` (eq. 9b).
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from kinsym import cache as _cache
from kinsym import symbols
from kinsym.fourbar import (
    derive_freudenstein,
    derive_linkage,
    derive_normality,
    derive_octic,
    derive_steering,
)

__all__ = ["derive_all", "bundle"]

_MODULES = (symbols, derive_steering, derive_freudenstein, derive_normality,
            derive_octic, derive_linkage)


def derive_all() -> dict[str, sp.Expr]:
    """Run every derivation step from the definitions (no cache)."""
    out: dict[str, sp.Expr] = {}
    for name, expr in derive_freudenstein.f_coefficients().items():
        out[f"c{name}"] = expr
    # numerically stable forms of (9b), proved equal to the printed definitions
    out.update(derive_freudenstein.data_functions_stable())
    (p, q) = derive_normality.cubic_coefficients()
    for i, (pi, qi) in enumerate(zip(p, q, strict=True), start=1):
        out[f"p{i}"], out[f"q{i}"] = pi, qi
    for k, rk in zip(range(8, -1, -1), derive_octic.octic_coefficients(),
                     strict=True):
        out[f"r{k}"] = rk
    out["z"] = derive_normality.design_error()
    out["gx"], out["gy"] = derive_normality.normality_conditions()
    H = derive_normality.hessian()
    out["hxx"], out["hxy"], out["hyy"] = H[0, 0], H[0, 1], H[1, 1]
    out.update(derive_linkage.link_lengths())
    out.update(derive_linkage.output_angle_form())
    out["phi2"] = derive_steering.phi2_of_phi1()
    return out


@cache
def bundle() -> dict[str, sp.Expr]:
    """The derived expressions, from the disk cache when it is warm."""
    return _cache.cached_expressions("fourbar", derive_all, _MODULES)
