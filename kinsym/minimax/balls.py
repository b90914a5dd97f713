"""What the minimax proof logs' checkers share: ball helpers (python-flint
``arb`` at the ambient precision, read and never set), the printer that
lambdifies a derivation for balls, the log format's constants, its errors
and its parsing helpers. Imports nothing of the searches.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import flint
from flint import arb
from sympy.printing.pycode import PythonCodePrinter

from kinsym.errors import InputError, NumericalError

__all__ = ["FORMAT", "VERSION", "VERSIONS", "MAX_BOXES", "MAX_CELLS", "MAX_BYTES",
           "ProofLogError", "ProofFailure", "Verified", "check_precision",
           "interval", "lower_float", "upper_float", "to_rad", "taylor_abs_upper"]

FORMAT = "kinsym-minimax-proof"
VERSION = 2
VERSIONS = (1, 2)  # 2 adds the weights of the combined bound
MAX_BOXES = 1_000_000  # a log beyond these sizes is refused, not read
MAX_CELLS = 1_000_000
MAX_BYTES = 200 * 2**20


class ProofLogError(InputError):
    """A proof log that is not one (unreadable, malformed, out of range)."""


class ProofFailure(NumericalError):
    """A well-formed proof log whose claim does not re-prove (the CLI prints
    it as "proof failed" and exits 1)."""

    label = "proof failed"
    exit_code = 1


def check_precision() -> int:
    """The ambient Arb precision in bits; refused below 53 (never set here:
    it is process-wide)."""
    prec = int(flint.ctx.prec)
    if prec < 53:
        raise NumericalError(f"flint.ctx.prec is {prec} bits; allowed: >= 53 bits "
                             "(the certificate reads the ambient precision and "
                             "never sets it)")
    return prec


class _ArbMath:
    """The ``math`` namespace of the Arb kernels."""

    @staticmethod
    def sin(t):
        return t.sin()

    @staticmethod
    def cos(t):
        return t.cos()


class _ArbPrinter(PythonCodePrinter):
    """Exact constants (a rational as arb(p) / q) and powers as products (a
    ball's ``**`` overestimates), so every evaluation is an enclosure."""

    def _print_Rational(self, expr):
        return f"(arb({expr.p}) / {expr.q})"

    def _print_Integer(self, expr):
        return f"arb({expr.p})"

    def _print_Float(self, expr):
        raise TypeError(f"inexact constant {expr} in a certified kernel")

    def _print_Pow(self, expr, rational=False):
        e = expr.exp
        if e.is_Integer and 1 <= abs(int(e)) <= 8:
            base = f"({self._print(expr.base)})"
            # parenthesised: a / x**2 must not print as a / (x)*(x)
            prod = "*".join([base] * abs(int(e)))
            return f"({prod})" if int(e) > 0 else f"(arb(1) / ({prod}))"
        raise TypeError(f"power {expr} in a certified kernel")


def interval(lo: float, hi: float) -> arb:
    """The ball enclosing the real interval [lo, hi] (floats taken exactly)."""
    return arb(lo).union(arb(hi))


def lower_float(x: arb) -> float:
    """A float <= every point of the ball x."""
    lo = x.lower()
    f = float(lo)
    if not arb(f) <= lo:
        f = math.nextafter(f, -math.inf)
    return f


def upper_float(x: arb) -> float:
    """A float >= every point of the ball x."""
    hi = x.upper()
    f = float(hi)
    if not arb(f) >= hi:
        f = math.nextafter(f, math.inf)
    return f


def to_rad(deg: arb) -> arb:
    return deg * arb.pi() / 180


def taylor_abs_upper(a: arb, b: arb, c: arb, r: arb) -> arb:
    """An upper bound of |f(m + t)| over |t| <= r when f(m + t) = a + b t +
    c(t) t^2 with a, b the value and slope at m and c(t) in the ball c (half
    the second derivative over the cell; Taylor's theorem with the Lagrange
    remainder). For each sign s of f: s f <= (s a) + (s b) t + (s c)_hi t^2,
    bounded by (s a) + |b| r + max((s c)_hi, 0) r^2 and, where (s c)_hi < 0
    (a peak: the quadratic is concave), by its vertex value (s a) + b^2 /
    (4 |(s c)_hi|), whose error is third order in r, not second."""
    out = None
    for sg in (1, -1):
        aa, chi = (sg * a).upper(), (sg * c).upper()
        lin = aa + b.abs_upper() * r + (chi if chi > 0 else arb(0)) * r * r
        best = lin.upper()
        if chi < 0:
            vert = (aa + b * b / (4 * abs(chi))).upper()
            if vert < best:
                best = vert
        out = best if out is None or best > out else out
    return out


# ---------------------------------------------------------------- the log

@dataclass(frozen=True)
class Verified:
    """What the log proves: the enclosure [lower_deg, upper_deg] of the
    minimum, over the design box, of the maximum steering error (deg)."""

    lower_deg: float
    upper_deg: float
    n_boxes: int
    n_excluded: int
    n_cells: int
    design: dict[str, float]
    box: dict[str, list[float]]
    mechanism: str = "four-bar"


def _fail(msg: str):
    raise ProofLogError(f"proof log: {msg}")


def _num(v: Any, what: str) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float):
        _fail(f"{what}={v!r} is not a number; allowed: a finite real")
    try:
        f = float(v)
    except OverflowError:
        f = math.inf
    if not math.isfinite(f):
        _fail(f"{what}={v!r} is not finite; allowed: a finite real")
    return f


def _pair(v: Any, what: str) -> tuple[float, float]:
    if not isinstance(v, list) or len(v) != 2:
        _fail(f"{what}={v!r:.60} is not a [lo, hi] pair; allowed: two reals")
    lo, hi = _num(v[0], what), _num(v[1], what)
    if lo > hi:
        _fail(f"{what}=[{lo!r}, {hi!r}] has lo > hi; allowed: lo <= hi")
    return lo, hi


def _get(d: Any, key: str, what: str):
    if not isinstance(d, dict) or key not in d:
        _fail(f"{what} has no '{key}'; allowed: the {FORMAT} format")
    return d[key]


