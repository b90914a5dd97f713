"""Certified real-root isolation of the octic (16) in exact arithmetic.

The float moments are exact binary rationals; the octic coefficients are
evaluated from them exactly (fmpq) with the derived polynomials, and FLINT's
``arb_fmpz_poly_complex_roots`` isolates *all* roots in disjoint balls, the
real ones with an imaginary part of exactly zero, multiplicities included.
That proves how many real critical points the data set has.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from functools import cache

import flint
import sympy as sp

from kinsym.errors import NumericalError
from kinsym.fourbar.kernels import _octic_exprs, octic_cse
from kinsym.symbols import moment_symbols

__all__ = ["Certificate", "exact_octic", "certify_octic", "to_fmpq"]


def to_fmpq(v) -> flint.fmpq:
    """The exact rational value of a float or mpf (no rounding)."""
    fr = Fraction(v) if isinstance(v, float | int) else Fraction(*_mpf_ratio(v))
    return flint.fmpq(fr.numerator, fr.denominator)


def _mpf_ratio(v) -> tuple[int, int]:
    # mpf._mpf_ = (sign, mantissa, exponent, bitcount): exact, sign included
    # (mpf.man_exp drops the sign)
    sign, man, exp, _bc = v._mpf_
    man = -int(man) if sign else int(man)
    return (man * 2**exp, 1) if exp >= 0 else (man, 2**-exp)


@cache
def _exact_hessian():
    from kinsym.fourbar.derivation import bundle
    from kinsym.symbols import x, y

    b = bundle()
    return sp.lambdify((x, y, moment_symbols()), [b["hxx"], b["hxy"], b["hyy"]],
                       modules=[{}])


@cache
def _exact_kernel():
    reps, reduced = octic_cse()
    return sp.lambdify([moment_symbols()], _octic_exprs(), modules=[{}],
                       cse=lambda _e: (reps, reduced))


def exact_octic(M) -> list[flint.fmpq]:
    """[r8, ..., r0] exactly, from the (float or mpf) moments ``M``."""
    return [flint.fmpq(v) for v in _exact_kernel()([to_fmpq(m) for m in M])]


@dataclass(frozen=True)
class Certificate:
    """Proof of the real-root count of the octic for given moments."""

    method: str
    degree: int  # exact degree (< 8 means roots at infinity)
    n_real: int  # distinct real roots
    n_complex: int  # distinct non-real roots
    intervals: list[tuple[float, float, int]]  # (lo, hi, multiplicity), real roots
    r0_is_zero: bool  # y = 0 is a root of the octic itself
    complex_multiplicity: int = 0  # non-real roots counted with multiplicity
    origin_simple: bool = True  # Hessian of z at (0, 0) nonsingular, exactly

    @property
    def bezout(self) -> dict:
        """All 9 = 3 x 3 solutions of (11a)-(11b) in the projective plane.

        The origin (a2 = 0) is always one; the roots of the octic, with
        multiplicity, are the finite others; 8 - degree lie at infinity.
        """
        real_mult = sum(m for *_, m in self.intervals)
        finite = real_mult + self.complex_multiplicity
        origin = 1 if self.origin_simple else None
        return {"bezout_number": 9,
                "origin": {"count": 1, "multiplicity": origin if origin else ">= 2"},
                "finite_nonorigin_with_multiplicity": finite,
                "real_with_multiplicity": real_mult,
                "complex_with_multiplicity": self.complex_multiplicity,
                "at_infinity": 8 - self.degree,
                "accounted": (finite + (8 - self.degree) + 1 == 9)
                if self.origin_simple else None}

    def to_dict(self) -> dict:
        return {"method": self.method, "degree": self.degree,
                "real_roots_proven": self.n_real,
                "complex_roots": self.n_complex,
                "isolating_intervals": [list(t) for t in self.intervals],
                "octic_has_root_y0": self.r0_is_zero,
                "bezout": self.bezout}


def certify_octic(M, prec_bits: int = 128) -> Certificate:
    """Isolate every root of the exact octic; raise NumericalError if FLINT
    cannot separate them (it raises only for a zero polynomial)."""
    coeffs = exact_octic(M)
    poly = flint.fmpq_poly(list(reversed(coeffs)))  # FLINT wants low -> high
    if poly.degree() < 1:
        raise NumericalError("the octic vanishes identically for this data set "
                             "(degenerate data: cannot certify)")
    old = flint.ctx.prec
    try:
        flint.ctx.prec = prec_bits
        roots = poly.complex_roots()
    finally:
        flint.ctx.prec = old
    real, n_complex, c_mult = [], 0, 0
    for root, mult in roots:
        if root.imag == 0:
            re = root.real
            # round outward so the float interval still contains the root
            lo = math.nextafter(float(re.mid() - re.rad()), -math.inf)
            hi = math.nextafter(float(re.mid() + re.rad()), math.inf)
            real.append((lo, hi, int(mult)))
        else:
            n_complex += 1
            c_mult += int(mult)
    real.sort()
    # disjointness of the real intervals is part of the proof
    for (_, h1, _), (l2, _, _) in zip(real, real[1:], strict=False):
        if not h1 < l2:
            raise NumericalError("isolating intervals overlap; raise prec_bits")
    hxx, hxy, hyy = (flint.fmpq(v) for v in _exact_hessian()(
        flint.fmpq(0), flint.fmpq(0), [to_fmpq(m) for m in M]))
    return Certificate(method="flint arb_fmpz_poly_complex_roots on exact "
                       "rational moments", degree=poly.degree(),
                       n_real=len(real), n_complex=n_complex, intervals=real,
                       r0_is_zero=coeffs[-1] == 0, complex_multiplicity=c_mult,
                       origin_simple=hxx * hyy - hxy * hxy != 0)
