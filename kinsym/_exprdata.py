"""sympy expressions as plain JSON data, and back, without running any code.

An expression set is a table of nodes; each node refers to earlier nodes by
index, so the table is a DAG (shared subexpressions are stored once) and is
read in one flat pass, never recursively. Node kinds:

* ``["Integer", "-12"]``, ``["Rational", "1", "3"]``: decimal strings of
  bounded length; ``["Float", sign, hex_mantissa, exponent, precision]``;
* ``["Const", "pi"]``: one of a few named constants (pi, E, I, oo, ...);
* ``["Symbol", name, {assumption: bool}]``: ``name`` a plain identifier;
* ``["Poly", [gen, ...], [[exponents], "p", "q"], ...]``: a polynomial with
  rational coefficients in the generator nodes, as exponent vectors;
* ``[constructor, child, ...]``: one of the whitelisted sympy classes below,
  applied to child nodes only (never to a raw literal: some sympy functions
  would ``sympify`` a string argument).

:func:`load` accepts exactly this and raises :class:`FormatError` on anything
else; it never calls ``eval``, ``sympify`` or ``parse_expr``. Before a node is
built it bounds, counting shared nodes once (:class:`_Bounds`), the size of
the node written out as a tree, the digits that arithmetic on its numbers can
reach and its degree, so that neither loading nor a later substitution of
small rationals (the spot checks) can be made to run without end; the
constructors run with sympy's evaluation off. ``log`` is not in the
whitelist (``exp(n*log(x))`` evaluates to ``x**n``) and powers have rational
exponents only.
"""

from __future__ import annotations

import re
from collections.abc import Mapping

import sympy as sp
from sympy.core.assumptions import _assume_defined
from sympy.functions.elementary.piecewise import ExprCondPair

__all__ = ["FormatError", "dump", "load", "CONSTRUCTORS"]

MAX_NODES = 2_000_000
MAX_DIGITS = 4000  # below Python's int/str conversion limit
MAX_ARGS = 1_000_000
MAX_EXPONENT = 1000
MAX_TREE = 1_000_000  # nodes of one expression written out as a tree
MAX_DEGREE = 2000  # total degree in the symbols (Mul adds, Pow multiplies)
_MAX_BITS = int(MAX_DIGITS * 3.33) + 1

_CLASSES = (
    sp.Add, sp.Mul, sp.Pow, sp.Tuple,
    sp.sin, sp.cos, sp.tan, sp.cot, sp.sec, sp.csc,
    sp.asin, sp.acos, sp.atan, sp.acot, sp.atan2,
    sp.sinh, sp.cosh, sp.tanh, sp.exp,  # no log: exp(n log x) evaluates to x**n
    sp.Abs, sp.sign, sp.re, sp.im, sp.conjugate, sp.floor, sp.ceiling,
    sp.Min, sp.Max, sp.Heaviside, sp.ImmutableDenseMatrix,
    sp.Piecewise, ExprCondPair, sp.Eq, sp.Ne, sp.Lt, sp.Le, sp.Gt, sp.Ge,
    sp.And, sp.Or, sp.Not,
)
#: constructor name -> sympy class, the only callables a file can name
CONSTRUCTORS: Mapping[str, type] = {c.__name__: c for c in _CLASSES}
_NAME_OF = {c: n for n, c in CONSTRUCTORS.items()}
_CONSTS = {"pi": sp.pi, "E": sp.E, "I": sp.I, "oo": sp.oo, "-oo": -sp.oo,
           "zoo": sp.zoo, "nan": sp.nan, "EulerGamma": sp.EulerGamma,
           "true": sp.true, "false": sp.false}
_CONST_NAME = {v: k for k, v in _CONSTS.items()}
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]{0,99}\Z")
_INT = re.compile(rf"-?[0-9]{{1,{MAX_DIGITS}}}\Z")
_HEX = re.compile(rf"[0-9a-f]{{1,{MAX_DIGITS}}}\Z")
_ASSUMPTIONS = frozenset(_assume_defined)


class FormatError(ValueError):
    """The data are not an expression table this module wrote."""


# -- dump ---------------------------------------------------------------------


class _Table:
    def __init__(self) -> None:
        self.nodes: list[list] = []
        self.index: dict[sp.Basic, int] = {}

    def add(self, e: sp.Basic) -> int:
        if e in self.index:
            return self.index[e]
        node = self._node(e)
        self.nodes.append(node)
        self.index[e] = len(self.nodes) - 1
        return self.index[e]

    def _node(self, e: sp.Basic) -> list:
        if e.is_Integer:
            return ["Integer", str(int(e))]
        if e.is_Rational:
            return ["Rational", str(e.p), str(e.q)]
        if e.is_Float:
            sign, man, exp, _ = e._mpf_
            return ["Float", int(sign), format(int(man), "x"), int(exp), int(e._prec)]
        if e in _CONST_NAME:
            return ["Const", _CONST_NAME[e]]
        if type(e) is sp.Symbol:
            if not _safe_name(e.name):
                raise FormatError(f"symbol name {e.name!r} is not an identifier")
            return ["Symbol", e.name, dict(sorted(e._assumptions_orig.items()))]
        if type(e) is sp.Add:
            poly = self._poly(e)
            if poly is not None:
                return poly
        cls = type(e)
        if cls not in _NAME_OF:
            raise FormatError(f"{cls.__name__} cannot be stored")
        return [_NAME_OF[cls], *(self.add(a) for a in e.args)]

    def _poly(self, e: sp.Add) -> list | None:
        """e as exponent vectors over its symbols, if it is such a polynomial
        and rebuilding it gives back the very same expression."""
        terms: list[tuple[sp.Rational, dict[sp.Symbol, int]]] = []
        for term in e.args:
            c, rest = term.as_coeff_Mul()
            if not c.is_Rational:
                return None
            powers: dict[sp.Symbol, int] = {}
            for f in sp.Mul.make_args(rest):
                if f == 1:
                    continue
                base, k = (f.base, f.exp) if f.is_Pow else (f, sp.Integer(1))
                if type(base) is not sp.Symbol or not k.is_Integer or k <= 0:
                    return None
                powers[base] = int(k)
            terms.append((c, powers))
        gens = sorted({g for _, p in terms for g in p}, key=sp.default_sort_key)
        if not gens or _rebuild_poly(gens, [([p.get(g, 0) for g in gens], c)
                                            for c, p in terms]) != e:
            return None
        return ["Poly", [self.add(g) for g in gens],
                *([[p.get(g, 0) for g in gens], str(c.p), str(c.q)]
                  for c, p in terms)]


def _safe_name(name: str) -> bool:
    # A plain identifier, no dunder.  Python keywords (Sec. 3's ``lambda``)
    # are fine: lambdify replaces any name that is not a safe identifier by a
    # Dummy before it writes code.
    return bool(_IDENT.match(name)) and not name.startswith("__")


def _rebuild_poly(gens, terms) -> sp.Expr:
    out = []
    for exps, c in terms:
        factors = [g**k if k != 1 else g for g, k in zip(gens, exps, strict=True)
                   if k]
        out.append(sp.Mul(c, *factors))
    return sp.Add(*out)


def dump(exprs: Mapping[str, sp.Basic]) -> dict:
    """The JSON-ready table of ``exprs``; FormatError for an unsupported node."""
    table = _Table()
    roots = {}
    for name, e in exprs.items():
        if not isinstance(name, str):
            raise FormatError("names must be strings")
        roots[name] = table.add(sp.sympify(e, strict=True))
    return {"nodes": table.nodes, "exprs": roots}


# -- load ---------------------------------------------------------------------


def _str_int(v: object, what: str) -> int:
    if not isinstance(v, str) or not _INT.match(v):
        raise FormatError(f"{what} is not a decimal integer string")
    return int(v)


def _small_int(v: object, what: str, lo: int, hi: int) -> int:
    if type(v) is not int or not lo <= v <= hi:
        raise FormatError(f"{what} is not an integer in [{lo}, {hi}]")
    return v


def _ref(v: object, built: list) -> sp.Basic:
    if type(v) is not int or not 0 <= v < len(built):
        raise FormatError("a node refers to a node that is not before it")
    return built[v]


def _leaf(kind: str, node: list) -> sp.Basic:
    if kind == "Integer" and len(node) == 2:
        return sp.Integer(_str_int(node[1], "Integer"))
    if kind == "Rational" and len(node) == 3:
        q = _str_int(node[2], "Rational denominator")
        if q == 0:
            raise FormatError("Rational with a zero denominator")
        return sp.Rational(_str_int(node[1], "Rational numerator"), q)
    if kind == "Float" and len(node) == 5:
        sign = _small_int(node[1], "Float sign", 0, 1)
        if not isinstance(node[2], str) or not _HEX.match(node[2]):
            raise FormatError("Float mantissa is not a hex string")
        man = int(node[2], 16)
        exp = _small_int(node[3], "Float exponent", -(10**6), 10**6)
        prec = _small_int(node[4], "Float precision", 1, _MAX_BITS)
        return sp.Float((sign, node[2], exp, man.bit_length()), precision=prec)
    if kind == "Const" and len(node) == 2:
        if not isinstance(node[1], str) or node[1] not in _CONSTS:
            raise FormatError("unknown constant")
        return _CONSTS[node[1]]
    if kind == "Symbol" and len(node) == 3:
        name, assumptions = node[1], node[2]
        if not isinstance(name, str) or not _safe_name(name):
            raise FormatError("symbol name is not a plain identifier")
        if not isinstance(assumptions, dict) or not all(
                k in _ASSUMPTIONS and type(v) is bool for k, v in assumptions.items()):
            raise FormatError(f"symbol {name} has unknown assumptions")
        return sp.Symbol(name, **assumptions)
    raise FormatError(f"malformed {kind} node")


def _poly(node: list, built: list, bounds: _Bounds) -> sp.Expr:
    if len(node) < 3 or not isinstance(node[1], list):
        raise FormatError("malformed Poly node")
    gens = [_ref(g, built) for g in node[1]]
    if not gens or not all(type(g) is sp.Symbol for g in gens):
        raise FormatError("Poly generators must be symbols")
    terms = []
    for t in node[2:]:
        if not isinstance(t, list) or len(t) != 3 or not isinstance(t[0], list) \
                or len(t[0]) != len(gens):
            raise FormatError("malformed Poly term")
        exps = [_small_int(k, "exponent", 0, MAX_EXPONENT) for k in t[0]]
        q = _str_int(t[2], "coefficient denominator")
        if q == 0:
            raise FormatError("coefficient with a zero denominator")
        terms.append((exps, sp.Rational(_str_int(t[1], "coefficient"), q)))
    bounds.poly(len(gens), terms)
    return _rebuild_poly(gens, terms)


_LOGIC = frozenset({"And", "Or", "Not"})
_ANY = frozenset({"Tuple", "ImmutableDenseMatrix", "Piecewise", "ExprCondPair"})


def _check_types(kind: str, args: list) -> None:
    """Arguments of the kind the constructor takes (sympy would otherwise warn
    or fail in its own ways): expressions for arithmetic, functions and
    relations, booleans for logic."""
    want = sp.logic.boolalg.Boolean if kind in _LOGIC else sp.Expr
    if kind not in _ANY and not all(isinstance(a, want) for a in args):
        raise FormatError(f"{kind} node with an argument of the wrong kind")


def _check_arithmetic(kind: str, args: list) -> None:
    """Bound what sympy evaluates while it builds a node: a canonical
    expression has at most one number in a sum or product, and a numeric power
    has a small exponent. (Else a few nodes could ask for 2**(10**4000).)"""
    if kind in ("Add", "Mul") and sum(1 for a in args if a.is_Number) > 1:
        raise FormatError(f"{kind} node with more than one number")
    if kind == "Pow" and len(args) == 2 and args[1].is_Number:
        e = args[1]
        if not e.is_Rational or abs(e.p) > MAX_EXPONENT or e.q > MAX_EXPONENT:
            raise FormatError("Pow node with an exponent that is too large")


def _check_size(e: sp.Basic) -> None:
    """No number grows past the literal bound by arithmetic between nodes."""
    for a in (e, *e.args):  # the node and its coefficient (a Mul's first arg)
        if a.is_Rational and max(abs(a.p), a.q).bit_length() > _MAX_BITS:
            raise FormatError(f"a number of more than {MAX_DIGITS} digits")


class _Bounds:
    """Per node, with sharing (each node counted once, from its arguments'
    counts): the size of the *expanded* tree, a bound on the digits of any
    number that evaluating the node can produce, and a bound on its degree in
    the symbols. A DAG is small on disk yet may be a huge tree to any walk
    that does not share (xreplace, lambdify, printing); substituting numbers
    for symbols multiplies digits by the degree. All three are checked
    *before* a node is built, so neither building nor a later substitution
    of small rationals can be asked for an unbounded amount of work."""

    def __init__(self) -> None:
        self.size: list[int] = []
        self.digits: list[int] = []
        self.degree: list[int] = []

    def leaf(self, digits: int, degree: int) -> None:
        self._push(1, digits, degree)

    def poly(self, n_gens: int, terms: list) -> None:
        n = len(terms)
        self._push(1 + n_gens + n * (1 + n_gens),
                   max(_ndigits(c) for _, c in terms) + len(str(n)),
                   max(sum(exps) for exps, _ in terms))

    def node(self, kind: str, refs: list[int], args: list) -> None:
        size = 1 + sum(self.size[i] for i in refs)
        dig = [self.digits[i] for i in refs] or [0]
        deg = [self.degree[i] for i in refs] or [0]
        if kind == "Add":
            digits, degree = max(dig) + len(str(size)), max(deg)
        elif kind == "Mul":
            digits, degree = sum(dig), sum(deg)
        elif kind == "Pow":
            if len(args) != 2 or not args[1].is_Rational:
                raise FormatError("Pow node whose exponent is not a rational")
            k = abs(args[1].p)
            digits, degree = dig[0] * max(k, 1) + dig[1], deg[0] * k
        else:  # functions, relations, containers: no arithmetic of their own
            digits, degree = max(dig) + 1, max(deg)
        self._push(size, digits, degree)

    def _push(self, size: int, digits: int, degree: int) -> None:
        if size > MAX_TREE:
            raise FormatError(f"an expression of more than {MAX_TREE} nodes "
                              "as a tree")
        if digits > MAX_DIGITS:
            raise FormatError(f"arithmetic to more than {MAX_DIGITS} digits")
        if degree > MAX_DEGREE:
            raise FormatError(f"a degree above {MAX_DEGREE}")
        self.size.append(size)
        self.digits.append(digits)
        self.degree.append(degree)


def _ndigits(r: sp.Rational) -> int:
    return len(str(max(abs(r.p), r.q)))


def _leaf_bounds(e: sp.Basic) -> tuple[int, int]:
    """(digits, degree) of a leaf."""
    if e.is_Rational:
        return _ndigits(e), 0
    if e.is_Float:
        return int(e._prec / 3.32) + 1, 0
    return (0, 1) if e.is_Symbol else (1, 0)


def _build(kind: str, args: list) -> sp.Basic:
    # sympy's own evaluation off (the kwarg, not the global switch, which
    # clears sympy's cache); ExprCondPair has no switch and evaluates nothing
    if kind == "ExprCondPair":
        return ExprCondPair(*args)
    return CONSTRUCTORS[kind](*args, evaluate=False)


def load(payload: object) -> dict[str, sp.Basic]:
    """The expressions of a table written by :func:`dump`.

    Every node is checked against the whitelist, and against the bounds of
    :class:`_Bounds`, before anything is built; constructors run with
    sympy's automatic evaluation off (a table written by :func:`dump` holds
    canonical expressions already, so nothing changes for it).
    FormatError (a ValueError) for anything else.
    """
    if not isinstance(payload, dict) or set(payload) != {"nodes", "exprs"}:
        raise FormatError("payload must hold exactly 'nodes' and 'exprs'")
    nodes, roots = payload["nodes"], payload["exprs"]
    if not isinstance(nodes, list) or not isinstance(roots, dict):
        raise FormatError("'nodes' must be a list and 'exprs' an object")
    if len(nodes) > MAX_NODES:
        raise FormatError(f"more than {MAX_NODES} nodes")
    built: list[sp.Basic] = []
    bounds = _Bounds()
    for node in nodes:
        if not isinstance(node, list) or not node or not isinstance(node[0], str) \
                or len(node) > MAX_ARGS:
            raise FormatError("a node must be a non-empty list headed by a name")
        kind = node[0]
        try:
            if kind == "Poly":
                built.append(_poly(node, built, bounds))
            elif kind in CONSTRUCTORS:
                args = [_ref(a, built) for a in node[1:]]
                _check_types(kind, args)
                _check_arithmetic(kind, args)
                bounds.node(kind, node[1:], args)
                built.append(_build(kind, args))
            else:
                built.append(_leaf(kind, node))
                bounds.leaf(*_leaf_bounds(built[-1]))
            _check_size(built[-1])
        except FormatError:
            raise
        except Exception as exc:  # sympy refused the arguments (e.g. an arity)
            raise FormatError(f"{kind} node: {type(exc).__name__}") from None
    out = {name: _ref(i, built) for name, i in roots.items()}
    if sum(bounds.size[i] for i in roots.values()) > MAX_TREE:
        raise FormatError(f"expressions of more than {MAX_TREE} nodes as trees")
    return out
    return {name: _ref(i, built) for name, i in roots.items()}
