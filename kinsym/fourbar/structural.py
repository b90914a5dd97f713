"""Structural error: the true output angle from exact loop closure.

The derived f (9a) is ``P cos(phi2) + Q sin(phi2) + R = 0`` for fixed phi1
(see derive_linkage.output_angle_form), so the linkage's own phi2 is
``atan2(Q, P) + s acos(-R / sqrt(P^2 + Q^2))``. The assembly sign s is the
one that gives phi2 = 0 straight ahead; it cannot change along the range
without passing a dead centre (R^2 = P^2 + Q^2), where the linkage stops
assembling, which is what ``assemblable`` reports.

The N_EVAL-point grid is the definition. :func:`structural_many` runs it
compiled (``kinsym.fourbar._cstructural``, C generated from the derivation by
``scripts/gen_ckernels.py``), with the grid's own answer from about a tenth
of its points; the numpy loop here is the reference the tests hold it to,
and what runs where the extension is not built.
"""

from __future__ import annotations

import importlib
import os
import re
import threading
import warnings
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from types import ModuleType
from typing import Literal

import numpy as np

__all__ = ["StructuralError", "assembly_sign", "output_angle", "structural_error",
           "structural_many", "structural_compiled", "compiled", "quadrature_rules",
           "NoCompiledKernel", "N_EVAL", "RULE_DEGREES"]

N_EVAL = 1001  # dense uniform grid in phi1 for max/rms of the structural error
RULE_DEGREES = (32, 64, 128)  # the fast path's quadrature rules, in order


def kernels(backend: str = "numpy"):
    """kinsym.fourbar.kernels.kernels, imported on first use: the compiled
    path needs neither it nor sympy."""
    from kinsym.fourbar.kernels import kernels as k

    return k(backend)


class NoCompiledKernel(RuntimeWarning):
    """The C extension is not built (no compiler at install): the numpy
    reference path runs instead, slower, with the same answers."""


_NO_COMPILED_ENV = "KINSYM_NO_COMPILED"  # "1": always the numpy reference
_LOCK = threading.Lock()
_STATE: dict = {}


def compiled(name: str = "_cstructural") -> ModuleType | None:
    """The C extension ``kinsym.fourbar.<name>`` (``_cstructural``, the
    structural error; ``_cengine``, the float64 engine stages; generated from
    the derivation by ``scripts/gen_ckernels.py``, built at install), or None
    when it cannot be imported, which a :class:`NoCompiledKernel` warning
    says once per process and module. The environment variable
    KINSYM_NO_COMPILED=1 selects the numpy path without a warning."""
    if os.environ.get(_NO_COMPILED_ENV) == "1":
        return None
    if name in _STATE:  # decided: no lock needed to read it
        return _STATE[name]
    with _LOCK:
        if name in _STATE:
            return _STATE[name]
        try:
            mod = importlib.import_module(f"kinsym.fourbar.{name}")
            why = _stale(mod, name)
        except ImportError as exc:
            mod, why = None, exc
        if why is not None:
            mod = None
        _STATE[name] = mod
    if mod is None:
        what = ("structural-error kernel" if name == "_cstructural"
                else "engine kernel")
        warnings.warn(f"kinsym: the compiled {what} is not "
                      f"available ({why}); using the numpy reference path "
                      "(same results, slower). Reinstalling kinsym with a C "
                      "compiler and the Python headers builds it.",
                      NoCompiledKernel, stacklevel=3)
    return mod


_C_SOURCE = Path(__file__).with_name("_cstructural.c")


def _stale(mod, name: str = "_cstructural") -> str | None:
    """Why an in-place build is not the C source beside it (a checkout whose
    generated file changed after the build), else None; an installed wheel
    carries no source and is what it was built from."""
    src = _C_SOURCE if name == "_cstructural" else _C_SOURCE.with_name(f"{name}.c")
    try:
        text = src.read_text(encoding="utf-8")
    except OSError:
        return None
    found = re.search(r'#define KEY "([0-9a-f]+)"', text)
    if found and found.group(1) != getattr(mod, "KEY", None):
        return (f"built from another {src.name} (key {mod.KEY!r}, the "
                f"source's {found.group(1)!r}): rebuild it")
    return None


@cache
def quadrature_rules(n_eval: int, degrees: tuple[int, ...] = RULE_DEGREES
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """(nodes, weights, sizes) of the fast path's rules, or None for a grid
    too small for them.

    Rule k has degrees[k] + 1 nodes: the grid indices nearest the
    Chebyshev-Lobatto points (moved apart by one index where two would
    coincide at the ends), and weights with ``sum(w * f[nodes]) == mean(f)``
    for every polynomial f of degree <= degrees[k] in the grid's index: the
    discrete mean on this very grid, not the integral. Solved in the
    Chebyshev basis, where the system is well conditioned; the points of a
    rule are nearly those of the next (Chebyshev-Lobatto points nest), so a
    finer rule adds about as many points as the one before it has.
    Concatenated over the rules, ``sizes`` their node counts.
    """
    if n_eval < 4 * (max(degrees) + 1):
        return None
    means = _chebyshev_rows(np.linspace(-1.0, 1.0, n_eval), max(degrees),
                            reduce=np.mean)
    nodes, weights = [], []
    for deg in degrees:
        k = np.arange(deg + 1)
        idx = np.rint((1.0 - np.cos(np.pi * k / deg)) * (n_eval - 1) / 2)
        for j in range(1, deg // 2 + 1):  # apart by one index at the ends
            idx[j] = max(idx[j], idx[j - 1] + 1)
            idx[deg - j] = min(idx[deg - j], idx[deg - j + 1] - 1)
        if np.any(np.diff(idx) < 1):
            return None
        V = _chebyshev_rows(-1.0 + 2.0 * idx / (n_eval - 1), deg)
        mean = means[:deg + 1]
        w = _solve(V, mean)
        if not (np.sum(np.abs(w)) < 1.1 and abs(w.sum() - 1.0) < 1e-13
                and np.max(np.abs(V @ w - mean)) < 1e-13):
            return None  # unstable weights: the literal loop instead
        nodes.append(idx)
        weights.append(w)
    return (np.concatenate(nodes), np.concatenate(weights),
            np.array([v.size for v in nodes], dtype=float))


def _solve(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A x = b by Gaussian elimination with partial pivoting, in numpy row
    operations: for these small systems, LAPACK's threaded solve costs more
    in wall time than it saves on a busy machine."""
    n = b.size
    M = np.column_stack([A, b]).astype(float)
    for k in range(n):
        p = k + int(np.argmax(np.abs(M[k:, k])))
        if p != k:
            M[[k, p]] = M[[p, k]]
        M[k + 1:, k:] -= np.outer(M[k + 1:, k] / M[k, k], M[k, k:])
    x = np.zeros(n)
    for k in range(n - 1, -1, -1):
        x[k] = (M[k, n] - M[k, k + 1:n] @ x[k + 1:]) / M[k, k]
    return x


def _chebyshev_rows(t: np.ndarray, degree: int, reduce=None) -> np.ndarray:
    """T_k(t) for k = 0 .. degree by the three-term recurrence, as rows
    (degree + 1, t.size), or ``reduce`` of each row (two rows in memory)."""
    keep = (lambda r: r.copy()) if reduce is None else reduce
    prev, cur = np.ones_like(t), t.copy()
    out = [keep(prev), keep(cur)]
    for _ in range(2, degree + 1):
        prev, cur = cur, 2.0 * t * cur - prev
        out.append(keep(cur))
    return np.array(out[:degree + 1])


_EMPTY = np.zeros(0)
_TWO_PI = 2 * np.pi
_GRID_BUDGET = 32 * 1001  # elements per sub-chunk of structural_many (in cache)


def _wrap(a: np.ndarray) -> np.ndarray:
    """a - 2 pi round(a / 2 pi): into [-pi, pi] (rint is 3x faster than %)."""
    return a - _TWO_PI * np.rint(a / _TWO_PI)


def assembly_sign(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The assembly branch s (+1 or -1) of each linkage: the one that gives
    phi2 = 0 straight ahead (phi1 = 0)."""
    k = kernels("numpy")
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        P0, Q0, R0 = (_full(v, np.shape(x)) for v in k.pqr(0.0, x, y))
        c0 = np.arctan2(Q0, P0)
        h0 = np.arccos(np.clip(-R0 / np.hypot(P0, Q0), -1, 1))
    return np.where(np.abs(_wrap(c0 + h0)) <= np.abs(_wrap(c0 - h0)), 1.0, -1.0)


def output_angle(phi1: np.ndarray, x: float, y: float,
                 sign: int | None = None) -> tuple[np.ndarray, np.ndarray, int]:
    """phi2 of the linkage (x, y) at phi1 (rad), the margin and the sign.

    Returns (phi2, margin, sign): margin = 1 - (R^2 / (P^2 + Q^2)) is >= 0
    where the linkage assembles; phi2 is NaN where it does not (callers turn
    that into a flag, never into a printed number).
    """
    k = kernels("numpy")
    phi1 = np.asarray(phi1, dtype=float)
    if sign is None:
        sign = int(assembly_sign(np.asarray(x, dtype=float), np.asarray(y, float)))
    P, Q, R = (np.broadcast_to(np.asarray(v, dtype=float), phi1.shape)
               for v in k.pqr(phi1, x, y))
    norm = np.hypot(P, Q)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = -R / norm
    margin = 1.0 - ratio**2
    ok = np.isfinite(margin) & (margin >= -1e-12)
    phi2 = np.full(phi1.shape, np.nan)
    phi2[ok] = _wrap(np.arctan2(Q[ok], P[ok])
                     + sign * np.arccos(np.clip(ratio[ok], -1, 1)))
    return phi2, margin, sign


@dataclass
class StructuralError:
    """Structural error phi2_linkage - phi2_steering over the range (deg)."""

    phi1: np.ndarray  # rad
    error: np.ndarray  # rad; NaN where the linkage cannot assemble
    assemblable: bool
    min_margin: float

    @property
    def rms_deg(self) -> float | None:
        if not self.assemblable:
            return None
        return float(np.degrees(np.sqrt(np.mean(self.error**2))))

    @property
    def max_deg(self) -> float | None:
        if not self.assemblable:
            return None
        return float(np.degrees(np.max(np.abs(self.error))))


def structural_error(x: float, y: float, rho: float, lo_deg: float, hi_deg: float,
                     n_eval: int = N_EVAL) -> StructuralError:
    """Structural error of linkage (x, y) against the steering condition (3a)."""
    k = kernels("numpy")
    phi1 = np.radians(np.linspace(lo_deg, hi_deg, n_eval))
    phi2, margin, _ = output_angle(phi1, x, y)
    ideal = np.asarray(k.phi2(phi1, rho), dtype=float)
    err = _wrap(phi2 - ideal)
    ok = bool(np.all(np.isfinite(err)))
    return StructuralError(phi1=phi1, error=err, assemblable=ok,
                           min_margin=float(np.nanmin(margin)))


def _full(v, shape) -> np.ndarray:
    """v as a float array of ``shape`` (kernel outputs may be constants)."""
    a = np.asarray(v, dtype=float)
    return a if a.shape == shape else np.full(shape, a)


def _rows(coef, like) -> list[np.ndarray]:
    return [_full(v, like.shape) for v in coef]


def _lin(t, c1, s1) -> np.ndarray:
    """t[0] c1 + t[1] s1 + t[2] with t (rows, 1) coefficients."""
    out = c1 * t[0]
    out += s1 * t[1]
    out += t[2]
    return out


def _row_sum(a: np.ndarray) -> np.ndarray:
    """Sum over the last axis in one fixed pairwise order (zero padded to a
    power of two, halves added): a row's sum never depends on how many rows
    come with it (numpy's own reductions change order with the shape)."""
    n = a.shape[-1]
    size = 1 << max(0, (n - 1).bit_length())
    if size != n:
        b = np.zeros((*a.shape[:-1], size))
        b[..., :n] = a
        a = b
    while a.shape[-1] > 1:
        h = a.shape[-1] // 2
        a = a[..., :h] + a[..., h:]
    return a[..., 0]


def _grid(lo, hi, n_eval: int) -> tuple[np.ndarray, np.ndarray]:
    """cos and sin of the uniform phi1 grid of every row (rows, n_eval)."""
    phi1 = np.radians(np.linspace(lo, hi, n_eval, axis=-1))
    return np.cos(phi1), np.sin(phi1)


def structural_many(x, y, rho, lo, hi, n_eval: int = N_EVAL,
                    method: Literal["auto", "numpy", "literal", "fast"] = "auto"
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`structural_error` for many linkages at once: (assemblable, rms
    deg, max deg) arrays; x, y, rho, lo, hi (deg) are per-linkage arrays.

    ``method``: "auto" is the compiled fast path where the C extension is
    built (:func:`structural_compiled`), else "numpy", the reference below;
    "literal" and "fast" name the compiled modes.
    """
    if method not in ("auto", "numpy", "literal", "fast"):
        raise ValueError(f"method={method!r}; allowed: auto, numpy, literal, fast")
    if method != "numpy" and (method != "auto" or compiled() is not None):
        ok, rms, mx, _evals, _fb = structural_compiled(
            x, y, rho, lo, hi, n_eval, fast=method != "literal")
        return ok, rms, mx
    return _structural_numpy(x, y, rho, lo, hi, n_eval)


def structural_compiled(x, y, rho, lo, hi, n_eval: int = N_EVAL, fast: bool = True
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                   int]:
    """The compiled structural error: (assemblable, rms deg, max deg,
    evaluations per linkage, how many linkages fell back to the literal loop).

    ``fast=False``: the literal N_EVAL-point loop, the definition. ``fast``:
    the rms from quadrature rules exact on the grid (:func:`quadrature_rules`),
    taken at the first that agrees with the one before to 1e-10 relative, and
    the grid's exact maximum and minimum assembly margin from windows grown
    around the extrema of that rule's points; the literal loop runs where no
    two rules agree, where the rms is below 1e-6 rad (there each value's
    rounding, ~1e-16 rad, is more than 1e-10 of it) or a value is not
    finite. The GIL is released during the loop.
    """
    mod = compiled()
    if mod is None:
        raise RuntimeError("the compiled structural-error kernel is not built")
    cols = [np.ascontiguousarray(v, dtype=float).reshape(-1)
            for v in (x, y, rho, lo, hi)]
    n = max(c.size for c in cols)
    if any(c.size != n for c in cols):
        cols = [np.ascontiguousarray(c) for c in np.broadcast_arrays(*cols)]
    ok, out = np.zeros(n, dtype=bool), np.zeros((4, n))
    rules = quadrature_rules(int(n_eval)) if fast else None
    nodes, weights, sizes = rules if rules is not None else (_EMPTY,) * 3
    mod.structural(*cols, int(n_eval), 0 if rules is None else 1, nodes, weights,
                   sizes, ok, out[0], out[1], out[2], out[3, :1] if n else
                   np.zeros(1))
    fallbacks = int(out[3, 0]) if n else 0
    return ok, out[0], out[1], out[2].astype(np.int64), fallbacks


def _structural_numpy(x, y, rho, lo, hi, n_eval: int = N_EVAL):
    """The numpy reference of :func:`structural_many`.

    Same grid, sign rule and margin test as structural.output_angle. The
    error phi2_linkage - phi2_steering is one angle: the direction (P, Q)
    turned back by the steering direction (u, v) of eq. (3a) and on by the
    branch angle s acos(-R / |P, Q|), composed as plane rotations, so that
    one atan2 gives it in [-pi, pi]. A sub-chunk whose linkages share one
    data range evaluates cos, sin of that grid once.
    """
    k = kernels("numpy")
    x, y, rho, lo, hi = (np.asarray(v, dtype=float).reshape(-1)
                         for v in (x, y, rho, lo, hi))
    out_ok = np.zeros(x.size, dtype=bool)
    out_rms, out_max = np.zeros(x.size), np.zeros(x.size)
    step = max(1, _GRID_BUDGET // n_eval)
    for s in range(0, x.size, step):
        sl = slice(s, s + step)
        xs, ys = x[sl, None], y[sl, None]
        rs, ls, hs = rho[sl], lo[sl], hi[sl]
        if np.all(rs == rs[0]) and np.all(ls == ls[0]) and np.all(hs == hs[0]):
            rs, ls, hs = rs[:1], ls[:1], hs[:1]
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            sign = assembly_sign(xs, ys)
            c1, s1 = _grid(ls[:, None], hs[:, None], n_eval)
            c1, s1 = c1[:, 0], s1[:, 0]
            v, u = k.phi2_dir(c1, s1, rs[:, None])
            co = _rows(k.pqr_lin(xs, ys), xs)
            P, Q, R = (_lin(co[i:i + 3], c1, s1) for i in (0, 3, 6))
            ratio = np.sqrt(P * P + Q * Q)
            np.divide(R, ratio, out=ratio)
            np.negative(ratio, out=ratio)
            cosb = 1.0 - ratio * ratio
            ok = np.all(cosb >= -1e-12, axis=1)  # False for NaN
            np.clip(ratio, -1, 1, out=ratio)
            sinb = np.sqrt(np.maximum(1.0 - ratio * ratio, 0.0))
            sinb *= sign
            a = P * u + Q * v  # (P, Q) turned back by the steering phi2
            b = Q * u - P * v
            err = np.arctan2(b * ratio + a * sinb, a * ratio - b * sinb)
        err[~ok] = 0.0
        out_ok[sl] = ok
        out_rms[sl] = np.degrees(np.sqrt(_row_sum(err * err) / n_eval))
        out_max[sl] = np.degrees(np.max(np.abs(err), axis=1))
    return out_ok, out_rms, out_max
