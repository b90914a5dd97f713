"""Derivation objects: frozen dataclasses of sympy results that prove themselves.

A derivation step is a frozen dataclass whose fields are sympy expressions,
tuples of them, or nested steps; ``SYMBOLS`` lists the symbols its results may
depend on.  ``residuals()`` names the identities the step claims (an
expression that must vanish, a boolean that must hold, or a
:data:`PointCheck`: an identity decided exactly at random rational points,
for the ones too large to prove symbolically in every process) and
:meth:`Derivation.validate` proves them all, naming every one that fails;
:meth:`Derivation.spot_check` checks them at random rational points instead
(cheap, for loaded data). :func:`load` runs a derivation through the one
cache path of :func:`kinsym.cache.cached_expressions`: a fresh derivation is
proven, a loaded one spot-checked, and a file that fails is re-derived and
replaced with one warning.  Kernels are built with
:func:`kernel`, the single lambdify idiom of the package.
"""

from __future__ import annotations

import dataclasses
import inspect
import random
import re
import typing
from collections.abc import Callable, Iterable
from types import ModuleType
from typing import ClassVar, TypeVar

import mpmath
import sympy as sp

from kinsym.cache import cached_expressions

__all__ = ["Derivation", "PointCheck", "check_form", "is_zero", "kernel",
           "kernel_source", "load"]

#: a residual decided at random rational points, exactly in its arithmetic:
#: for identities too large to prove symbolically in every process (Sec. 2's
#: octic against the resultant); called with the random source of the check
PointCheck = Callable[[random.Random], bool]

_TRIG = (sp.sin, sp.cos, sp.tan, sp.cot, sp.exp)


def is_zero(expr: sp.Expr) -> bool:
    """Exact zero test: rational functions by cancellation; trigonometric ones
    written in exponentials, where they become rational functions too."""
    e = sp.expand(expr)
    if e == 0:
        return True
    if e.has(*_TRIG):
        e = sp.expand(sp.expand_trig(e).rewrite(sp.exp))
    return sp.cancel(sp.together(e)) == 0


_DIGITS = 45  # working precision of the spot check
_TOL = sp.Float(10) ** -25  # a true identity leaves ~1e-40 here


def _point(symbols: list[sp.Symbol], signs: list[int],
           rng: random.Random) -> dict:
    """A random nonzero rational for each symbol, of the given sign unless
    the symbol is nonnegative by assumption (a few units in size: angles in
    every quadrant, lengths both below and above one)."""
    out = {}
    for s, sign in zip(symbols, signs, strict=True):
        v = sp.Rational(rng.randint(1, 3999), rng.randint(997, 1999))
        if s.is_integer:
            v = sp.Integer(rng.randint(1, 5))
        out[s] = v if s.is_nonnegative else sign * v
    return out


class _Unsupported(Exception):
    """A node that :func:`_value` does not evaluate (sympy then does)."""


_FUNCS = {sp.sin: "sin", sp.cos: "cos", sp.tan: "tan", sp.cot: "cot",
          sp.exp: "exp", sp.log: "log", sp.atan: "atan", sp.asin: "asin",
          sp.acos: "acos", sp.atan2: "atan2", sp.re: "re", sp.im: "im",
          sp.conjugate: "conj", sp.Abs: "fabs"}


def _value(expr: sp.Basic, at: dict, ctx: mpmath.ctx_mp.MPContext, memo: dict):
    """``expr`` at ``at`` ({symbol: mpf}) in the fixed precision of ``ctx``,
    node by node (a shared subexpression once): the same arithmetic as
    sympy's Floats at that precision, without building any expression."""
    got = memo.get(expr)
    if got is not None:
        return got
    if expr.is_Symbol:
        val = at[expr]
    elif expr.is_Rational:
        val = ctx.mpf(expr.p) / expr.q
    elif expr.is_Float:
        val = ctx.mpf(str(expr))
    elif expr is sp.I:
        val = ctx.mpc(0, 1)
    elif expr is sp.pi:
        val = +ctx.pi
    elif expr.is_Add or expr.is_Mul:
        args = [_value(x, at, ctx, memo) for x in expr.args]
        val = ctx.fsum(args) if expr.is_Add else ctx.fprod(args)
    elif expr.is_Pow:
        base, ex = (_value(x, at, ctx, memo) for x in expr.args)
        val = ctx.sqrt(base) if expr.exp == sp.S.Half else ctx.power(base, ex)
    elif type(expr) in _FUNCS:
        f = getattr(ctx, _FUNCS[type(expr)])
        val = f(*(_value(x, at, ctx, memo) for x in expr.args))
    else:
        raise _Unsupported(type(expr).__name__)
    memo[expr] = val
    return val


def _at(r: sp.Expr, at: dict) -> complex | sp.Expr:
    """r at the rationals ``at`` with 45 digits: node by node in mpmath
    (:func:`_value`), or through sympy's Floats where a node is not one that
    :func:`_value` knows."""
    ctx = mpmath.MPContext()
    ctx.dps = _DIGITS
    try:
        return _value(r, {s: ctx.mpf(q.p) / q.q for s, q in at.items()}, ctx, {})
    except _Unsupported:
        return sp.N(r.xreplace({s: sp.Float(q, _DIGITS) for s, q in at.items()}),
                    _DIGITS)


def _near_zero(r: sp.Expr, rng: random.Random, points: int) -> bool:
    """r vanishes at ``points`` random rational points (45 digits, see
    :func:`_at`); every real symbol takes both signs among them."""
    free = sorted(r.free_symbols, key=str)
    signs = [rng.choice((-1, 1)) for _ in free]
    for k in range(points):
        at = _point(free, [(-1) ** k * g for g in signs], rng)
        try:
            v = _at(r, at)
        except (ZeroDivisionError, ValueError):  # a pole or a log of 0
            return False
        if isinstance(v, sp.Basic):
            if not v.is_number or v.has(sp.nan, sp.zoo):
                return False
            v = complex(v)
        if not mpmath.isfinite(v) or abs(v) > float(_TOL):
            return False
    return True


def check_form(name: str, expr: object, symbols: Iterable[sp.Symbol],
               functions: Iterable[type] = ()) -> None:
    """Raise ArithmeticError unless ``expr`` is an expression in ``symbols``
    built from rationals, +, *, integer powers and ``functions`` only (an
    ``atan2`` only at the top). Loaded data checked at random points must
    not hide a branch from them: no Piecewise, sign, Abs, Min/Max or relation
    can enter, and what remains is analytic wherever it is defined."""
    funcs = tuple(functions)
    ok = isinstance(expr, sp.Expr) and expr.free_symbols <= set(symbols)
    inner = expr.args if ok and isinstance(expr, sp.atan2) else (expr,)
    if ok and isinstance(expr, sp.atan2) and sp.atan2 not in funcs:
        ok = False
    plain = tuple(f for f in funcs if f is not sp.atan2)
    for node in (n for a in inner if ok for n in sp.preorder_traversal(a)):
        if not (node.is_Symbol or node.is_Rational
                or isinstance(node, (sp.Add, sp.Mul, *plain))
                or (node.is_Pow and node.exp.is_Integer)):
            ok = False
            break
    if not ok:
        raise ArithmeticError(f"{name} is not of its derived form")


class Derivation:
    """Base of the derivation dataclasses (subclasses are frozen dataclasses)."""

    SYMBOLS: ClassVar[tuple[sp.Symbol, ...]] = ()

    def residuals(self) -> dict[str, sp.Expr | bool | PointCheck]:
        """Named identities of the step: expressions equal to 0, booleans, or
        :data:`PointCheck` s."""
        return {}

    def spot_residuals(self) -> dict[str, sp.Expr | bool]:
        """The identities that :meth:`spot_check` evaluates: the residuals,
        unless a step states the same identities in a form that needs no
        derivation of its own (a loaded file must not wait for a solve)."""
        return self.residuals()

    def failures(self, rng: random.Random | None = None,
                 points: int = 2, nested: bool = True) -> list[str]:
        """Names of the identities (here and, unless ``nested`` is False, in
        nested steps) that do not hold: proved exactly, or with ``rng``
        checked at ``points`` random rational points each (either sign of
        every real symbol)."""
        def holds(r):
            if isinstance(r, bool):
                return r is True
            try:  # an identity that cannot be evaluated does not hold
                if callable(r) and not isinstance(r, sp.Basic):
                    return r(rng or random.Random()) is True
                return is_zero(r) if rng is None else _near_zero(r, rng, points)
            except Exception:
                return False

        found = self.residuals() if rng is None else self.spot_residuals()
        bad = [f"{type(self).__name__}.{name}" for name, r in found.items()
               if not holds(r)]
        allowed = set(self.SYMBOLS)
        for f in dataclasses.fields(self):
            sub = getattr(self, f.name)
            if isinstance(sub, Derivation):
                bad += sub.failures(rng, points) if nested else []
                continue
            free = set().union(*(sp.sympify(e).free_symbols for e in (
                sub if isinstance(sub, tuple) else (sub,))))
            if allowed and not free <= allowed:
                bad.append(f"{type(self).__name__}.{f.name} depends on "
                           f"{sorted(map(str, free - allowed))}")
        return bad

    def validate(self) -> None:
        """Prove every residual of this step and of its nested steps; raise
        ArithmeticError naming each identity that fails."""
        bad = self.failures()
        if bad:
            raise ArithmeticError("identities fail: " + ", ".join(bad))

    @classmethod
    def check_loaded(cls, data: dict[str, sp.Expr], seed: int | None = None) -> None:
        """The check of loaded data (``{field: expression}``, the cache's
        form): exactly the derivation's fields, and every residual at a fresh
        point (``seed`` fixes it, :meth:`spot_check`)."""
        obj = cls.from_exprs(data)
        if obj.exprs() != data:
            raise KeyError("entries that the derivation does not have")
        obj.spot_check(seed)

    def spot_check(self, seed: int | None = None) -> None:
        """Check every residual at random rational points (a fresh point per
        call unless ``seed`` is given, so no file can be made to pass); raise
        ArithmeticError naming each identity that fails. The check that a
        loaded derivation gets: exact symbolic proof is for fresh ones."""
        bad = self.failures(random.Random(seed))
        if bad:
            raise ArithmeticError("identities fail at a random point: "
                                  + ", ".join(bad))

    def exprs(self) -> dict[str, sp.Expr]:
        """Fields flattened: ``{"field": e, "tuple.0": e, "step.field": e}``."""
        out: dict[str, sp.Expr] = {}
        for f in dataclasses.fields(self):
            val = getattr(self, f.name)
            if isinstance(val, Derivation):
                out.update({f"{f.name}.{k}": v for k, v in val.exprs().items()})
            elif isinstance(val, tuple):
                out.update({f"{f.name}.{i}": v for i, v in enumerate(val)})
            else:
                out[f.name] = val
        return out

    @classmethod
    def from_exprs(cls, data: dict[str, sp.Expr]):
        """Inverse of :meth:`exprs`."""
        hints = typing.get_type_hints(cls)
        kw = {}
        for f in dataclasses.fields(cls):
            hint, pre = hints[f.name], f"{f.name}."
            if isinstance(hint, type) and issubclass(hint, Derivation):
                kw[f.name] = hint.from_exprs(
                    {k[len(pre):]: v for k, v in data.items() if k.startswith(pre)})
            elif typing.get_origin(hint) is tuple:
                n = sum(1 for k in data if k.startswith(pre))
                kw[f.name] = tuple(data[f"{pre}{i}"] for i in range(n))
            else:
                kw[f.name] = data[f.name]
        return cls(**kw)


D = TypeVar("D", bound=Derivation)


def load(cls: type[D], name: str, derive: Callable[[], D],
         modules: Iterable[ModuleType]) -> D:
    """``derive()`` through the cache (keyed by the source of ``modules``):
    a fresh derivation is proven (:meth:`Derivation.validate`), a loaded one
    spot-checked (:meth:`Derivation.spot_check`); a file that is incomplete
    or fails is re-derived and replaced, with one warning."""
    fresh: list[D] = []

    def produce() -> dict[str, sp.Expr]:
        fresh.append(derive())
        return fresh[-1].exprs()

    def prove(data: dict[str, sp.Expr]) -> None:
        fresh[-1].validate()

    data = cached_expressions(name, produce, modules, validate=cls.check_loaded,
                              prove=prove)
    return fresh[-1] if fresh else cls.from_exprs(data)


def kernel(args, expr, modules="numpy", *, cse=True, **options) -> Callable:
    """``lambdify(args, expr, modules, cse=True)``: unknowns first, then
    parameters. ``cse=False`` keeps the expression's own evaluation order (a
    rounding bound counts its operations); ``options`` go to lambdify (a
    printer)."""
    return sp.lambdify(args, expr, modules=modules, cse=cse, **options)


def _code_names(code) -> set[str]:
    names = set(code.co_names)
    for c in code.co_consts:
        if inspect.iscode(c):
            names |= _code_names(c)
    return names


def kernel_source(key: str, kernels: dict[str, Callable], origin: str) -> str:
    """The text of a generated kernel module (read by
    :func:`kinsym.cache.generated_kernels`): the printed source of each
    :func:`kernel` in ``kernels``, inside ``build(<numeric functions>)``,
    with ``KEY = key`` (:func:`kinsym.cache.generated_key`) and ``NAMES``,
    the numeric functions the code calls. ``origin`` names the derivation."""
    names = sorted(set().union(*(_code_names(f.__code__) for f in kernels.values())))
    out = [f'"""Generated by scripts/derive_shipped.py from {origin}; do not '
           'edit."""', "", "# ruff: noqa", "", f"KEY = {key!r}",
           f"NAMES = {tuple(names)!r}", "", "", f"def build({', '.join(names)}):"]
    for name, f in kernels.items():
        src = inspect.getsource(f)
        if not src.startswith("def _lambdifygenerated("):
            raise TypeError(f"unexpected lambdified source for {name}")
        src = f"def {name}(" + src[len("def _lambdifygenerated("):]
        for i, d in enumerate(dict.fromkeys(re.findall(r"_Dummy_\d+", src))):
            src = re.sub(rf"\b{d}\b", f"_arg{i}", src)  # stable names
        out += ["    " + line if line else line for line in src.splitlines()]
        out.append("")
    out += ["    return {" + ", ".join(f"{n!r}: {n}" for n in kernels) + "}", ""]
    return "\n".join(out)
