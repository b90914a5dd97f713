"""Design error and normality conditions, eqs. (10)-(13), through moments.

With f = sum_J c_J(x, y) J (J in A, B, C, D; see derive_freudenstein),
z = 1/2 sum_i f_i^2 = 1/2 sum_{J,K} c_J c_K M_JK, where M_JK = sum_i J_i K_i
are the ten moments of the data set. So a synthesis costs one pass over the
data (the moments) plus a constant, whatever n is.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from kinsym.fourbar.derive_freudenstein import f_coefficients
from kinsym.symbols import DATA_NAMES, moment_symbols, x, y

__all__ = [
    "moment_matrix",
    "design_error",
    "normality_conditions",
    "cubic_coefficients",
    "hessian",
]


def moment_matrix() -> sp.Matrix:
    """Symmetric 4x4 matrix of the moments M_JK, rows/cols ordered A, B, C, D."""
    m = iter(moment_symbols())
    M = sp.zeros(4, 4)
    for i in range(4):
        for j in range(i, 4):
            M[i, j] = M[j, i] = next(m)
    return M


@cache
def design_error() -> sp.Expr:
    """Eq. (10a), z = 1/2 sum f_i^2, as a quartic in x, y over the moments."""
    c = sp.Matrix([f_coefficients()[n] for n in DATA_NAMES])
    return sp.expand((c.T * moment_matrix() * c)[0, 0] / 2)


@cache
def normality_conditions() -> tuple[sp.Expr, sp.Expr]:
    """Eq. (11a)-(11b): (dz/dx, dz/dy), cubic polynomials in x and y."""
    z = design_error()
    return sp.expand(sp.diff(z, x)), sp.expand(sp.diff(z, y))


@cache
def cubic_coefficients() -> tuple[tuple[sp.Expr, ...], tuple[sp.Expr, ...]]:
    """Eqs. (12)-(13): (p1..p4), (q1..q4) with dz/dx = p1 x^3 + ... + p4.

    p1, q1 are constants; p2, q2 linear, p3, q3 quadratic, p4, q4 cubic in y.
    """
    gx, gy = normality_conditions()
    out = []
    for g in (gx, gy):
        poly = sp.Poly(g, x)
        coeffs = [sp.expand(poly.coeff_monomial(x**k)) for k in (3, 2, 1, 0)]
        out.append(tuple(coeffs))
    return out[0], out[1]


@cache
def hessian() -> sp.Matrix:
    """Hessian of z in (x, y), used to classify each critical point."""
    return sp.hessian(design_error(), (x, y))


@cache
def coefficient_forms() -> dict[tuple[str, int, int], dict[str, int]]:
    """Each coefficient of (12)-(13) as a linear form in the moments.

    Key ``("p", k, b)`` is the coefficient of x^k y^b in dz/dx (``"q"``: dz/dy);
    value maps moment names to integer weights. Used to audit printed
    coefficients: two coefficients with proportional forms must have printed
    values in that ratio, and the implied moments must form a PSD Gram matrix.
    """
    out = {}
    names = [str(m) for m in moment_symbols()]
    for label, g in zip("pq", normality_conditions(), strict=True):
        for (kx, ky), coeff in sp.Poly(g, x, y).terms():
            lin = sp.Poly(coeff, *moment_symbols())
            form = {}
            for mono, w in lin.terms():
                (idx,) = [i for i, e in enumerate(mono) if e == 1]
                form[names[idx]] = int(w)
            out[(label, kx, ky)] = form
    return out
