"""Every numeric kernel of Sec. 3, lambdified once from :func:`derivation`.

Arguments: lengths in m, angles in rad; arrays broadcast.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import sympy as sp

from kinsym.derived import kernel
from kinsym.focal.derivation import a, a3, b, c, d, derivation, lambda_, mu, s
from kinsym.focal.derive_focal import m, n, p, q
from kinsym.focal.derive_general import mu_g, varphi1

__all__ = ["FocalKernels", "kernels"]


@dataclass(frozen=True)
class FocalKernels:
    """``lambda_roots(a, b, c, d, mu)`` -> [larger, smaller]; ``discriminant``
    (same arguments); ``mnpq(lambda, a, b, d, s)`` -> [m, n, p, q];
    ``r2(m, n, p, q, d)`` (eq. 20); ``sin_beta(a, a3, d)`` (eq. 6);
    ``z2(mu_g, varphi1, s, d)`` (eq. 27, complex); ``equilateral_mu(varphi1)``
    and the equilateral ``varphi1`` (Sec. 3.2)."""

    lambda_roots: Callable
    discriminant: Callable
    mnpq: Callable
    r2: Callable
    sin_beta: Callable
    z2: Callable
    equilateral_mu: Callable
    equilateral_varphi1: float


@cache
def kernels() -> FocalKernels:
    D = derivation()
    e, g = D.equivalent, D.general
    args = (a, b, c, d, mu)
    A2, A1, A0 = sp.Poly(e.quadratic, lambda_).all_coeffs()
    return FocalKernels(
        kernel(args, list(e.lambda_roots)),
        kernel(args, A1**2 - 4 * A2 * A0),
        kernel((lambda_, a, b, d, s), [e.m, e.n, e.p, e.q]),
        kernel((m, n, p, q, d), e.r2),
        kernel((a, a3, d), D.sin_beta),
        kernel((mu_g, varphi1, s, d), g.z2),
        kernel(varphi1, g.mu_eq),
        float(g.varphi1_eq),
    )
