"""All real roots of the octic (16), none lost to floating point.

Rounding can turn two close real roots into a complex pair with a small
imaginary part; a plain ``|Im| < tol`` filter would then drop real critical
points silently. Here every root whose reality is in doubt sends the whole
decision to exact isolation (:mod:`kinsym.fourbar.certify`).
"""

from __future__ import annotations

from dataclasses import dataclass

import mpmath as mp
import numpy as np

from kinsym.fourbar.certify import Certificate, certify_octic
from kinsym.fourbar.vectorized import real_roots

__all__ = ["RealRoots", "real_roots_float", "real_roots_mp"]

@dataclass
class RealRoots:
    """Real roots y of the octic and how their count was decided."""

    y: list  # floats or mpf, ascending
    method: str  # "float", "mpmath" or "certified"
    certificate: Certificate | None = None
    leading_small: bool = False  # |r8| tiny: roots near infinity


def _certified(M) -> RealRoots:
    cert = certify_octic(M)
    ys = []
    for lo, hi, _mult in cert.intervals:
        ys.append(0.5 * (lo + hi))
    return RealRoots(y=ys, method="certified", certificate=cert)


def real_roots_float(r: np.ndarray, M: np.ndarray) -> RealRoots:
    """Real roots from float64 coefficients ``r = [r8..r0]``.

    The decision of :func:`kinsym.fourbar.vectorized.real_roots`: certified
    isolation takes over when any root is nearly real, two real roots nearly
    coincide, or the leading coefficient nearly vanishes.
    """
    r = np.asarray(r, dtype=float)
    ys, n_real, doubt = real_roots(r[:, None])
    if doubt[0]:
        out = _certified(M)
        scale = np.max(np.abs(r))
        out.leading_small = bool(not scale > 0 or abs(r[0]) < 1e-10 * scale)
        return out
    return RealRoots(y=[float(v) for v in ys[0, : n_real[0]]], method="float")


def _newton_octic(rn: list, y0, digits: int):
    """Newton on the octic from a float seed; None if it does not converge."""
    y = mp.mpf(y0)
    tol = mp.mpf(10) ** (-digits)
    for _ in range(100):
        p, dp = mp.polyval(rn, y, derivative=True)
        if dp == 0:
            return None
        step = p / dp
        y -= step
        if abs(step) <= tol * max(1, abs(y)):
            return y
    return None


def real_roots_mp(r: list, M: list, digits: int, seeds=None) -> RealRoots:
    """Real roots at the current mpmath precision (``digits`` significant).

    With ``seeds`` (the midpoints of the exact isolating intervals), each is
    refined by Newton on the high-precision octic; the result is kept only if
    every seed converges to a distinct root, otherwise the full polynomial
    solve below decides.

    mpmath's polyroots (Durand-Kerner) finds all eight; a root counts as real
    when its imaginary part is below 10^(-digits/2) relative, and any root in
    the doubt band is decided by exact isolation instead.
    """
    scale = max(abs(c) for c in r)
    if scale == 0:
        return _certified([float(m) for m in M])
    rn = [c / scale for c in r]
    if seeds is not None:
        ys = [_newton_octic(rn, s, digits) for s in seeds]
        sep = mp.mpf(10) ** (-(digits // 2))
        if all(v is not None for v in ys):
            ys.sort()
            pairs = zip(ys, ys[1:], strict=False)
            if all(b - a > sep * max(1, abs(b)) for a, b in pairs):
                return RealRoots(y=ys, method="mpmath (Newton from the seeds)")
    lead = 0
    while abs(rn[lead]) < mp.mpf(10) ** (-digits):
        lead += 1
    roots = mp.polyroots(rn[lead:], maxsteps=400, extraprec=4 * digits)
    real_tol = mp.mpf(10) ** (-(digits // 2))
    doubt_tol = mp.mpf(10) ** (-4)
    real, doubt = [], lead > 0
    for z in roots:
        z = mp.mpc(z)
        rel = abs(z.imag) / max(1, abs(z))
        if rel <= real_tol:
            real.append(z.real)
        elif rel < doubt_tol:
            doubt = True
    real.sort()
    if doubt:
        return _certified(M)
    return RealRoots(y=real, method="mpmath")
