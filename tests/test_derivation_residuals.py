"""Every derivation object's check reads every result and every residual it
declares: each field, changed in turn, makes the check fail, naming the
identities it breaks; and every declared residual is among those named for
some changed field (none is a constant that cannot fail)."""

from __future__ import annotations

import dataclasses
import random

import pytest
import sympy as sp

from kinsym import linkage
from kinsym.derived import Derivation
from kinsym.design import derive as design
from kinsym.design import derive_metrics as design_metrics
from kinsym.focal import derivation as focal
from kinsym.fourbar import derivation as fourbar
from kinsym.fourbar import derive_bound
from kinsym.minimax import derive as minimax
from kinsym.rack import derivation as rack
from kinsym.refine import derive as refine
from kinsym.spherical import derivation as spherical
from kinsym.spherical.derive_transmission import t_a, t_b
from kinsym.tolerance import derive as tolerance
from kinsym.tolerance import derive_rack as tolerance_rack
from kinsym.tolerance import drive as tolerance_drive

ROOTS = {"fourbar": fourbar.fourbar_derivation, "focal": focal.derivation,
         "spherical": spherical.derivation, "design-range": design.range_expressions,
         "design-metrics": design_metrics.metric_expressions,
         "refine-sensitivities": refine.sensitivities, "dyad": linkage.dyad,
         "rack": rack.derivation, "data-bound": derive_bound.data_bound,
         "minimax": minimax.minimax_derivation,
         "tolerance-trapezoid": tolerance.trapezoid,
         "tolerance-sixbar": tolerance.sixbar,
         "tolerance-rack": tolerance_rack.rack,
         "tolerance-drive": tolerance_drive.derive_drive}


#: changes that the generic ones cannot stand for: the constant of
#: integration of the quality (its mean over an empty interval)
WITNESSES = {"spherical": [("transmission.quality",
                            lambda q: q + 1 / (t_b - t_a))]}


def _declared(obj: Derivation) -> set[str]:
    """Qualified names of the residuals that the spot check of ``obj`` and of
    its nested steps evaluates."""
    out = {f"{type(obj).__name__}.{n}" for n in obj.spot_residuals()}
    for f in dataclasses.fields(obj):
        sub = getattr(obj, f.name)
        if isinstance(sub, Derivation):
            out |= _declared(sub)
    return out


def _changes(e: sp.Expr, symbols: sp.Expr) -> list[sp.Expr]:
    """A changed value, a changed form (a branch function), and a changed
    dependence (on every symbol of the derivation)."""
    return [e * sp.Rational(1001, 1000) + sp.Rational(1, 7), sp.Abs(e),
            e * (1 + symbols / 1000)]


def _path(obj: Derivation, key: str) -> list[tuple[Derivation, str]]:
    """The steps from ``obj`` down to the one whose field ``key`` names, each
    with the key below it."""
    out = [(obj, key)]
    head, _, rest = key.partition(".")
    sub = getattr(obj, head)
    if isinstance(sub, Derivation):
        out += _path(sub, rest)
    return out


def _rebuilt(obj: Derivation, key: str, value: sp.Expr) -> list[Derivation]:
    """The steps of :func:`_path`, rebuilt with ``key`` set to ``value``."""
    new = type(obj).from_exprs({**obj.exprs(), key: value})
    return [new] + [type(node).from_exprs({**node.exprs(), k: value})
                    for node, k in _path(obj, key)[1:]]


def _failures(obj: Derivation, key: str, value: sp.Expr) -> list[str]:
    """The spot check's verdict on ``obj`` with ``key`` set to ``value``:
    each step above the changed one checked on its own identities, the
    changed one whole (the siblings are unchanged). A check that raises on
    the changed data refuses it as well (the cache distrusts any exception)."""
    steps = _rebuilt(obj, key, value)
    rng = random.Random(1)
    try:
        return [b for st in steps[:-1] for b in st.failures(rng, 1, nested=False)] \
            + steps[-1].failures(rng, 1)
    except Exception as exc:  # refused too (a loaded file: not trusted), unnamed
        return [f"raised {type(exc).__name__}"]


def _subclasses(cls: type) -> set[type]:
    out = set()
    for sub in cls.__subclasses__():
        out |= {sub} | _subclasses(sub)
    return out


def _nodes(obj: Derivation) -> set[type]:
    out = {type(obj)}
    for f in dataclasses.fields(obj):
        sub = getattr(obj, f.name)
        if isinstance(sub, Derivation):
            out |= _nodes(sub)
    return out


def test_every_derivation_class_is_covered():
    covered = set().union(*(_nodes(load()) for load in ROOTS.values()))
    assert _subclasses(Derivation) <= covered


@pytest.mark.parametrize("name", sorted(ROOTS))
def test_each_changed_field_fails_naming_its_identities(name):
    obj = ROOTS[name]()
    data = obj.exprs()
    assert obj.failures(random.Random(0)) == []
    every = sp.Add(*set().union(*(sp.sympify(v).free_symbols for v in data.values())))
    declared, named = _declared(obj), set()
    for kind in range(3):
        for key in data:
            if kind and declared <= named:
                break
            bad = _failures(obj, key, _changes(data[key], every)[kind])
            assert bad or kind, f"{name}: a changed {key} passes the check"
            named.update(b for b in bad if b in declared)
    for key, value in WITNESSES.get(name, ()):
        named.update(b for b in _failures(obj, key, value(data[key]))
                     if b in declared)
    assert declared - named == set(), f"{name}: residuals no change can fail"


@pytest.mark.parametrize("name", sorted(ROOTS))
def test_validate_reads_every_declared_residual(name, monkeypatch):
    """A residual replaced by one that does not hold is named by the check:
    nothing between residuals() and the verdict drops one."""
    obj = ROOTS[name]()
    cls = type(obj)
    names = list(obj.spot_residuals())
    for n in names:
        def broken(self, n=n):
            return {k: sp.Integer(k == n) for k in names}
        with monkeypatch.context() as mp:
            mp.setattr(cls, "spot_residuals", broken)
            assert f"{cls.__name__}.{n}" in obj.failures(random.Random(2))
