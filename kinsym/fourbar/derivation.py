"""The Sec. 2 derivation as one object with named results (cached on disk).

:class:`FourBarDerivation` is a :class:`~kinsym.derived.Derivation` with one
field per derived expression: ``cA..cD`` (f = sum c_J J, eq. 9), ``A..D``
(eq. 9b), ``p1..p4``, ``q1..q4`` (eqs. 12-13), ``r8..r0`` (eq. 16), ``z``,
``gx``, ``gy`` (eqs. 10-11), ``hxx, hxy, hyy`` (Hessian of z), ``k2, beta,
a2, a4, a3`` (eqs. 17-18, derived), ``P, Q, R`` (exact output angle) and
``phi2`` (steering condition, eq. 3a).

Its named residuals, all read by :meth:`FourBarDerivation.validate`, check
every field, exactly where it can, at fresh random rational points: first
its form (in its own symbols, built from arithmetic and only the functions it
needs, so no Piecewise, sign or Min/Max can hide a branch from the points),
then its defining identity at two points where each coordinate and angle
takes both signs: f against the loop closure of the linkage, the link
lengths (a2 = a4 > 0), beta, the stable data functions, phi2 on the steering
condition and on its branch, z against the moments, the gradient and Hessian
against z, the cubic coefficients against the gradient, and the octic against
the FLINT resultant of the normality conditions (including the factor y of
eq. 15). It runs once per process, on a fresh derivation and on loaded data
alike (:func:`kinsym.derived.load`: a cache file that fails it is re-derived
and replaced, with one warning).
"""

from __future__ import annotations

import functools
import random
from dataclasses import dataclass
from functools import cache

import flint
import sympy as sp

from kinsym import symbols
from kinsym.derived import Derivation, PointCheck, check_form, load
from kinsym.fourbar import (
    derive_freudenstein,
    derive_linkage,
    derive_normality,
    derive_octic,
    derive_steering,
)
from kinsym.symbols import DATA_NAMES, a1, moment_symbols, phi1, phi2, rho, x, y

__all__ = ["FourBarDerivation", "derive", "fourbar_derivation", "check_equations",
           "check_octic_cse", "steering_reference"]

_MODULES = (symbols, derive_steering, derive_freudenstein, derive_normality,
            derive_octic, derive_linkage)
_OCTIC = tuple(f"r{k}" for k in range(8, -1, -1))
# det(14) orders its rows x^2 p, x^2 q, x p, x q, p, q; Sylvester's matrix
# orders them x^2 p, x p, p, x^2 q, x q, q: an odd permutation (3 swaps), so
# det(14) = -Res_x(dz/dx, dz/dy).
_DET_OVER_RESULTANT = -1


def _derive_steps() -> dict[str, sp.Expr]:
    """Every derivation step from the definitions, by field name."""
    out: dict[str, sp.Expr] = {}
    for name, expr in derive_freudenstein.f_coefficients().items():
        out[f"c{name}"] = expr
    # numerically stable forms of (9b), proved equal to the printed definitions
    out.update(derive_freudenstein.data_functions_stable())
    (p, q) = derive_normality.cubic_coefficients()
    for i, (pi, qi) in enumerate(zip(p, q, strict=True), start=1):
        out[f"p{i}"], out[f"q{i}"] = pi, qi
    for name, rk in zip(_OCTIC, derive_octic.octic_coefficients(), strict=True):
        out[name] = rk
    out["z"] = derive_normality.design_error()
    out["gx"], out["gy"] = derive_normality.normality_conditions()
    H = derive_normality.hessian()
    out["hxx"], out["hxy"], out["hyy"] = H[0, 0], H[0, 1], H[1, 1]
    out.update(derive_linkage.link_lengths())
    out.update(derive_linkage.output_angle_form())
    out["phi2"] = derive_steering.phi2_of_phi1()
    return out


_FIELDS = ("cA", "cB", "cC", "cD", "A", "B", "C", "D",
           *(f"{c}{i}" for i in range(1, 5) for c in "pq"), *_OCTIC,
           "z", "gx", "gy", "hxx", "hxy", "hyy", "k2", "beta", "a2", "a4", "a3",
           "P", "Q", "R", "phi2")


@dataclass(frozen=True)
class FourBarDerivation(Derivation):
    """Sec. 2 derived, one named field per result (see module): ``cA..cD``
    (eq. 9), ``A..D`` (eq. 9b), ``p1..q4`` (eqs. 12-13), ``r8..r0`` (eq. 16),
    ``z, gx, gy`` (eqs. 10-11), ``hxx, hxy, hyy``, ``k2, beta, a2, a4, a3``
    (eqs. 17-18), ``P, Q, R`` (output angle) and ``phi2`` (eq. 3a)."""

    SYMBOLS = (x, y, *moment_symbols(), phi1, phi2, rho, a1)

    cA: sp.Expr
    cB: sp.Expr
    cC: sp.Expr
    cD: sp.Expr
    A: sp.Expr
    B: sp.Expr
    C: sp.Expr
    D: sp.Expr
    p1: sp.Expr
    q1: sp.Expr
    p2: sp.Expr
    q2: sp.Expr
    p3: sp.Expr
    q3: sp.Expr
    p4: sp.Expr
    q4: sp.Expr
    r8: sp.Expr
    r7: sp.Expr
    r6: sp.Expr
    r5: sp.Expr
    r4: sp.Expr
    r3: sp.Expr
    r2: sp.Expr
    r1: sp.Expr
    r0: sp.Expr
    z: sp.Expr
    gx: sp.Expr
    gy: sp.Expr
    hxx: sp.Expr
    hxy: sp.Expr
    hyy: sp.Expr
    k2: sp.Expr
    beta: sp.Expr
    a2: sp.Expr
    a4: sp.Expr
    a3: sp.Expr
    P: sp.Expr
    Q: sp.Expr
    R: sp.Expr
    phi2: sp.Expr

    @property
    def octic(self) -> tuple[sp.Expr, ...]:
        """r8, ..., r0 of eq. (16)."""
        return tuple(getattr(self, n) for n in _OCTIC)

    @property
    def data(self) -> tuple[sp.Expr, ...]:
        """A, B, C, D of eq. (9b), in their numerically stable forms."""
        return (self.A, self.B, self.C, self.D)

    @property
    def f_coefficients(self) -> tuple[sp.Expr, ...]:
        """cA..cD: f = sum c_J J (eq. 9)."""
        return (self.cA, self.cB, self.cC, self.cD)

    def residuals(self) -> dict[str, PointCheck]:
        """Every identity of the module docstring, named: each is checked
        exactly (rational/FLINT arithmetic; 40 digits where the expression is
        transcendental in the point) at fresh random rational points where
        each coordinate and angle takes both signs. The identities are
        polynomial in thousands of terms: a rational point decides them at
        a fraction of a symbolic proof's cost (the symbolic proofs of the
        steps are the derive_* modules' tests)."""
        e = {n: getattr(self, n) for n in _FIELDS}
        out: dict[str, PointCheck] = {
            f"form of {n}": functools.partial(_form_holds, n, e[n])
            for n in _FIELDS}
        out.update({name: functools.partial(check, e) for name, check in (
            ("f = sum c_J J against the loop closure (eqs. 4-9)", _freudenstein),
            ("P cos(phi2) + Q sin(phi2) + R = f", _output_angle),
            ("k2, a2 = a4 > 0, a3 of (x, y) (eqs. 5, 6, 8)", _links),
            ("x = (a2/a1) sin(beta), y = (a2/a1) cos(beta) (eq. 8)", _beta),
            ("the stable forms of A..D (eq. 9b)", _stable_data),
            ("phi2 of phi1 on the steering condition (eqs. 2-3a)", _phi2),
            ("phi2 on the branch of phi1 (eq. 3a)", _phi2_branch),
            ("z = 1/2 sum f_i^2 through the moments (eq. 10a)", _z),
            ("the normality conditions (eq. 11)", _normality),
            ("the Hessian of z", _hessian),
            ("the cubic coefficients p1..p4, q1..q4 (eqs. 12-13)", _cubics),
            ("det(14) = y (r8 y^8 + ... + r0) = -Res_x(dz/dx, dz/dy) "
             "(eqs. 14-16)", _octic_resultant))})
        return out

    def validate(self, seed: int | None = None) -> None:
        """Check every named residual (:meth:`residuals`) at fresh random
        rational points (``seed`` fixes them); raise ArithmeticError naming
        each identity that fails. The same check for a fresh and a loaded
        derivation: it is exact in its arithmetic at every point."""
        bad = self.failures(random.Random(seed))
        if bad:
            raise ArithmeticError("four-bar derivation: identities fail: "
                                  + ", ".join(bad))

    def spot_check(self, seed: int | None = None) -> None:
        """:meth:`validate` (the residuals are point checks already)."""
        self.validate(seed)


def derive() -> FourBarDerivation:
    """Run every derivation step from the definitions (no cache)."""
    return FourBarDerivation(**_derive_steps())


def _rat(rng: random.Random, lo: int = -999, hi: int = 999) -> sp.Rational:
    # never 0: a zero moment or coordinate would hide every term it multiplies
    p = 0
    while p == 0:
        p = rng.randint(lo, hi)
    return sp.Rational(p, rng.randint(1, 999))


def _fail(what: str) -> None:
    raise ArithmeticError(f"four-bar derivation: {what} does not hold")


def _unit(t: sp.Rational) -> tuple[sp.Rational, sp.Rational]:
    """(cos, sin) of the angle 2 atan(t): rational for rational t."""
    return (1 - t**2) / (1 + t**2), 2 * t / (1 + t**2)


def _freudenstein_geometric(X, Y, c1, s1, c2, s2):
    """f = (|C - B|^2 - a3^2) / (2 a1^2), eq. (4) times a2^2/a1^2 with a2 = a4,
    from the linkage itself (Fig. 3, a1 = 1): a2 e(beta) = (x, y) by eq. (8),
    B = a2 e(sigma1), C = D + a2 e(sigma2) with the angles of eq. (7), and the
    straight-ahead a3 = a1 - 2 a2 sin(beta) = 1 - 2x of eq. (6)."""
    B = (X * c1 + Y * s1, Y * c1 - X * s1)
    C = (1 - (X * c2 - Y * s2), Y * c2 + X * s2)
    d2 = (C[0] - B[0]) ** 2 + (C[1] - B[1]) ** 2
    return (d2 - (1 - 2 * X) ** 2) / 2


def _value(expr: sp.Expr, at: dict) -> flint.fmpq:
    """Exact value of a polynomial expression with rational coefficients at
    FLINT rationals ``at`` (a tree walk; much faster than sympy's xreplace on
    the octic's thousands of terms)."""
    if expr.is_Add:
        return sum((_value(t, at) for t in expr.args), flint.fmpq(0))
    if expr.is_Mul:
        out = flint.fmpq(1)
        for f in expr.args:
            out *= _value(f, at)
        return out
    if expr.is_Pow and expr.exp.is_Integer and expr.exp >= 0:
        return _value(expr.base, at) ** int(expr.exp)
    if expr.is_Rational:
        return flint.fmpq(int(expr.p), int(expr.q))
    if expr in at:
        return at[expr]
    raise ArithmeticError(f"not a polynomial in the given symbols: {expr}")


def _flint_xy(expr: sp.Expr, ctx) -> flint.fmpq_mpoly:
    poly = sp.Poly(expr, x, y, domain="QQ")
    return ctx.from_dict({m: flint.fmpq(int(c.p), int(c.q))
                          for m, c in poly.terms()})


_PI = sp.Float(sp.pi, 40)
_MOMENTS = frozenset(moment_symbols())
#: the symbols each equation may depend on, and the functions it may use
_SHAPE: dict[str, tuple[frozenset, frozenset]] = {}
for _names, _syms, _funcs in (
        (("cA", "cB", "cC", "cD"), {x, y}, ()),
        (DATA_NAMES, {phi1, phi2}, (sp.sin, sp.cos)),
        (("P", "Q", "R"), {phi1, x, y}, (sp.sin, sp.cos)),
        (("a2", "a4", "a3", "k2"), {a1, x, y}, ()),
        (("beta",), {x, y}, (sp.atan2,)),
        (("phi2",), {phi1, rho}, (sp.atan2, sp.sin, sp.cos)),
        (("z", "gx", "gy", "hxx", "hxy", "hyy", *(f"{c}{i}" for c in "pq"
                                                  for i in range(1, 5)),
          *_OCTIC), {x, y, *moment_symbols()}, ())):
    for _n in _names:
        _SHAPE[_n] = (frozenset(_syms), frozenset(_funcs))
_SQRT = frozenset({"a2", "a4", "k2"})  # the only ones with a square root


def _form_holds(name: str, ex: object, rng: random.Random) -> bool:
    """``ex`` in its own symbols, built only from arithmetic and the
    functions it needs: no Piecewise, sign, Abs, Min/Max or relation can hide
    a branch that random points might miss; atan2 only at the top of beta
    and phi2 (their branch is a residual of its own), square roots only in
    the link lengths, of x^2 + y^2."""
    syms, funcs = _SHAPE[name]
    if not isinstance(ex, sp.Expr) or not ex.free_symbols <= syms:
        return False
    if isinstance(ex, sp.atan2) != (sp.atan2 in funcs):
        return False
    plain = tuple(f for f in funcs if f is not sp.atan2)
    inner = ex.args if isinstance(ex, sp.atan2) else (ex,)
    for node in (n for a in inner for n in sp.preorder_traversal(a)):
        if node.is_Symbol or node.is_Rational or isinstance(
                node, (sp.Add, sp.Mul, *plain)):
            continue
        if node.is_Pow and node.exp.is_Integer:
            continue
        if node.is_Pow and name in _SQRT and abs(node.exp) == sp.S.Half \
                and node.base == x**2 + y**2:
            continue
        return False
    return True


@cache
def steering_reference() -> sp.Expr:
    """Eq. (2) as ``expr = 0`` in theta_e, theta_i, a, b, derived from eq. (1)
    (:func:`~kinsym.fourbar.derive_steering.steering_condition_cot`): the
    reference the spot checks hold phi2(phi1) and phi1(phi2) to."""
    return derive_steering.steering_condition_cot()


def _xy_points(rng: random.Random):
    """Two points (X, Y, (cos, sin) phi1, (cos, sin) phi2), rational, where
    each coordinate and angle takes both signs."""
    signs = [rng.choice((-1, 1)) for _ in range(4)]
    for k in (1, -1):
        sx, sy, s1, s2 = (k * g for g in signs)
        yield (sx * abs(_rat(rng)), sy * abs(_rat(rng)),
               _unit(s1 * abs(_rat(rng))), _unit(s2 * abs(_rat(rng))))


def _freudenstein(e, rng) -> bool:
    """Eq. (9a)-(9b): f = sum c_J J, with J as defined in (9b), against the
    loop closure of the linkage."""
    for X, Y, (c1, s1), (c2, s2) in _xy_points(rng):
        J = {"A": 1 - (c1 * c2 + s1 * s2), "B": 2 - c1 - c2, "C": s2 - s1,
             "D": 2 * (s1 * c2 - c1 * s2)}
        at = {x: X, y: Y}
        if sum(e[f"c{j}"].xreplace(at) * J[j] for j in DATA_NAMES) \
                != _freudenstein_geometric(X, Y, c1, s1, c2, s2):
            return False
    return True


def _output_angle(e, rng) -> bool:
    for X, Y, (c1, s1), (c2, s2) in _xy_points(rng):
        trig, at = {sp.cos(phi1): c1, sp.sin(phi1): s1}, {x: X, y: Y}
        P, Q, R = (e[k].xreplace(trig).xreplace(at) for k in "PQR")
        if P * c2 + Q * s2 + R != _freudenstein_geometric(X, Y, c1, s1, c2, s2):
            return False
    return True


def _links(e, rng) -> bool:
    """Eqs. (5), (6), (8): the link lengths of (x, y), for any a1 > 0."""
    for X, Y, _, _ in _xy_points(rng):
        A1 = abs(_rat(rng))
        at = {x: X, y: Y, a1: A1}
        a2v, a4v, a3v, k2v = (e[k].xreplace(at) for k in ("a2", "a4", "a3", "k2"))
        if not (a2v.is_positive and a2v**2 == A1**2 * (X**2 + Y**2)
                and a4v == a2v and k2v * a2v == A1 and a3v == A1 * (1 - 2 * X)):
            return False
    return True


def _beta(e, rng) -> bool:
    for X, Y, _, _ in _xy_points(rng):
        r, bv = sp.sqrt(X**2 + Y**2), e["beta"].xreplace({x: X, y: Y})
        if abs(sp.N(r * sp.sin(bv) - X, 40)) > 1e-30 \
                or abs(sp.N(r * sp.cos(bv) - Y, 40)) > 1e-30:
            return False
    return True


def _stable_data(e, rng) -> bool:
    """The stable forms of A..D against the definitions (9b), 40 digits, at
    angles of both signs."""
    defs = derive_freudenstein.data_functions()
    for sign in (1, -1):
        v1, v2 = (sign * sp.Rational(rng.randint(1, 3000), 1000) for _ in range(2))
        for j in DATA_NAMES:
            if abs(sp.N((e[j] - defs[j]).xreplace({phi1: v1, phi2: -v2}),
                        40)) > 1e-30:
                return False
    return True


def _phi2_points(e, rng):
    for sign in (1, -1):
        rv = _rat(rng, 1, 999) / 100 + sp.Rational(1, 100)
        p1v = sign * sp.Rational(rng.randint(1, 1560), 1000)  # |phi1| < pi/2
        yield sign, rv, p1v, e["phi2"].xreplace({phi1: p1v, rho: rv})


def _phi2(e, rng) -> bool:
    cond = steering_reference()
    for _, rv, p1v, p2v in _phi2_points(e, rng):
        vals = {symbols.theta_e: p1v, symbols.theta_i: p2v,
                symbols.b: rv * symbols.a}
        if abs(sp.N(cond.xreplace(vals), 40)) > 1e-30:
            return False
    return True


def _phi2_branch(e, rng) -> bool:
    """phi2 in (-pi, pi] on the side of phi1 (phi2 -> 0 with phi1)."""
    for sign, _, _, p2v in _phi2_points(e, rng):
        p2n = sp.N(p2v, 40)
        if not (p2n.is_real and abs(p2n) <= _PI and sp.sign(p2n) == sign):
            return False
    return True


def _z_of_c(e, rng):
    """(moment values, ctx, z): z of eq. (10a) built at a random rational
    moment vector from cA..cD and the moment matrix (FLINT, exact)."""
    Mv = {m: _rat(rng) for m in moment_symbols()}
    ctx = flint.fmpq_mpoly_ctx.get(("x", "y"), "lex")
    cf = [_flint_xy(e[f"c{j}"], ctx) for j in DATA_NAMES]
    M = derive_normality.moment_matrix().xreplace(Mv)
    z = sum((cf[i] * cf[k] * flint.fmpq(int(M[i, k].p), int(M[i, k].q))
             for i in range(4) for k in range(4)), ctx.from_dict({})) / 2
    return Mv, ctx, z


def _z(e, rng) -> bool:
    Mv, ctx, z = _z_of_c(e, rng)
    return _flint_xy(e["z"].xreplace(Mv), ctx) == z


def _normality(e, rng) -> bool:
    Mv, ctx, z = _z_of_c(e, rng)
    return (_flint_xy(e["gx"].xreplace(Mv), ctx) == z.derivative("x")
            and _flint_xy(e["gy"].xreplace(Mv), ctx) == z.derivative("y"))


def _hessian(e, rng) -> bool:
    Mv, ctx, z = _z_of_c(e, rng)
    gx, gy = z.derivative("x"), z.derivative("y")
    hess = (gx.derivative("x"), gx.derivative("y"), gy.derivative("y"))
    return all(_flint_xy(e[k].xreplace(Mv), ctx) == h
               for k, h in zip(("hxx", "hxy", "hyy"), hess, strict=True))


def _cubics(e, rng) -> bool:
    Mv, ctx, z = _z_of_c(e, rng)
    cub_x = sp.Add(*(e[f"p{i}"] * x ** (4 - i) for i in range(1, 5)))
    cub_y = sp.Add(*(e[f"q{i}"] * x ** (4 - i) for i in range(1, 5)))
    return (_flint_xy(cub_x.xreplace(Mv), ctx) == z.derivative("x")
            and _flint_xy(cub_y.xreplace(Mv), ctx) == z.derivative("y"))


def _octic_resultant(e, rng) -> bool:
    Mv, ctx, z = _z_of_c(e, rng)
    res = z.derivative("x").resultant(z.derivative("y"), "x")  # in y alone
    Mq = {m: flint.fmpq(int(v.p), int(v.q)) for m, v in Mv.items()}
    try:
        r = [_value(e[n], Mq) for n in _OCTIC]
    except ArithmeticError:  # not a polynomial in the moments
        return False
    octic = ctx.from_dict({(0, 9 - i): rk for i, rk in enumerate(r) if rk != 0})
    return _DET_OVER_RESULTANT * res == octic


def check_octic_cse(blob: dict[str, sp.Basic], seed: int | None = None) -> None:
    """Spot check of the cached common subexpressions of r8..r0: rational
    functions of the moments and of the earlier subexpressions only (no
    branch to hide from the point), and replayed at a random rational moment
    vector they must give the octic's coefficients."""
    rng = random.Random(seed)
    Mv = {m: _rat(rng) for m in moment_symbols()}
    env = dict(Mv)
    n_sub = sum(1 for k in blob if k.startswith("sub"))
    if set(blob) != {*(f"sub{i}" for i in range(n_sub)),
                     *(f"red{i}" for i in range(len(_OCTIC)))}:
        _fail("the set of common subexpressions")
    known = set(Mv)
    for i in range(n_sub):
        sym, expr = blob[f"sub{i}"]
        if type(sym) is not sp.Symbol or sym in known:
            _fail(f"the common subexpression sub{i}")
        check_form(f"sub{i}", expr, known)
        known.add(sym)
        env[sym] = expr.xreplace(env)
    for i in range(len(_OCTIC)):
        check_form(f"red{i}", blob[f"red{i}"], known)
    octic = fourbar_derivation().octic
    Mq = {m: flint.fmpq(int(v.p), int(v.q)) for m, v in Mv.items()}
    for i, (name, rk) in enumerate(zip(_OCTIC, octic, strict=True)):
        got = blob[f"red{i}"].xreplace(env)
        if not got.is_Rational or flint.fmpq(int(got.p), int(got.q)) \
                != _value(rk, Mq):
            _fail(f"the common subexpressions of {name}")


def check_equations(data: dict[str, sp.Expr]) -> None:
    """The check of loaded data (``{field: expression}``, the cache's form):
    exactly the fields of :class:`FourBarDerivation`, and every residual."""
    d = FourBarDerivation.from_exprs(data)
    if d.exprs() != data:
        raise KeyError("entries that the derivation does not have")
    d.validate()


@cache
def fourbar_derivation() -> FourBarDerivation:
    """The validated derivation, from the disk cache when it is warm."""
    return load(FourBarDerivation, "fourbar", derive, _MODULES)
