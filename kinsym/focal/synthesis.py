"""Synthesis of the focal six-bar from the four-bar, eqs. (19a)-(20), numerically.

Kernels come from :mod:`kinsym.focal.kernels`; nothing here simplifies.  The
four-bar is :class:`kinsym.linkage.FourBar` (Fig. 7); S = (s, 0).

Assumptions stated where the paper leaves them open:

* The straight-ahead configuration is sigma1 = pi/2 - beta (eq. 7 at phi1 = 0);
  for a = b, beta follows from eq. (6), sin(beta) = (d - a3)/(2a), with the
  signed a3 = -c for a crossed linkage (Table 1's a3 < 0) and +c for an open
  one.  The four-bar's branch is the one through that configuration.
* Of the two roots of the quadratic in lambda both are reported; the chosen
  one is ``root="short"`` (the larger lambda, i.e. the shorter links m = a/lambda,
  the paper's choice) unless asked otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from kinsym.errors import InputError, NumericalError, check_positive, collect
from kinsym.focal.kernels import kernels
from kinsym.focal.position import STEERING_RANGE_DEG
from kinsym.linkage import FourBar

__all__ = [
    "FourBar",
    "FocalSixBar",
    "fourbar_from_lengths",
    "synthesize",
    "lambda_roots",
    "paper_example",
    "PAPER_EXAMPLE",
    "STEERING_RANGE_DEG",
]

#: The paper's Sec. 3 example (Table 1, linkage 2) and s (paper values, inputs).
PAPER_EXAMPLE = {"a": 2.4502, "b": 2.4502, "c": 2.8543, "d": 1.0, "s": 0.5}


def fourbar_from_lengths(a: float, b: float, c: float, d: float, *,
                         beta_deg: float | None = None,
                         crossed: bool = True) -> FourBar:
    """The four-bar; beta from eq. (6) when a = b and ``beta_deg`` is None.

    Eq. (6) with a2 = a4 = a, a1 = d and signed a3 = -c (crossed) or +c:
    sin(beta) = (d - a3) / (2 a).
    """
    a, b, c, d = collect([(check_positive, "a", a), (check_positive, "b", b),
                          (check_positive, "c", c), (check_positive, "d", d)])
    if beta_deg is None:
        if not math.isclose(a, b, rel_tol=0, abs_tol=1e-12):
            raise InputError(f"beta is required when a={a} != b={b}; allowed: give "
                             "--beta (deg) or a = b (eq. 6)")
        a3 = -c if crossed else c
        sb = float(kernels().sin_beta(a, a3, d))
        if not -1 < sb < 1:
            raise InputError(
                f"eq. (6) gives sin(beta)=(d - a3)/(2a)={sb:.6g} for a={a}, c={c}, "
                f"d={d} ({'crossed' if crossed else 'open'}); allowed: |sin(beta)| < 1")
        beta = math.asin(sb)
    else:
        beta = math.radians(check_positive("beta_deg", beta_deg, upper=90))
    return FourBar(a, b, c, d, beta, crossed)


def lambda_roots(
    a: float, b: float, c: float, d: float, s: float
) -> tuple[float, float]:
    """Both roots (larger first) of the quadratic in lambda from (19a)-(19b).

    Raises InputError when they are complex (no focal six-bar for this s).
    """
    K = kernels()
    mu = s / (d - s)
    D = float(K.discriminant(a, b, c, d, mu))
    if D < 0:
        raise InputError(f"s={s} gives complex lambda (discriminant {D:.6g}); allowed: "
                         "s with a real focal six-bar")
    l1, l2 = (float(x) for x in K.lambda_roots(a, b, c, d, mu))
    return l1, l2


@dataclass(frozen=True)
class FocalSixBar:
    """The focal six-bar APFSDQF of Fig. 7: AP = m, DQ = n, PF = p, QF = q, SF = r.

    ``mu`` = s/(d - s) = mp/(nq) (eq. 19b); ``lambdas`` both roots (larger
    first), ``lambda_`` the chosen one; ``fourbar`` the original linkage.
    """

    fourbar: FourBar
    s: float
    lambda_: float
    lambdas: tuple[float, float]
    m: float
    n: float
    p: float
    q: float
    r: float

    @property
    def mu(self) -> float:
        return self.s / (self.fourbar.d - self.s)

    @property
    def d(self) -> float:
        return self.fourbar.d

    def lengths(self) -> dict[str, float]:
        return {"m": self.m, "n": self.n, "p": self.p, "q": self.q, "r": self.r}

    def balance(self, *, with_ground: bool = True) -> float:
        """Longest / shortest link; the ground counts as AS, SD (and AD)."""
        L = [self.m, self.n, self.p, self.q, self.r]
        if with_ground:
            L += [self.s, self.d - self.s, self.d]
        return max(L) / min(L)


def synthesize(fourbar: FourBar, s: float, *, root: str | int = "short") -> FocalSixBar:
    """The focal six-bar of ``fourbar`` with pivot S at distance ``s`` from A.

    Eqs. (19a)-(19b) -> quadratic in lambda; m, n, p, q from (19a)-(19b) and
    r from eq. (20), all as derived in :mod:`kinsym.focal.derive_focal`.
    ``root``: "short" (larger lambda), "long" (smaller) or 0/1 (index into
    ``lambdas``).
    """
    s = check_positive("s", s, upper=fourbar.d)
    l1, l2 = lambda_roots(fourbar.a, fourbar.b, fourbar.c, fourbar.d, s)
    idx = {"short": 0, "long": 1, 0: 0, 1: 1}.get(root)
    if idx is None:
        raise InputError(
            f"root={root!r} is not allowed; allowed: 'short', 'long', 0, 1")
    lam = (l1, l2)[idx]
    if lam <= 1:
        raise InputError(f"lambda={lam:.6g} <= 1 gives imaginary p, q (s={s}); "
                         "allowed: a root lambda > 1")
    K = kernels()
    m, n, p, q = (float(x) for x in K.mnpq(lam, fourbar.a, fourbar.b, fourbar.d, s))
    rr = float(K.r2(m, n, p, q, fourbar.d))
    if not rr > 0:
        raise NumericalError(f"r^2={rr:.6g} <= 0 for s={s}, lambda={lam:.6g}")
    return FocalSixBar(fourbar, s, lam, (l1, l2), m, n, p, q, math.sqrt(rr))


def paper_example(*, root: str | int = "short") -> FocalSixBar:
    """The paper's six-bar: a = b = 2.4502, c = 2.8543, d = 1, s = 0.5 (Sec. 3.1).

    beta from eq. (6) with a3 = -2.8543 (crossed, Table 1 linkage 2).
    """
    e = PAPER_EXAMPLE
    fb = fourbar_from_lengths(e["a"], e["b"], e["c"], e["d"], crossed=True)
    return synthesize(fb, e["s"], root=root)
