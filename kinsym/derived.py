"""Derivation objects: frozen dataclasses of sympy results that prove themselves.

A derivation step is a frozen dataclass whose fields are sympy expressions,
tuples of them, or nested steps; ``SYMBOLS`` lists the symbols its results may
depend on.  ``residuals()`` names the identities the step claims (an
expression that must vanish, or a boolean that must hold) and
:meth:`Derivation.validate` proves them all, naming every one that fails.
:func:`load` runs a derivation through the disk cache
(:func:`kinsym.cache.cached_expressions`) and validates the result once,
whether it was derived afresh or loaded.  Kernels are built with
:func:`kernel`, the single lambdify idiom of the package.
"""

from __future__ import annotations

import dataclasses
import typing
from collections.abc import Callable, Iterable
from types import ModuleType
from typing import ClassVar, TypeVar

import sympy as sp

from kinsym.cache import cached_expressions

__all__ = ["Derivation", "is_zero", "kernel", "load"]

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


class Derivation:
    """Base of the derivation dataclasses (subclasses are frozen dataclasses)."""

    SYMBOLS: ClassVar[tuple[sp.Symbol, ...]] = ()

    def residuals(self) -> dict[str, sp.Expr | bool]:
        """Named identities of the step: expressions equal to 0, or booleans."""
        return {}

    def failures(self) -> list[str]:
        """Names of the identities (here and in nested steps) that do not hold."""
        bad = [f"{type(self).__name__}.{name}" for name, r in self.residuals().items()
               if not (r is True if isinstance(r, bool) else is_zero(r))]
        allowed = set(self.SYMBOLS)
        for f in dataclasses.fields(self):
            sub = getattr(self, f.name)
            if isinstance(sub, Derivation):
                bad += sub.failures()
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
    """``derive()`` through the disk cache (keyed by the source of ``modules``),
    validated once, fresh or loaded.  Cached data that is incomplete or fails
    validation is never used: the derivation runs afresh and is validated."""
    try:
        obj = cls.from_exprs(
            cached_expressions(name, lambda: derive().exprs(), modules))
        if not obj.failures():
            return obj
    except (KeyError, TypeError):
        pass
    obj = derive()
    obj.validate()
    return obj


def kernel(args, expr, modules: str = "numpy") -> Callable:
    """``lambdify(args, expr, modules, cse=True)``: unknowns first, then parameters."""
    return sp.lambdify(args, expr, modules=modules, cse=True)
