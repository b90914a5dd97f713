"""The Sec. 2 derivation as one object with named results (cached on disk).

:class:`FourBarDerivation` holds

* ``equations``: every derived expression, by name: ``cA..cD`` (f = sum c_J J,
  eq. 9), ``p1..p4``, ``q1..q4`` (eqs. 12-13), ``r8..r0`` (eq. 16), ``z``,
  ``gx``, ``gy`` (eqs. 10-11), ``hxx, hxy, hyy`` (Hessian of z), ``k2, beta,
  a2, a4, a3`` (eqs. 17-18, derived), ``P, Q, R`` (exact output angle),
  ``phi2`` (steering condition, eq. 3a), ``A..D`` (eq. 9b);
* ``residuals``: the expressions equated to zero, by name (eq. 9a, eq. 11,
  eq. 16, the output-angle form);
* ``symbols``: the symbols they depend on, by role.

:meth:`FourBarDerivation.validate` checks every equation, exactly where it
can, at fresh random rational points: first its form (the set of equations,
each in its own symbols, built from arithmetic and only the functions it
needs, so no Piecewise, sign or Min/Max can hide a branch from the points),
then its defining identity at two points where each coordinate and angle
takes both signs: f against the loop closure of the linkage, the link
lengths (a2 = a4 > 0), beta, the stable data functions, phi2 on the steering
condition and on its branch, z against the moments, the gradient and Hessian
against z, the cubic coefficients against the gradient, and the octic against
the FLINT resultant of the normality conditions (including the factor y of
eq. 15). It runs once per process, on a fresh derivation and on loaded data
alike (a cache file that fails it is re-derived and replaced).

:func:`bundle` is the plain ``{name: expression}`` view that the kernels read.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from functools import cache
from types import MappingProxyType

import flint
import sympy as sp

from kinsym import cache as _cache
from kinsym import symbols
from kinsym.derived import check_form
from kinsym.fourbar import (
    derive_freudenstein,
    derive_linkage,
    derive_normality,
    derive_octic,
    derive_steering,
)
from kinsym.symbols import DATA_NAMES, a1, moment_symbols, phi1, phi2, rho, x, y

__all__ = ["FourBarDerivation", "derive_all", "bundle", "fourbar_derivation",
           "check_octic_cse", "steering_reference"]

_MODULES = (symbols, derive_steering, derive_freudenstein, derive_normality,
            derive_octic, derive_linkage)
_OCTIC = tuple(f"r{k}" for k in range(8, -1, -1))
# det(14) orders its rows x^2 p, x^2 q, x p, x q, p, q; Sylvester's matrix
# orders them x^2 p, x p, p, x^2 q, x q, q: an odd permutation (3 swaps), so
# det(14) = -Res_x(dz/dx, dz/dy).
_DET_OVER_RESULTANT = -1


def derive_all() -> dict[str, sp.Expr]:
    """Run every derivation step from the definitions (no cache)."""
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


@dataclass(frozen=True)
class FourBarDerivation:
    """Sec. 2 derived: named equations, residuals and symbols (see module)."""

    equations: MappingProxyType
    residuals: MappingProxyType
    symbols: MappingProxyType

    @classmethod
    def from_equations(cls, equations: dict[str, sp.Expr]) -> FourBarDerivation:
        """Wrap derived (or loaded) equations; builds the residuals, no algebra."""
        e = equations
        residuals = {
            "freudenstein": sp.Add(*(e[f"c{j}"] * e[j] for j in DATA_NAMES)),
            "normality_x": e["gx"],
            "normality_y": e["gy"],
            "octic": sp.Add(*(e[n] * y ** (8 - i) for i, n in enumerate(_OCTIC))),
            "output_angle": e["P"] * sp.cos(phi2) + e["Q"] * sp.sin(phi2) + e["R"],
        }
        syms = {"unknowns": (x, y), "moments": moment_symbols(),
                "angles": (phi1, phi2), "parameters": (rho, a1)}
        return cls(MappingProxyType(dict(e)), MappingProxyType(residuals),
                   MappingProxyType(syms))

    def __getitem__(self, name: str) -> sp.Expr:
        return self.equations[name]

    def validate(self, seed: int | None = None) -> None:
        """Check every equation's form and defining identity at random
        rational points, both signs of every coordinate and angle (module
        docstring).

        Exact (rational/FLINT) except where the expression is transcendental
        in the point (stable data functions, beta, phi2: 40 digits). Raises
        ArithmeticError naming the first identity that fails. ``seed`` fixes
        the points (default: fresh ones, so no file can be made to pass).
        """
        _validate(self, random.Random(seed))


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


def _check_shape(e) -> None:
    """Every equation is there, in its own symbols, built only from
    arithmetic and the functions it needs: no Piecewise, sign, Abs, Min/Max
    or relation can hide a branch that random points might miss; atan2 only
    at the top of beta and phi2 (their branch is checked below), square
    roots only in the link lengths, of x^2 + y^2."""
    if set(e) != set(_SHAPE):
        _fail(f"the set of equations ({sorted(set(e) ^ set(_SHAPE))})")
    for name, (syms, funcs) in _SHAPE.items():
        ex = e[name]
        if not isinstance(ex, sp.Expr) or not ex.free_symbols <= syms:
            _fail(f"{name} in its symbols")
        inner = ex.args if isinstance(ex, sp.atan2) else (ex,)
        for node in (n for a in inner for n in sp.preorder_traversal(a)):
            if node.is_Symbol or node.is_Rational or isinstance(node, (
                    sp.Add, sp.Mul, *(f for f in funcs if f is not sp.atan2))):
                continue
            if node.is_Pow and node.exp.is_Integer:
                continue
            if node.is_Pow and name in _SQRT and abs(node.exp) == sp.S.Half \
                    and node.base == x**2 + y**2:
                continue
            _fail(f"{name} built from arithmetic and {sorted(map(str, funcs))}")
        if isinstance(ex, sp.atan2) != (sp.atan2 in funcs):
            _fail(f"{name} as atan2")


@cache
def steering_reference() -> sp.Expr:
    """Eq. (2) as ``expr = 0`` in theta_e, theta_i, a, b, derived from eq. (1)
    (:func:`~kinsym.fourbar.derive_steering.steering_condition_cot`): the
    reference the spot checks hold phi2(phi1) and phi1(phi2) to."""
    return derive_steering.steering_condition_cot()


def _validate(d: FourBarDerivation, rng: random.Random) -> None:
    e = d.equations
    _check_shape(e)
    # every identity at two points: each coordinate and angle takes both signs
    signs = [rng.choice((-1, 1)) for _ in range(4)]
    for k in (1, -1):
        sx, sy, s1, s2 = (k * g for g in signs)
        _validate_geometry(e, rng, sx * abs(_rat(rng)), sy * abs(_rat(rng)),
                           _unit(s1 * abs(_rat(rng))), _unit(s2 * abs(_rat(rng))))
        _validate_angles(e, rng, k)
    _validate_moments(e, rng)


def _validate_geometry(e, rng, X, Y, u1, u2) -> None:
    """Eqs. (4)-(9) and the link lengths at one rational point."""
    (c1, s1), (c2, s2) = u1, u2
    at_xy = {x: X, y: Y, a1: sp.Integer(1)}
    f_geo = _freudenstein_geometric(X, Y, c1, s1, c2, s2)

    # eq. (9a)-(9b): f = sum c_J J, with J as defined in (9b)
    J = {"A": 1 - (c1 * c2 + s1 * s2), "B": 2 - c1 - c2, "C": s2 - s1,
         "D": 2 * (s1 * c2 - c1 * s2)}
    if sum(e[f"c{j}"].xreplace(at_xy) * J[j] for j in DATA_NAMES) != f_geo:
        _fail("f = sum c_J J against the loop closure (eqs. 4-9)")
    trig = {sp.cos(phi1): c1, sp.sin(phi1): s1}
    P, Q, R = (e[k].xreplace(trig).xreplace(at_xy) for k in "PQR")
    if P * c2 + Q * s2 + R != f_geo:
        _fail("P cos(phi2) + Q sin(phi2) + R = f")
    # eqs. (5), (6), (8): the link lengths of (x, y), for any a1 > 0
    A1 = abs(_rat(rng))
    at = {x: X, y: Y, a1: A1}
    a2v, a4v, a3v, k2v = (e[k].xreplace(at) for k in ("a2", "a4", "a3", "k2"))
    if not (a2v.is_positive and a2v**2 == A1**2 * (X**2 + Y**2) and a4v == a2v
            and k2v * a2v == A1 and a3v == A1 * (1 - 2 * X)):
        _fail("k2, a2 = a4 > 0, a3 of (x, y) (eqs. 5, 6, 8)")
    a2v, bv = a2v / A1, e["beta"].xreplace(at_xy)
    if abs(sp.N(a2v * sp.sin(bv) - X, 40)) > 1e-30 \
            or abs(sp.N(a2v * sp.cos(bv) - Y, 40)) > 1e-30:
        _fail("x = (a2/a1) sin(beta), y = (a2/a1) cos(beta) (eq. 8)")


def _validate_angles(e, rng, sign: int) -> None:
    """The stable forms of A..D (eq. 9b) and phi2 of eq. (3a), at 40 digits,
    at angles of the given sign (both signs over the two calls)."""
    v1, v2 = (sign * sp.Rational(rng.randint(1, 3000), 1000) for _ in range(2))
    defs = derive_freudenstein.data_functions()
    for j in DATA_NAMES:
        if abs(sp.N((e[j] - defs[j]).xreplace({phi1: v1, phi2: -v2}), 40)) > 1e-30:
            _fail(f"the stable form of {j} (eq. 9b)")
    rv = _rat(rng, 1, 999) / 100 + sp.Rational(1, 100)
    p1v = sign * sp.Rational(rng.randint(1, 1560), 1000)  # |phi1| < pi/2
    p2v = e["phi2"].xreplace({phi1: p1v, rho: rv})
    cond = steering_reference()
    vals = {symbols.theta_e: p1v, symbols.theta_i: p2v, symbols.b: rv * symbols.a}
    if abs(sp.N(cond.xreplace(vals), 40)) > 1e-30:
        _fail("phi2 of phi1 on the steering condition (eq. 2-3a)")
    # the branch: phi2 in (-pi, pi] on the side of phi1 (phi2 -> 0 with phi1)
    p2n = sp.N(p2v, 40)
    if not (p2n.is_real and abs(p2n) <= _PI and sp.sign(p2n) == sign):
        _fail("phi2 on the branch of phi1 (eq. 3a)")


def _validate_moments(e, rng) -> None:
    # eqs. (10)-(16) at a random rational moment vector, exactly (FLINT)
    Mv = {m: _rat(rng) for m in moment_symbols()}
    ctx = flint.fmpq_mpoly_ctx.get(("x", "y"), "lex")
    cf = [_flint_xy(e[f"c{j}"], ctx) for j in DATA_NAMES]
    M = derive_normality.moment_matrix().xreplace(Mv)
    z = sum((cf[i] * cf[k] * flint.fmpq(int(M[i, k].p), int(M[i, k].q))
             for i in range(4) for k in range(4)), ctx.from_dict({})) / 2
    zl = _flint_xy(e["z"].xreplace(Mv), ctx)
    if zl != z:
        _fail("z = 1/2 sum f_i^2 through the moments (eq. 10a)")
    gx, gy = z.derivative("x"), z.derivative("y")
    if _flint_xy(e["gx"].xreplace(Mv), ctx) != gx \
            or _flint_xy(e["gy"].xreplace(Mv), ctx) != gy:
        _fail("the normality conditions (eq. 11)")
    hess = (gx.derivative("x"), gx.derivative("y"), gy.derivative("y"))
    if any(_flint_xy(e[k].xreplace(Mv), ctx) != h
           for k, h in zip(("hxx", "hxy", "hyy"), hess, strict=True)):
        _fail("the Hessian of z")
    cub_x = sp.Add(*(e[f"p{i}"] * x ** (4 - i) for i in range(1, 5)))
    cub_y = sp.Add(*(e[f"q{i}"] * x ** (4 - i) for i in range(1, 5)))
    if _flint_xy(cub_x.xreplace(Mv), ctx) != gx \
            or _flint_xy(cub_y.xreplace(Mv), ctx) != gy:
        _fail("the cubic coefficients p1..p4, q1..q4 (eqs. 12-13)")
    res = gx.resultant(gy, "x")  # a polynomial in y alone
    Mq = {m: flint.fmpq(int(v.p), int(v.q)) for m, v in Mv.items()}
    r = [_value(e[n], Mq) for n in _OCTIC]
    octic = ctx.from_dict({(0, 9 - i): rk for i, rk in enumerate(r) if rk != 0})
    if _DET_OVER_RESULTANT * res != octic:
        _fail("det(14) = y (r8 y^8 + ... + r0) = -Res_x(dz/dx, dz/dy) "
              "(eqs. 14-16)")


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
    eqs = bundle()
    Mq = {m: flint.fmpq(int(v.p), int(v.q)) for m, v in Mv.items()}
    for i, name in enumerate(_OCTIC):
        got = blob[f"red{i}"].xreplace(env)
        if not got.is_Rational or flint.fmpq(int(got.p), int(got.q)) \
                != _value(eqs[name], Mq):
            _fail(f"the common subexpressions of {name}")


def _validate_equations(equations: dict[str, sp.Expr]) -> None:
    FourBarDerivation.from_equations(equations).validate()


@cache
def fourbar_derivation() -> FourBarDerivation:
    """The validated derivation, from the disk cache when it is warm."""
    eqs = _cache.cached_expressions("fourbar", derive_all, _MODULES,
                                    validate=_validate_equations)
    return FourBarDerivation.from_equations(eqs)


def bundle() -> MappingProxyType:
    """``{name: expression}`` of the derivation (read-only view)."""
    return fourbar_derivation().equations
