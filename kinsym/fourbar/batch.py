"""Vectorized synthesis of many steering four-bars at once (Sec. 2.3, batched).

``synthesize_batch`` runs the same octic route as
:func:`kinsym.fourbar.synthesis.synthesize` (``digits=None``) for N cases in
numpy arrays: moments (eq. 10 through 9b) -> r8..r0 (eq. 16, lambdified
kernel) -> all roots from batched 8x8 companion eigenvalues -> the real-root
decision of :mod:`kinsym.fourbar.roots` (a case whose count is in doubt goes
to exact isolation, :func:`kinsym.fourbar.certify.certify_octic`, so no root
is dropped) -> x from 3x3 companions of the cubic (12), checked on (13) ->
Newton on (11a)-(11b) with the Hessian kernel -> kind -> link lengths
(eqs. 17-18) -> per case the lowest-z minimum that assembles over the range,
with its structural error from exact loop closure (as in
:mod:`kinsym.fourbar.structural`, same grid).

Cases are processed in chunks so that memory stays bounded (about 0.3 GiB
for any N at the default chunk); chunks may run on several threads (numpy
releases the GIL in its loops; exact isolation is serialized by a lock
because FLINT's precision is a process-wide setting).
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from kinsym.errors import InputError, check_int
from kinsym.fourbar.data import N_MAX, RHO_MAX
from kinsym.fourbar.kernels import kernels
from kinsym.fourbar.structural import N_EVAL, structural_many
from kinsym.fourbar.synthesis import COUPLER_MIN
from kinsym.fourbar.vectorized import (
    KINDS,
    bcast,
    certified_roots,
    classify,
    dedupe,
    extended_octic,
    newton,
    real_roots,
    x_candidates,
)

__all__ = ["BatchResult", "synthesize_batch", "REASONS", "CHUNK", "KINDS",
           "KIND_DOUBT"]

CHUNK = 4096  # cases per chunk: ~40 MB per (chunk x N_EVAL) float array
# Hessian eigenvalue ratio below which a point's kind (minimum or saddle) can
# flip with the last bit of the moments (seen for ranges under ~20 deg).
KIND_DOUBT = 1e-6

(OK, NO_MINIMUM, NO_ACCEPTABLE_MINIMUM, CERTIFY_FAILED, ROOT_COUNT_MISMATCH,
 NON_FINITE) = range(6)
REASONS = {
    OK: "ok",
    NO_MINIMUM: "no local minimum among the real critical points",
    NO_ACCEPTABLE_MINIMUM: "no minimum with |a3|/a1 >= 0.01, x, y != 0 that "
    "assembles over the whole range",
    CERTIFY_FAILED: "exact isolation of the octic failed (degenerate data)",
    ROOT_COUNT_MISMATCH: "certified real-root count differs from the distinct y "
    "polished (synthesize raises NumericalError here)",
    NON_FINITE: "a value of the optimum came out non-finite (flagged, not shown)",
}


@dataclass(frozen=True)
class BatchResult:
    """Per-case optimum of :func:`synthesize_batch` (a1 = 1, lengths in a1).

    Value fields are ``numpy.ma.MaskedArray``: masked (data 0.0, never NaN)
    where ``valid`` is False; ``reason`` holds the code (see ``REASONS``).
    Counts are plain int arrays, defined for every case.
    """

    rho: np.ndarray
    lo_deg: np.ndarray
    hi_deg: np.ndarray
    n: int
    beta_deg: np.ma.MaskedArray  # eq. (17)
    a2: np.ma.MaskedArray  # = a4, eq. (18)
    a3: np.ma.MaskedArray  # coupler, signed (negative: crossed)
    x: np.ma.MaskedArray  # eq. (8a)
    y: np.ma.MaskedArray  # eq. (8b)
    z: np.ma.MaskedArray  # eq. (10a)
    error_rms_deg: np.ma.MaskedArray  # structural error on N_EVAL points
    error_max_deg: np.ma.MaskedArray
    n_real: np.ndarray  # distinct real roots of the octic (16)
    n_critical: np.ndarray  # real critical points of z after dedupe
    n_minima: np.ndarray  # local minima among them (acceptable or not)
    certified: np.ndarray  # bool: root count decided by exact isolation
    ill_conditioned: np.ndarray  # bool: a Hessian with |l_min|/|l_max| < 1e-6;
    # its kind may depend on float64 rounding (use synthesize(digits=50))
    valid: np.ndarray  # bool
    reason: np.ndarray  # int8 code, OK where valid

    def __len__(self) -> int:
        return int(self.valid.size)

    def reason_text(self, i: int) -> str:
        return REASONS[int(self.reason[i])]


# --------------------------------------------------------------------------
# input contract (rules of data.make_problem, per case)

def _as_array(name: str, value) -> np.ndarray:
    arr = np.asarray(value)
    if arr.dtype == bool or arr.dtype.kind not in "iuf":
        try:
            if arr.dtype == bool:
                raise TypeError
            arr = arr.astype(float)
        except (TypeError, ValueError):
            raise InputError(f"{name}={value!r} is not numeric; allowed: finite "
                             "real numbers (scalar or 1-D array)") from None
    if arr.ndim > 1:
        raise InputError(f"{name} has shape {arr.shape}; allowed: a scalar or a "
                         "1-D array")
    return arr.astype(float, copy=False)


def _first_bad(name: str, arr: np.ndarray, bad: np.ndarray, allowed: str) -> str | None:
    if not bad.any():
        return None
    i = int(np.argmax(bad))
    return (f"{name}[{i}]={float(arr[i])!r} is out of range (first of "
            f"{int(bad.sum())} bad cases); allowed: {allowed}")


def _validate(rho, lo_deg, hi_deg, n):
    problems = []
    arrs = {}
    for name, v in (("rho", rho), ("lo_deg", lo_deg), ("hi_deg", hi_deg)):
        try:
            arrs[name] = _as_array(name, v)
        except InputError as exc:
            problems.append(str(exc))
    try:
        n = check_int("n", n, 3, N_MAX)
    except InputError as exc:
        problems.append(str(exc))
    if problems:
        raise InputError("; ".join(problems))
    try:
        r, lo, hi = np.broadcast_arrays(arrs["rho"], arrs["lo_deg"], arrs["hi_deg"])
    except ValueError:
        raise InputError("rho, lo_deg, hi_deg have lengths "
                         f"{[a.size for a in arrs.values()]}; allowed: equal "
                         "lengths or scalars") from None
    r, lo, hi = (np.atleast_1d(a).astype(float) for a in (r, lo, hi))
    with np.errstate(invalid="ignore"):
        bad_r = ~np.isfinite(r) | (r <= 0) | (r > RHO_MAX)
        safe = np.where(bad_r, 1.0, r)
        top = np.where(bad_r, 90.0, np.degrees(np.arctan2(1.0, safe)))
        checks = [
            _first_bad("rho", r, bad_r, f"0 < rho <= {RHO_MAX:g}"),
            _first_bad("lo_deg", lo, ~np.isfinite(lo) | (lo <= -90) | (lo >= 0),
                       "(-90, 0) in degrees"),
            _first_bad("hi_deg", hi, ~np.isfinite(hi) | (hi <= 0) | (hi >= top),
                       "(0, acot(rho)) in degrees, where the inner wheel "
                       "reaches 90 deg"),
        ]
    problems = [c for c in checks if c]
    if problems:
        raise InputError("; ".join(problems))
    return r, lo, hi, n


# --------------------------------------------------------------------------
# the pipeline on one chunk

def _moments(rho, lo, hi, n) -> np.ndarray:
    """(10, c) moments, same convention as data.Problem.phi / data.moments."""
    k = kernels("numpy")
    p1 = np.radians(np.linspace(lo, hi, n, axis=1))
    p2 = np.asarray(k.phi2(p1, rho[:, None]), dtype=float)
    W = [np.broadcast_to(np.asarray(v, dtype=float), p1.shape) for v in k.data(p1, p2)]
    return np.array([np.einsum("ij,ij->i", W[i], W[j])
                     for i in range(4) for j in range(i, 4)])


def _solve_chunk(rho, lo, hi, n, n_eval) -> dict[str, np.ndarray]:
    k = kernels("numpy")
    c = rho.size
    M = _moments(rho, lo, hi, n)
    r = bcast(k.octic(list(M)), (c,))
    # the octic's formulas cancel (up to ~1e7 for small rho): evaluate them in
    # extended precision too; its roots are used, and a case whose extended
    # value is itself uncertain goes to exact isolation
    r_ext, ext_doubt = extended_octic(M, r)
    ys, n_real, doubt = real_roots(r_ext)
    doubt |= ext_doubt
    failed = np.zeros(c, dtype=bool)
    if doubt.any():
        ys = certified_roots(M, doubt, ys, n_real, failed)
    # flat (case, y) pairs, y ascending within a case (as synthesize loops)
    case, slot = np.nonzero(np.isfinite(ys))
    pc, px, py = x_candidates(case, ys[case, slot], M)
    order = np.argsort(pc, kind="stable")
    pc, px, py = pc[order], px[order], py[order]
    Mk = [m[pc] for m in M]
    px, py, _res = newton(px, py, Mk)
    keep = ~((np.abs(px) < 1e-12) & (np.abs(py) < 1e-12))
    pc, px, py = pc[keep], px[keep], py[keep]
    keep = dedupe(pc, px, py, c)
    pc, px, py = pc[keep], px[keep], py[keep]
    Mk = [m[pc] for m in M]
    z = np.broadcast_to(np.asarray(k.z(px, py, Mk), dtype=float), px.shape)
    kind, cond = classify(*bcast(k.hess(px, py, Mk), px.shape))
    touchy = np.bincount(pc, weights=~(cond >= KIND_DOUBT), minlength=c) > 0
    _k2, beta, a2, a3 = bcast(k.links(px, py), px.shape)
    n_crit = np.bincount(pc, minlength=c)
    n_min = np.bincount(pc, weights=kind == 0, minlength=c).astype(int)
    # a root count proven exactly must match the distinct y polished
    mismatch = np.zeros(c, dtype=bool)
    for i in np.flatnonzero(doubt & ~failed):
        mismatch[i] = n_real[i] != np.unique(np.round(py[pc == i], 9)).size
    # acceptable minima (synthesis._critical_point), tried in order of z
    cand = (kind == 0) & (np.abs(a3) >= COUPLER_MIN) & (np.abs(px) >= 1e-6) \
        & (np.abs(py) >= 1e-6)
    ci = np.flatnonzero(cand)
    ci = ci[np.lexsort((z[ci], pc[ci]))]
    chosen = np.full(c, -1)
    rms, mx = np.zeros(c), np.zeros(c)
    pending = ci
    while pending.size:
        first = np.ones(pending.size, dtype=bool)
        first[1:] = pc[pending[1:]] != pc[pending[:-1]]
        trial = pending[first]
        cs = pc[trial]
        ok, e_rms, e_max = structural_many(px[trial], py[trial], rho[cs], lo[cs],
                                           hi[cs], n_eval)
        chosen[cs[ok]] = trial[ok]
        rms[cs[ok]], mx[cs[ok]] = e_rms[ok], e_max[ok]
        rest = pending[~first]
        pending = rest[chosen[pc[rest]] < 0]
    reason = np.full(c, OK, dtype=np.int8)
    reason[chosen < 0] = NO_ACCEPTABLE_MINIMUM
    reason[n_min == 0] = NO_MINIMUM
    reason[mismatch] = ROOT_COUNT_MISMATCH
    reason[failed] = CERTIFY_FAILED
    sel = np.where(chosen >= 0, chosen, 0)
    have = chosen >= 0

    def pick(v):
        return np.where(have, v[sel], 0.0) if v.size else np.zeros(c)

    return {"beta_deg": np.degrees(pick(beta)), "a2": pick(a2), "a3": pick(a3),
            "x": pick(px), "y": pick(py), "z": pick(z), "error_rms_deg": rms,
            "error_max_deg": mx, "n_real": n_real, "n_critical": n_crit,
            "n_minima": n_min, "certified": doubt, "ill_conditioned": touchy,
            "reason": reason}


_VALUES = ("beta_deg", "a2", "a3", "x", "y", "z", "error_rms_deg", "error_max_deg")


def synthesize_batch(rho, lo_deg, hi_deg, n: int = 40, *, chunk: int = CHUNK,
                     n_eval: int = N_EVAL, workers: int | None = 1) -> BatchResult:
    """The global assemblable optimum of z (eq. 10a) for every case.

    Parameters
    ----------
    rho : b/a per case (eq. 3b), 0 < rho <= 10; 1-D array or scalar.
    lo_deg, hi_deg : phi1 range per case in degrees, -90 < lo < 0 < hi <
        acot(rho); 1-D arrays or scalars (broadcast to a common length).
    n : data points per case (>= 3), uniform in phi1, ends included.
    chunk : cases per chunk (memory bound); n_eval : structural-error grid
        (default that of synthesize); workers : threads over chunks
        (None = os.cpu_count()).

    Returns
    -------
    BatchResult; case i equals ``synthesize(rho[i], (lo[i], hi[i]), n,
    digits=None).critical_points[global_minimum]`` where valid.
    """
    rho, lo, hi, n = _validate(rho, lo_deg, hi_deg, n)
    chunk = check_int("chunk", chunk, 1)
    n_eval = check_int("n_eval", n_eval, 2, N_MAX)
    workers = (os.cpu_count() or 1) if workers is None else check_int("workers",
                                                                      workers, 1)
    N = rho.size
    chunk = max(1, min(chunk, (CHUNK * 1000) // n))  # bound the (chunk, n) arrays
    bounds = [(s, min(N, s + chunk)) for s in range(0, N, chunk)]

    def run(b):
        s, e = b
        return _solve_chunk(rho[s:e], lo[s:e], hi[s:e], n, n_eval)

    if workers > 1 and len(bounds) > 1:
        with ThreadPoolExecutor(max_workers=workers) as pool:
            parts = list(pool.map(run, bounds))
    else:
        parts = [run(b) for b in bounds]
    keys = ("n_real", "n_critical", "n_minima", "certified", "ill_conditioned",
            "reason", *_VALUES)
    cat = {k: (np.concatenate([p[k] for p in parts]) if parts
               else np.zeros(0, dtype=np.int8 if k == "reason" else float))
           for k in keys}
    finite = np.all([np.isfinite(cat[k]) for k in _VALUES], axis=0)
    cat["reason"][(cat["reason"] == OK) & ~finite] = NON_FINITE
    valid = cat["reason"] == OK
    vals = {k: np.ma.MaskedArray(np.where(valid, cat[k], 0.0), mask=~valid)
            for k in _VALUES}
    return BatchResult(rho=rho, lo_deg=lo, hi_deg=hi, n=n, valid=valid,
                       reason=cat["reason"], n_real=cat["n_real"].astype(int),
                       n_critical=cat["n_critical"].astype(int),
                       n_minima=cat["n_minima"].astype(int),
                       certified=cat["certified"].astype(bool),
                       ill_conditioned=cat["ill_conditioned"].astype(bool), **vals)

