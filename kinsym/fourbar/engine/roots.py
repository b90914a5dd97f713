"""Stage 4, the octic's real roots y with a proof of their count: inclusion
discs around the float roots (or, where rounding hid them, around the roots
of the double-double octic, then of the exact one), each disc holding
exactly one root of every octic within the coefficients' error bound."""

from __future__ import annotations

import math
from functools import cache
from typing import NamedTuple

import numpy as np

from kinsym.errors import NumericalError
from kinsym.fourbar import certify
from kinsym.fourbar.certify import Certificate
from kinsym.fourbar.engine.octic import Octic
from kinsym.fourbar.kernels import origin_hessian_terms

__all__ = ["Roots", "float_roots", "disc_certificate"]


class Roots(NamedTuple):
    """The proven roots of c cases."""

    y: np.ndarray  # (c, 8) real roots, +inf padded
    radius: np.ndarray  # (c, 8) radii of their inclusion discs
    n_real: np.ndarray  # (c,) proven distinct real roots
    n_complex: np.ndarray  # (c,) proven non-real roots
    proven: np.ndarray  # (c,) bool: the discs proved the count


def float_roots(o: Octic, M: np.ndarray) -> Roots:
    """Discs around the float roots of every case's octic; a case whose
    discs overlap is retried around the roots of its float moments' octic in
    double-double (:func:`certify.dd_discs`), then around the exact octic's
    (FLINT, :func:`certify.exact_discs`), with only the data's shift (and
    the double-double rounding) as the coefficients' box."""
    ys, rad, n_real, n_cx, proven = certify.disc_roots(o.r, o.err)
    todo = np.flatnonzero(~proven)
    if todo.size:
        got = certify.dd_discs(M[:, todo], o.shift[:, todo])
        ok = got[4]
        for dst, src in zip((ys, rad, n_real, n_cx, proven), got, strict=True):
            dst[todo[ok]] = src[ok]
    for i in np.flatnonzero(~proven):  # exact centres, the last float tier
        try:
            got = certify.exact_discs(M[:, i].tolist(), o.shift[:, i])
        except NumericalError:
            continue
        if got is not None and got[4][0]:
            ys[i], rad[i], n_real[i], n_cx[i], proven[i] = (v[0] for v in got)
    return Roots(ys, rad, n_real, n_cx, proven)


@cache
def _origin_terms() -> tuple[tuple[tuple[int, float], ...], ...]:
    """hxx, hxy, hyy at the origin as ((moment index, coefficient), ...):
    linear in the moments (:func:`kinsym.fourbar.kernels.origin_hessian_terms`)."""
    out = []
    for P in origin_hessian_terms():
        if any(sum(k) != 1 for k in P):
            return ()
        out.append(tuple((k.index(1), float(c)) for k, c in P.items()))
    return tuple(out)


def _origin_simple(M: np.ndarray) -> bool:
    """:func:`certify.origin_simple`, decided in float64 where the Hessian's
    determinant at the origin is clear of its rounding, else exactly."""
    rows = _origin_terms()
    if rows:
        u = 2.0**-53
        h, e = [], []
        for row in rows:
            terms = [c * float(M[j]) for j, c in row]  # one rounding each
            v = math.fsum(terms)  # correctly rounded
            h.append(v)
            e.append(u * (abs(v) + 2 * sum(abs(t) for t in terms)))
        det = h[0] * h[2] - h[1] * h[1]
        bound = (abs(h[0]) * e[2] + abs(h[2]) * e[0] + e[0] * e[2]
                 + 2 * abs(h[1]) * e[1] + e[1] * e[1]
                 + 4 * u * (abs(h[0] * h[2]) + h[1] * h[1])) * 1.01
        if math.isfinite(bound) and abs(det) > bound:
            return True
    return certify.origin_simple(M)


def disc_certificate(y: np.ndarray, radius: np.ndarray, n_complex: int,
                     M: np.ndarray, r0: float | None = None,
                     r0_err: float | None = None) -> Certificate:
    """The certificate of one float case's discs: y, radius (8,), M (10,).
    ``r0``, ``r0_err``: the float octic's constant term and a bound on its
    distance from that of M; where |r0| exceeds it, r0 != 0 needs no exact
    evaluation."""
    real = [(math.nextafter(v - r, -math.inf), math.nextafter(v + r, math.inf), 1)
            for v, r in zip(y, radius, strict=True) if np.isfinite(v)]
    clear = r0 is not None and r0_err is not None and abs(r0) > r0_err
    return Certificate(method=certify.DISCS, degree=8, n_real=len(real),
                       n_complex=int(n_complex), intervals=real,
                       r0_is_zero=False if clear else certify.r0_is_zero(M),
                       complex_multiplicity=int(n_complex),
                       origin_simple=_origin_simple(M))
