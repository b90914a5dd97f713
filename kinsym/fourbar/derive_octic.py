"""Elimination of x: the Sylvester-style 6x6 matrix (14), its determinant,
the factor y (15) and the octic coefficients r0..r8 (16), over the moments.

The determinant is expanded exactly with python-flint's multivariate
rational polynomials (milliseconds), then handed back to sympy. The test
suite checks it against sympy's own determinant.
"""

from __future__ import annotations

from functools import cache

import flint
import sympy as sp

from kinsym.fourbar.derive_normality import cubic_coefficients
from kinsym.symbols import moment_symbols, x, y

__all__ = ["sylvester_matrix", "determinant", "octic_coefficients", "OCTIC_DEGREE"]

OCTIC_DEGREE = 8


def sylvester_matrix() -> sp.Matrix:
    """Eq. (14): rows x^2 (12), x^2 (13), x (12), x (13), (12), (13).

    Multiplies [x^5, x^4, x^3, x^2, x, 1]^T. (The printed row 5 reads
    ``0 0 q1 p2 p3 p4``; multiplying (12) by 1 gives ``0 0 p1 p2 p3 p4``.)
    """
    p, q = cubic_coefficients()
    rows = []
    for shift in range(3):
        for c in (p, q):
            rows.append([0] * shift + list(c) + [0] * (2 - shift))
    M = sp.Matrix(rows)
    # check the construction: M * powers reproduces x^(2-shift) * (12) / (13)
    powers = sp.Matrix([x**k for k in range(5, -1, -1)])
    prod = (M * powers).applyfunc(sp.expand)
    for shift in range(3):
        for j, c in enumerate((p, q)):
            cubic = sum(ck * x ** (3 - i) for i, ck in enumerate(c))
            if sp.expand(prod[2 * shift + j] - x ** (2 - shift) * cubic) != 0:
                raise ArithmeticError("Sylvester matrix does not encode (12)-(13)")
    return M


def _to_flint(M: sp.Matrix, gens: tuple[sp.Symbol, ...]):
    ctx = flint.fmpq_mpoly_ctx.get(tuple(str(g) for g in gens), "lex")
    entries = []
    for i in range(M.rows):
        row = []
        for j in range(M.cols):
            poly = sp.Poly(M[i, j], *gens, domain="QQ")
            terms = {m: flint.fmpq(int(c.p), int(c.q)) for m, c in poly.terms()}
            row.append(ctx.from_dict(terms) if terms else ctx.from_dict({}))
        entries.append(row)
    return ctx, entries


def _det(rows: list, cols: tuple[int, ...], memo: dict):
    """Laplace expansion along the first remaining row, memoised on columns."""
    if not cols:
        return 1
    key = cols
    if key in memo:
        return memo[key]
    r = len(rows[0]) - len(cols)  # row index being expanded
    total = 0
    for k, c in enumerate(cols):
        entry = rows[r][c]
        if entry == 0:
            continue
        minor = _det(rows, cols[:k] + cols[k + 1:], memo)
        term = entry * minor
        total = total + term if k % 2 == 0 else total - term
    memo[key] = total
    return total


@cache
def _determinant_terms() -> dict[tuple[int, ...], sp.Rational]:
    gens = (y, *moment_symbols())
    _, entries = _to_flint(sylvester_matrix(), gens)
    det = _det(entries, tuple(range(6)), {})
    return {m: sp.Rational(int(c.p), int(c.q)) for m, c in det.to_dict().items()}


def determinant() -> sp.Poly:
    """The determinant of (14) as a sympy Poly in y and the moments."""
    return sp.Poly.from_dict(_determinant_terms(), y, *moment_symbols(), domain="QQ")


@cache
def octic_coefficients() -> tuple[sp.Expr, ...]:
    """(r8, r7, ..., r0): det(14) = y * sum_k r_k y^k, eq. (15)-(16).

    Raises ArithmeticError if y does not divide the determinant or the
    quotient is not of degree 8, so the factorisation is proved, not assumed.
    The octic is returned *not* normalised: the printed (16) is monic, but
    r8 depends on the data and may vanish (roots at infinity).
    """
    terms = _determinant_terms()
    if any(m[0] == 0 for m in terms):
        raise ArithmeticError("y does not divide det(14)")
    degree = max(m[0] for m in terms) - 1
    if degree != OCTIC_DEGREE:
        raise ArithmeticError(f"det(14)/y has degree {degree} in y, not 8")
    moments = moment_symbols()
    r: list[list[sp.Expr]] = [[] for _ in range(OCTIC_DEGREE + 1)]
    for m, c in terms.items():
        mono = sp.Mul(*(s**e for s, e in zip(moments, m[1:], strict=True)))
        r[m[0] - 1].append(c * mono)
    return tuple(sp.Add(*r[k]) for k in range(OCTIC_DEGREE, -1, -1))
