"""The focal six-bar equivalent of a four-bar, eqs. (19a)-(29), derived (sympy only).

Points of the plane are complex numbers; a unit vector e^{i theta} is a symbol
(``u`` for AP/AB, ``v`` for DQ/DC) whose conjugate is ``1/u``.  A squared
distance is then a Laurent polynomial in u, v and "identically in theta1,
theta2" means "coefficient by coefficient".

Step 1 (Sec. 2, eq. 4): four-bar loop closure |C - B|^2 - c^2 with A = 0,
D = d, B = a u, C = d + b v.
Step 2 (focal ansatz, [17]): the six-bar's coupler joint F sees P and Q under
the angle that tracks the angle between AP and DQ: Q - F = -(q/p)(v/u)(P - F)
with P = m u, Q = d + n v.  This is linear in F, so F(u, v) is rational; F is
at distance p from P (and q from Q) exactly when g = |Q - P|^2 - |p u + q v|^2
vanishes.
Step 3 (eq. 19a): g = 0 and the four-bar's closure describe the same curve
(theta_i = sigma_i) iff closure = lambda * g coefficient by coefficient.
Step 4 (eqs. 19b, 20): a fixed pivot S = s on AD with |F - S| = r on that
curve: |N|^2 - r^2 |Den|^2 = kappa * g * u v conj(u v) identically (F - S =
N/Den).  Three coefficients give s, kappa and r^2; the fourth (constant term)
then vanishes identically, which is checked.
Step 5: with m = a/lambda, n = b/lambda and p = mu b q / a (19b) the two
remaining equations of (19a) reduce to a quadratic in lambda.
Step 6 (eqs. 22-29): spiral similarities about A and D that keep S' common.
Step 7: the dyad (circle-circle) kernel used by all position analysis.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

__all__ = [
    "a", "b", "c", "d", "s", "m", "n", "p", "q", "r", "lambda_", "mu", "kappa",
    "u", "v",
    "fourbar_closure",
    "focal_point",
    "focal_closure",
    "conditions_19a",
    "printed_19a",
    "sf_conditions",
    "printed_20",
    "lambda_quadratic",
    "lambda_roots",
    "link_lengths",
    "dyad_coefficients",
    "general_maps",
    "equilateral_condition",
]

a, b, c, d, s = sp.symbols("a b c d s", positive=True)
m, n, p, q, r = sp.symbols("m n p q r", positive=True)
lambda_ = sp.Symbol("lambda", positive=True)
mu = sp.Symbol("mu", positive=True)  # s/(d - s), eq. (19b)
kappa = sp.Symbol("kappa")
u, v = sp.symbols("u v")  # e^{i sigma1}, e^{i sigma2}
_r2 = sp.Symbol("r2", positive=True)


def _conj(expr: sp.Expr) -> sp.Expr:
    """Complex conjugate for real parameters and unimodular u, v."""
    return expr.subs({u: 1 / u, v: 1 / v}, simultaneous=True)


def _abs2(z: sp.Expr) -> sp.Expr:
    return sp.expand(z * _conj(z))


def _coeffs(expr: sp.Expr, shift: int = 2) -> dict[tuple[int, int], sp.Expr]:
    """Laurent coefficients {(i, j): c} of expr = sum c u^i v^j."""
    poly = sp.Poly(sp.expand(expr * u**shift * v**shift), u, v)
    return {(i - shift, j - shift): cf for (i, j), cf in poly.terms()}


def fourbar_closure() -> sp.Expr:
    """Step 1: |C - B|^2 - c^2 for ABCD of Fig. 7 (Laurent polynomial in u, v)."""
    return _abs2(d + b * v - a * u) - c**2


@cache
def focal_point() -> sp.Expr:
    """Step 2: F(u, v) = u (p d + (m q + n p) v) / (p u + q v) (complex)."""
    F = sp.Symbol("F")
    P, Q = m * u, d + n * v
    (sol,) = sp.solve(sp.Eq(Q - F, -(q / p) * (v / u) * (P - F)), F)
    return sp.factor(sol)


@cache
def focal_closure() -> sp.Expr:
    """Step 2: g = |Q - P|^2 - |p u + q v|^2; |PF| = p holds iff g = 0.

    Checked: numerator(|P - F|^2 - p^2) = p^2 |p u + q v|^2-factor times g.
    """
    P, Q = m * u, d + n * v
    g = _abs2(Q - P) - _abs2(p * u + q * v)
    num = sp.numer(sp.together(_abs2(P - focal_point()) - p**2))
    ratio = sp.cancel(num / sp.expand(g * u * v))
    if sp.Poly(ratio, u, v).free_symbols & {d, m, n}:
        raise ArithmeticError("|PF| = p is not equivalent to g = 0")
    return g


@cache
def conditions_19a() -> dict[tuple[int, int], sp.Expr]:
    """Step 3: coefficients of closure - lambda g (each = 0), one per harmonic."""
    cf = _coeffs(fourbar_closure() - lambda_ * focal_closure())
    return {k: sp.expand(e) for k, e in cf.items() if k >= (0, -1) and k[0] >= 0}


def printed_19a() -> list[sp.Expr]:
    """Eq. (19a) as printed, as expressions equal to zero (lambda times denom)."""
    return [
        a * b - lambda_ * (m * n + p * q),
        a - lambda_ * m,
        b - lambda_ * n,
        a**2 + b**2 - c**2 + d**2 - lambda_ * (m**2 + n**2 - p**2 - q**2 + d**2),
    ]


@cache
def sf_conditions() -> dict[str, sp.Expr]:
    """Step 4: ``{"s": ..., "kappa": ..., "r2": ..., "residual": 0}``.

    s, kappa, r^2 solve the u, v and u/v coefficients; the constant
    coefficient with them substituted is returned as ``residual`` (proved 0).
    """
    N, den = sp.fraction(sp.together(focal_point() - s))
    N, den = sp.expand(N), sp.expand(den)
    h = N * _conj(N) - _r2 * den * _conj(den) - kappa * focal_closure() * u * v * _conj(
        u * v
    )
    cf = _coeffs(sp.expand(h))
    (sol,) = sp.solve([cf[(1, 0)], cf[(0, 1)], cf[(1, -1)]], [s, kappa, _r2], dict=True)
    residual = sp.simplify(cf[(0, 0)].subs(sol))
    if residual != 0:
        raise ArithmeticError("|SF| = r is not constant on the focal curve")
    return {"s": sp.factor(sol[s]), "kappa": sp.factor(sol[kappa]),
            "r2": sp.factor(sol[_r2]), "residual": residual}


def printed_20() -> sp.Expr:
    """Eq. (20) as printed (r^2)."""
    return (m**2 * n**2 * (p**2 + q**2) + (m**2 + n**2) * p**2 * q**2
            + m * n * p * q * (m**2 + n**2 + p**2 + q**2 - d**2)) / (m * p + n * q) ** 2


@cache
def lambda_quadratic() -> sp.Poly:
    """Step 5: the quadratic in lambda, coefficients in a, b, c, d, mu.

    m = a/lambda, n = b/lambda (19a); p = mu b q / a (19b, mu = s/(d-s));
    q^2 from the ab/(mn+pq) ratio; the E/(...) ratio then is quadratic.
    """
    e = conditions_19a()
    q2 = sp.Symbol("q2", positive=True)
    sub = {m: a / lambda_, n: b / lambda_}
    eq_pq = sp.expand(e[(1, -1)].subs(sub).subs(p, mu * b * q / a)).subs(q**2, q2)
    (q2sol,) = sp.solve(eq_pq, q2)
    eq_e = e[(0, 0)].subs(sub).subs(p, mu * b * q / a)
    eq_e = sp.expand(eq_e).subs(q**2, q2sol)
    num = sp.numer(sp.together(sp.expand(eq_e)))
    poly = sp.Poly(sp.expand(num), lambda_)
    # strip the content common to all coefficients (a power of lambda, mu)
    poly = sp.Poly(sp.factor(poly.as_expr() / lambda_ ** min(
        k[0] for k in poly.monoms())), lambda_)
    if poly.degree() != 2:
        raise ArithmeticError(f"expected a quadratic in lambda, got {poly}")
    lead = poly.LC()
    return sp.Poly(sp.expand(poly.as_expr() / lead * d**2), lambda_)


@cache
def lambda_roots() -> tuple[sp.Expr, sp.Expr]:
    """Both roots (larger first) of :func:`lambda_quadratic` (closed form)."""
    A2, A1, A0 = lambda_quadratic().all_coeffs()
    disc = A1**2 - 4 * A2 * A0
    return ((-A1 + sp.sqrt(disc)) / (2 * A2), (-A1 - sp.sqrt(disc)) / (2 * A2))


@cache
def link_lengths() -> dict[str, sp.Expr]:
    """m, n, p, q, r in terms of (lambda, a, b, d, s); mu = s/(d - s).

    p^2 = mu b^2 (lambda - 1)/lambda^2 and q^2 = a^2 (lambda - 1)/(mu lambda^2)
    (real only for lambda > 1); r from Step 4 (equal to eq. 20).
    """
    mu_s = s / (d - s)
    mm, nn = a / lambda_, b / lambda_
    pp = sp.sqrt(mu_s * b**2 * (lambda_ - 1)) / lambda_
    qq = sp.sqrt(a**2 * (lambda_ - 1) / mu_s) / lambda_
    rr = sp.sqrt(printed_20().subs({m: mm, n: nn, p: pp, q: qq}, simultaneous=True))
    return {"m": mm, "n": nn, "p": pp, "q": qq, "r": rr}


def dyad_coefficients() -> tuple[sp.Expr, sp.Expr, sp.Expr, tuple[sp.Symbol, ...]]:
    """Step 7: |X - O - l e(theta)|^2 - k^2 = K1 cos + K2 sin + K3.

    Returns (K1, K2, K3, (ox, oy, xx, xy, l, k)); the solution is
    theta = atan2(K2, K1) + eps * acos(-K3 / hypot(K1, K2)), eps = +-1, and the
    dyad assembles iff |K3| <= hypot(K1, K2).
    """
    ox, oy, xx, xy, l, k, th = sp.symbols("ox oy xx xy l k theta", real=True)
    expr = sp.expand((xx - ox - l * sp.cos(th)) ** 2 + (xy - oy - l * sp.sin(th)) ** 2
                     - k**2)
    K1 = expr.coeff(sp.cos(th), 1)
    K2 = expr.coeff(sp.sin(th), 1)
    K3 = sp.expand(expr - K1 * sp.cos(th) - K2 * sp.sin(th))
    K3 = sp.expand(sp.simplify(K3))
    if K3.has(th):
        raise ArithmeticError("dyad closure is not linear in cos, sin")
    return K1, K2, K3, (ox, oy, xx, xy, l, k)


def general_maps() -> dict[str, sp.Expr]:
    """Step 6, eqs. (22)-(29), complex: S' = A + mu e^{i phi1} (S - A), etc.

    The right-hand similarity about D must send S to the same S':
    nu e^{i phi2} = (S' - D)/(S - D), whence nu (eq. 27) and phi2.  Returns
    the complex factor ``z2 = nu e^{i phi2}`` with A = 0, D = d, S = s.
    """
    mu_g, phi1 = sp.symbols("mu_g varphi1", real=True)
    S1 = mu_g * sp.exp(sp.I * phi1) * s
    z2 = sp.simplify((S1 - d) / (s - d))
    return {"S'": S1, "z2": z2, "mu_g": mu_g, "varphi1": phi1}


def equilateral_condition() -> dict[str, sp.Expr]:
    """S' on the perpendicular bisector of AD, S'F' = S'F'' = F'F'' (Sec. 3.2).

    With s = d/2: Re S' = d/2 gives mu_g = 1/cos(phi1); then nu = mu_g and
    phi2 = -phi1 (counter-clockwise), and F'S'F'' = phi1 - phi2 = 60 deg
    gives phi1 = 30 deg.  Returns the solved values (proved by substitution).
    """
    g = general_maps()
    mu_g, phi1 = g["mu_g"], g["varphi1"]
    S1 = g["S'"].subs(s, d / 2)
    (mu_sol,) = sp.solve(sp.Eq(sp.re(sp.expand_complex(S1)), d / 2), mu_g)
    z2 = sp.expand_complex(g["z2"].subs({s: d / 2, mu_g: mu_sol}))
    nu = sp.simplify(sp.sqrt(sp.re(z2) ** 2 + sp.im(z2) ** 2))
    # phi2 = arg z2: tan(phi2) = -tan(phi1) with Re z2 > 0
    tan_phi2 = sp.simplify(sp.im(z2) / sp.re(z2))
    if sp.simplify(tan_phi2 + sp.tan(phi1)) != 0 or sp.simplify(sp.re(z2) - 1) != 0:
        raise ArithmeticError("phi2 != -phi1 on the perpendicular bisector")
    # equilateral: angle F'S'F'' = phi1 - phi2 = 2 phi1 = pi/3
    (phi1_sol,) = sp.solve(sp.Eq(2 * phi1, sp.pi / 3), phi1)
    return {"mu_g": sp.simplify(mu_sol), "nu": nu, "phi2": -phi1,
            "varphi1": phi1_sol, "mu_g_value": sp.simplify(mu_sol.subs(phi1, phi1_sol))}
