"""The focal six-bar equivalent of a four-bar, eqs. (19a)-(20), derived (Sec. 3.1).

Points of the plane are complex numbers; a unit vector e^{i theta} is a symbol
(``u`` for AP/AB, ``v`` for DQ/DC) whose conjugate is ``1/u``.  A squared
distance is then a Laurent polynomial in u, v, and "identically in theta1,
theta2" means "coefficient by coefficient".

Step 1 (Sec. 2, eq. 4): the four-bar's loop closure |C - B|^2 - c^2 with
A = 0, D = d, B = a u, C = d + b v.
Step 2 (focal ansatz, [17]): the coupler joint F sees P and Q under the angle
that tracks the angle between AP and DQ, Q - F = -(q/p)(v/u)(P - F) with
P = m u, Q = d + n v.  This is linear in F, so F(u, v) is rational; F is at
distance p from P (and q from Q) exactly where g = |Q - P|^2 - |p u + q v|^2 vanishes.
Step 3 (eq. 19a): g = 0 and the four-bar's closure are the same curve
(theta_i = sigma_i) iff closure = lambda g coefficient by coefficient.
Step 4 (eqs. 19b, 20): a fixed pivot S = s on AD with |F - S| = r on that
curve: |N|^2 - r^2 |Den|^2 = kappa g u v conj(u v) identically (F - S =
N/Den).  Three coefficients give s, kappa and r^2; the fourth then vanishes.
Step 5: m, n from the u and v harmonics of (19a), p from (19b), q from the
u/v harmonic; the constant harmonic is then a quadratic in lambda.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from kinsym.derived import Derivation

__all__ = [
    "a", "b", "c", "d", "s", "m", "n", "p", "q", "lambda_", "mu", "kappa", "u", "v",
    "HARMONICS", "FocalEquivalent", "derive", "printed_19a", "printed_20",
]

a, b, c, d, s = sp.symbols("a b c d s", positive=True)
m, n, p, q = sp.symbols("m n p q", positive=True)
lambda_ = sp.Symbol("lambda", positive=True)
mu = sp.Symbol("mu", positive=True)  # s/(d - s), eq. (19b)
kappa = sp.Symbol("kappa")
u, v = sp.symbols("u v")  # e^{i sigma1}, e^{i sigma2}
_r2 = sp.Symbol("r2", positive=True)
#: Harmonics u^i v^j of eq. (19a), one per printed ratio (the others are
#: their complex conjugates): ab/(mn+pq), a/m, b/n, (a^2+b^2-c^2+d^2)/(...).
HARMONICS = ((1, -1), (1, 0), (0, 1), (0, 0))


def _conj(expr: sp.Expr) -> sp.Expr:
    """Complex conjugate for real parameters and unimodular u, v."""
    return expr.subs({u: 1 / u, v: 1 / v}, simultaneous=True)


def _abs2(z: sp.Expr) -> sp.Expr:
    return sp.expand(z * _conj(z))


def _coeffs(expr: sp.Expr, shift: int = 2) -> dict[tuple[int, int], sp.Expr]:
    """Laurent coefficients {(i, j): c} of expr = sum c u^i v^j."""
    poly = sp.Poly(sp.expand(expr * u**shift * v**shift), u, v)
    return {(i - shift, j - shift): cf for (i, j), cf in poly.terms()}


def _P_Q():
    return m * u, d + n * v


def _sf(F: sp.Expr, g: sp.Expr) -> sp.Expr:
    """|N|^2 - r^2 |Den|^2 - kappa g u v conj(u v) with F - s = N/Den, in the
    unknowns s, kappa and r^2 (unexpanded)."""
    N, den = sp.fraction(sp.together(F - s))
    return N * _conj(N) - _r2 * den * _conj(den) - kappa * g * u * v * _conj(u * v)


def _sf_identity(F: sp.Expr, g: sp.Expr) -> dict[tuple[int, int], sp.Expr]:
    """Laurent coefficients of :func:`_sf`."""
    return _coeffs(sp.expand(_sf(F, g)))


@dataclass(frozen=True)
class FocalEquivalent(Derivation):
    """Sec. 3.1: the focal conditions and the six-bar's link lengths.

    ``closure``, ``F``, ``g``: Steps 1-2; ``conditions``: (19a) as residuals
    closure - lambda g, one per harmonic of :data:`HARMONICS`; ``s``,
    ``kappa``, ``r2``: Step 4 in (m, n, p, q, d), so s/(d - s) is (19b) and
    r2 is (20); ``quadratic``: Step 5 in lambda (coefficients in a, b, c, d,
    mu); ``lambda_roots``: its roots, larger first; ``m``..``r``: the link
    lengths in (lambda, a, b, d, s).
    """

    SYMBOLS = (a, b, c, d, s, m, n, p, q, lambda_, mu, u, v)

    closure: sp.Expr
    F: sp.Expr
    g: sp.Expr
    conditions: tuple[sp.Expr, ...]
    s: sp.Expr
    kappa: sp.Expr
    r2: sp.Expr
    quadratic: sp.Expr
    lambda_roots: tuple[sp.Expr, ...]
    m: sp.Expr
    n: sp.Expr
    p: sp.Expr
    q: sp.Expr
    r: sp.Expr

    def links(self) -> dict[sp.Symbol, sp.Expr]:
        return {m: self.m, n: self.n, p: self.p, q: self.q}

    def _both(self) -> dict[str, sp.Expr]:
        """The identities that the proof and the spot check state alike."""
        P, Q = _P_Q()
        out: dict[str, sp.Expr] = {
            "closure (eq. 4)": self.closure - (_abs2(d + b * v - a * u) - c**2),
            "focal ansatz": sp.together(Q - self.F + (q / p) * (v / u) * (P - self.F)),
            "g (|Q-P|^2 - |pu+qv|^2)": self.g - (_abs2(Q - P) - _abs2(p * u + q * v)),
        }
        w = _abs2(p * u + q * v)
        for name, X, k in (("PF", P, p), ("QF", Q, q)):
            out[f"|{name}|^2 - {k}^2 = {k}^2 g/|pu+qv|^2"] = (
                _abs2(X - self.F) - k**2 - k**2 * self.g / w)
        out["(19b) s/(d-s) = mp/(nq)"] = self.s / (d - self.s) - m * p / (n * q)
        links = self._links_at_mu()
        for h, e in zip(HARMONICS[:3], self.conditions[:3], strict=True):
            out[f"lengths solve (19a) {h}"] = e.subs(links)
        out["lengths solve (19b)"] = links[p] / links[q] - mu * links[n] / links[m]
        for i, root in enumerate(self.lambda_roots):
            out[f"lambda root {i}"] = self.quadratic.subs(lambda_, root)
        out["r^2 = (20)"] = self.r**2 - self.r2.subs(self.links())
        return out

    def _links_at_mu(self) -> dict[sp.Symbol, sp.Expr]:
        return {k: e.subs(s, d * mu / (1 + mu)) for k, e in self.links().items()}

    def _solved(self) -> dict[sp.Symbol, sp.Expr]:
        return {s: self.s, kappa: self.kappa, _r2: self.r2}

    def residuals(self):
        out: dict[str, sp.Expr | bool] = dict(self._both())
        cf = _coeffs(self.closure - lambda_ * self.g)
        for h, e in zip(HARMONICS, self.conditions, strict=True):
            out[f"(19a) harmonic {h}"] = cf.get(h, 0) - e
            out[f"(19a) conjugate {h}"] = cf.get((-h[0], -h[1]), 0) - e
        out["(19a) no other harmonic"] = len(cf) == 7
        for h, e in _sf_identity(self.F, self.g).items():
            out[f"|SF| = r, harmonic {h}"] = e.subs(self._solved())
        links = self._links_at_mu()
        const = sp.numer(sp.together(sp.expand(self.conditions[3].subs(links))))
        ratio = sp.cancel(const / self.quadratic)
        out["(19a) constant harmonic = quadratic"] = ratio != 0 and not ratio.has(
            lambda_)
        out["quadratic of degree 2"] = sp.degree(self.quadratic, lambda_) == 2
        return out

    def spot_residuals(self):
        """The same identities for loaded data, free of coefficient
        extraction: a Laurent polynomial in u, v vanishes coefficient by
        coefficient iff it vanishes at every (u, v), so (19a) harmonic by
        harmonic is one identity (its 7 terms), |SF| = r another; and the
        quadratic's roots are those of the constant harmonic."""
        out: dict[str, sp.Expr | bool] = dict(self._both())
        # HARMONICS ends with the constant one, (0, 0)
        *pairs, (_, e0) = zip(HARMONICS, self.conditions, strict=True)
        laurent = e0 + sum(e * (u**i * v**j + u**-i * v**-j) for (i, j), e in pairs)
        out["(19a) harmonic by harmonic"] = self.closure - lambda_ * self.g - laurent
        out["|SF| = r"] = _sf(self.F, self.g).subs(self._solved())
        const = self.conditions[3].subs(self._links_at_mu())
        for i, root in enumerate(self.lambda_roots):
            out[f"(19a) constant harmonic at lambda root {i}"] = const.subs(
                lambda_, root)
        out["quadratic of degree 2"] = sp.degree(self.quadratic, lambda_) == 2
        return out


def derive() -> FocalEquivalent:
    """Steps 1-5 from the definitions (nothing typed but the geometry)."""
    closure = _abs2(d + b * v - a * u) - c**2
    P, Q = _P_Q()
    Fs = sp.Symbol("F")
    (F,) = sp.solve(sp.Eq(Q - Fs, -(q / p) * (v / u) * (P - Fs)), Fs)
    F = sp.factor(F)
    g = _abs2(Q - P) - _abs2(p * u + q * v)
    cf = _coeffs(closure - lambda_ * g)
    conditions = tuple(sp.expand(cf[h]) for h in HARMONICS)
    h = _sf_identity(F, g)
    (sol,) = sp.solve([h[(1, 0)], h[(0, 1)], h[(1, -1)]], [s, kappa, _r2], dict=True)
    s_, kappa_, r2 = (sp.factor(sol[x]) for x in (s, kappa, _r2))
    # Step 5: m, n from the u and v harmonics; p from (19b); q from u/v
    (mm,) = sp.solve(conditions[1], m)
    (nn,) = sp.solve(conditions[2], n)
    (pp,) = sp.solve(sp.Eq(mu, m * p / (n * q)), p)
    pp = pp.subs({m: mm, n: nn})
    q2 = sp.Symbol("q2", positive=True)
    (q2sol,) = sp.solve(sp.expand(conditions[0].subs({m: mm, n: nn, p: pp}))
                        .subs(q**2, q2), q2)
    const = sp.expand(conditions[3].subs({m: mm, n: nn, p: pp})).subs(q**2, q2sol)
    poly = sp.Poly(sp.numer(sp.together(sp.expand(const))), lambda_)
    poly = sp.Poly(sp.factor(poly.as_expr() / lambda_ ** min(
        k[0] for k in poly.monoms())), lambda_)
    quadratic = sp.expand(poly.as_expr() / poly.LC() * d**2)
    A2, A1, A0 = sp.Poly(quadratic, lambda_).all_coeffs()
    disc = sp.sqrt(A1**2 - 4 * A2 * A0)
    roots = ((-A1 + disc) / (2 * A2), (-A1 - disc) / (2 * A2))
    # the positive roots of p^2 and q^2, with mu = s/(d - s)
    mu_s = s / (d - s)
    p_len = sp.sqrt(sp.together((pp**2).subs(q**2, q2sol).subs(mu, mu_s)))
    q_len = sp.sqrt(sp.together(q2sol.subs(mu, mu_s)))
    lengths = {m: mm, n: nn, p: p_len, q: q_len}
    r = sp.sqrt(r2.subs(lengths, simultaneous=True))
    return FocalEquivalent(closure, F, g, conditions, s_, kappa_, r2, quadratic,
                           roots, mm, nn, p_len, q_len, r)


def printed_19a() -> list[sp.Expr]:
    """Eq. (19a) as printed, as expressions equal to zero (reference only)."""
    return [
        a * b - lambda_ * (m * n + p * q),
        a - lambda_ * m,
        b - lambda_ * n,
        a**2 + b**2 - c**2 + d**2 - lambda_ * (m**2 + n**2 - p**2 - q**2 + d**2),
    ]


def printed_20() -> sp.Expr:
    """Eq. (20) as printed, r^2 (reference only)."""
    return (m**2 * n**2 * (p**2 + q**2) + (m**2 + n**2) * p**2 * q**2
            + m * n * p * q * (m**2 + n**2 + p**2 + q**2 - d**2)) / (m * p + n * q) ** 2
