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
import threading
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from kinsym.errors import InputError, NumericalError, check_int
from kinsym.fourbar import polish
from kinsym.fourbar.certify import certify_octic
from kinsym.fourbar.data import N_MAX, RHO_MAX
from kinsym.fourbar.kernels import kernels
from kinsym.fourbar.roots import CLUSTER_TOL, DOUBT_TOL, REAL_TOL
from kinsym.fourbar.structural import N_EVAL
from kinsym.fourbar.synthesis import COUPLER_MIN, SAME_POINT

__all__ = ["BatchResult", "synthesize_batch", "REASONS", "CHUNK", "KINDS",
           "KIND_DOUBT"]

CHUNK = 4096  # cases per chunk: ~40 MB per (chunk x N_EVAL) float array
_GRID_BUDGET = 1024 * N_EVAL  # elements per structural-error sub-chunk
_NEWTON_ITERS = 30  # as polish.newton_float; converged points stop early
_FLINT_LOCK = threading.Lock()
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
KINDS = ("minimum", "saddle", "maximum", "degenerate")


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


def _bcast(vals, shape) -> np.ndarray:
    return np.array([np.broadcast_to(np.asarray(v, dtype=float), shape) for v in vals])


def _real_roots(r: np.ndarray):
    """Float real roots (c, 8) sorted, +inf padded; count; doubt mask.

    The decision is roots.real_roots_float's, case by case.
    """
    c = r.shape[1]
    scale = np.max(np.abs(r), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        rn = r / scale
    doubt = ~np.isfinite(scale) | (scale == 0)
    doubt |= ~(np.abs(rn[0]) >= 1e-10)  # leading coefficient tiny (or NaN)
    doubt |= r[-1] == 0  # np.roots would split off an exact zero root
    ok = ~doubt
    ys = np.full((c, 8), np.inf)
    if ok.any():
        comp = np.zeros((int(ok.sum()), 8, 8))
        comp[:, 0, :] = -(rn[1:, ok] / rn[0, ok]).T
        comp[:, np.arange(1, 8), np.arange(7)] = 1.0
        roots = np.linalg.eigvals(comp)
        im = np.abs(roots.imag) / np.maximum(1.0, np.abs(roots))
        in_band = np.any((im > REAL_TOL) & (im < DOUBT_TOL), axis=1)
        real = np.sort(np.where(im <= REAL_TOL, roots.real, np.inf), axis=1)
        with np.errstate(invalid="ignore"):
            gap = np.diff(real, axis=1)
            tol = CLUSTER_TOL * np.maximum(1, np.abs(real[:, 1:]))
            close = np.isfinite(gap) & (gap < tol)
        sub_doubt = in_band | close.any(axis=1)
        doubt[np.flatnonzero(ok)[sub_doubt]] = True
        ys[ok] = real
    ys[doubt] = np.inf
    return ys, np.isfinite(ys).sum(axis=1), doubt


def _certified_roots(M: np.ndarray, doubt: np.ndarray, ys: np.ndarray,
                     n_real: np.ndarray, failed: np.ndarray) -> np.ndarray:
    """Exact isolation for the cases in doubt (midpoints, as roots._certified)."""
    for i in np.flatnonzero(doubt):
        try:
            with _FLINT_LOCK:
                cert = certify_octic([float(m) for m in M[:, i]])
        except NumericalError:
            failed[i] = True
            n_real[i] = 0
            continue
        mids = [0.5 * (lo + hi) for lo, hi, _ in cert.intervals]
        n_real[i] = cert.n_real
        if len(mids) > ys.shape[1]:
            ys = np.concatenate([ys, np.full((ys.shape[0], len(mids) - ys.shape[1]),
                                             np.inf)], axis=1)
        ys[i, :len(mids)] = mids
    return ys


def _horner(c: np.ndarray, t: np.ndarray) -> np.ndarray:
    out = np.zeros_like(t)
    for ck in c:
        out = out * t + ck[:, None]
    return out


def _x_candidates(case: np.ndarray, y: np.ndarray, M: np.ndarray):
    """polish.x_candidates for every (case, y): flat (case, x, y) candidates."""
    k = kernels("numpy")
    Mk = list(M[:, case])
    c = _bcast(k.cubics(y, Mk), y.shape)
    p, q = c[:4], c[4:]
    lead_ok = p[0] != 0
    xs = np.zeros((y.size, 3))
    keep = np.zeros((y.size, 3), dtype=bool)
    if lead_ok.any():
        sel = lead_ok
        comp = np.zeros((int(sel.sum()), 3, 3))
        comp[:, 0, :] = -(p[1:, sel] / p[0, sel]).T
        comp[:, 1, 0] = comp[:, 2, 1] = 1.0
        xr = np.linalg.eigvals(comp).real
        qv = np.abs(_horner(q[:, sel], xr))
        qs = _horner(np.abs(q[:, sel]), np.abs(xr))
        with np.errstate(invalid="ignore", divide="ignore"):
            rel = np.where(qs > 0, qv / qs, qv)
        best = rel.min(axis=1, keepdims=True)
        xs[sel] = xr
        keep[sel] = rel <= np.maximum(10 * best, 1e-8)
    out_case = [np.repeat(case, 3).reshape(-1, 3)[keep]]
    out_x, out_y = [xs[keep]], [np.repeat(y, 3).reshape(-1, 3)[keep]]
    for j in np.flatnonzero(~lead_ok):  # degenerate cubic: the scalar route
        cand = polish.x_candidates(float(y[j]), list(M[:, case[j]]))
        out_case.append(np.full(len(cand), case[j]))
        out_x.append(np.asarray(cand, dtype=float))
        out_y.append(np.full(len(cand), y[j]))
    return np.concatenate(out_case), np.concatenate(out_x), np.concatenate(out_y)


def _newton(x: np.ndarray, y: np.ndarray, Mk: list) -> tuple:
    """Newton on (11a)-(11b) (Jacobian = Hessian kernel) for every point.

    As polish.newton_float, but a point also stops once its step no longer
    halves: the normality conditions are cancellation-limited (the step
    stalls near 1e-12 relative after one or two steps), and further steps
    only move the point around in that noise.
    """
    k = kernels("numpy")
    x, y = x.copy(), y.copy()
    act = np.ones(x.size, dtype=bool)
    last = np.full(x.size, np.inf)
    for _ in range(_NEWTON_ITERS):
        idx = np.flatnonzero(act)
        if idx.size == 0:
            break
        Mi = [m[idx] for m in Mk]
        xi, yi = x[idx], y[idx]
        gx, gy = _bcast(k.grad(xi, yi, Mi), xi.shape)
        hxx, hxy, hyy = _bcast(k.hess(xi, yi, Mi), xi.shape)
        det = hxx * hyy - hxy * hxy
        sing = ~(det != 0) | ~np.isfinite(det)
        with np.errstate(invalid="ignore", divide="ignore"):
            dx = np.where(sing, 0.0, (-gx * hyy + gy * hxy) / det)
            dy = np.where(sing, 0.0, (gx * hxy - gy * hxx) / det)
        xi, yi = xi + dx, yi + dy
        x[idx], y[idx] = xi, yi
        size = np.maximum(np.abs(dx) / (1 + np.abs(xi)), np.abs(dy) / (1 + np.abs(yi)))
        done = sing | (size <= 4e-16) | ((size < 1e-9) & (size > 0.5 * last[idx]))
        last[idx] = size
        act[idx[done]] = False
    g = _bcast(k.grad(x, y, Mk), x.shape)
    return x, y, np.max(np.abs(g), axis=0)


def _dedupe(case: np.ndarray, x: np.ndarray, y: np.ndarray, c: int) -> np.ndarray:
    """synthesis._dedupe per case, in order: mask of the points kept."""
    L = case.size
    if L == 0:
        return np.zeros(0, dtype=bool)
    start = np.searchsorted(case, np.arange(c))
    rank = np.arange(L) - start[case]
    S = int(rank.max()) + 1
    X = np.full((c, S), np.nan)
    Y = np.full((c, S), np.nan)
    X[case, rank], Y[case, rank] = x, y
    kept = np.zeros((c, S), dtype=bool)
    filled = np.zeros((c, S), dtype=bool)
    filled[case, rank] = True
    for j in range(S):
        with np.errstate(invalid="ignore"):
            Xp, Yp = X[:, :j], Y[:, :j]
            near = ((np.abs(X[:, j:j + 1] - Xp) <= SAME_POINT * (1 + np.abs(Xp)))
                    & (np.abs(Y[:, j:j + 1] - Yp) <= SAME_POINT * (1 + np.abs(Yp))))
        kept[:, j] = filled[:, j] & ~np.any(near & kept[:, :j], axis=1)
    return kept[case, rank]


def _classify(hxx, hxy, hyy) -> tuple[np.ndarray, np.ndarray]:
    """synthesis._classify, vectorized: (kind index into KINDS, |l_min|/|l_max|)."""
    mid, rad = 0.5 * (hxx + hyy), np.hypot(0.5 * (hxx - hyy), hxy)
    lo, hi = mid - rad, mid + rad
    big = np.maximum(np.abs(lo), np.abs(hi))
    kind = np.where(lo > 0, 0, np.where(hi < 0, 2, 1))
    degenerate = (big == 0) | (np.minimum(np.abs(lo), np.abs(hi)) <= 1e-10 * big)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.minimum(np.abs(lo), np.abs(hi)) / big
    return np.where(degenerate, 3, kind), ratio


def _wrap(a):
    """(a + pi) mod 2 pi - pi, as structural._wrap (rint is 3x faster than %)."""
    return a - _TWO_PI * np.rint(a / _TWO_PI)


_TWO_PI = 2 * np.pi


def _structural(x, y, rho, lo, hi, n_eval):
    """structural.structural_error for many linkages: (assemblable, rms, max).

    Same grid, sign rule and margin test as structural.output_angle; the error
    is wrapped once (wrap(wrap(a) - b) = wrap(a - b)).
    """
    k = kernels("numpy")
    out_ok = np.zeros(x.size, dtype=bool)
    out_rms, out_max = np.zeros(x.size), np.zeros(x.size)
    step = max(1, _GRID_BUDGET // n_eval)
    for s in range(0, x.size, step):
        sl = slice(s, s + step)
        xs, ys = x[sl, None], y[sl, None]
        with np.errstate(invalid="ignore", divide="ignore"):
            P0, Q0, R0 = _bcast(k.pqr(0.0, xs, ys), xs.shape)
            c0 = np.arctan2(Q0, P0)
            h0 = np.arccos(np.clip(-R0 / np.hypot(P0, Q0), -1, 1))
            sign = np.where(np.abs(_wrap(c0 + h0)) <= np.abs(_wrap(c0 - h0)), 1.0, -1.0)
            phi1 = np.radians(np.linspace(lo[sl], hi[sl], n_eval, axis=1))
            P, Q, R = (np.broadcast_to(v, phi1.shape) for v in k.pqr(phi1, xs, ys))
            ratio = np.sqrt(P * P + Q * Q)
            np.divide(R, ratio, out=ratio)
            np.negative(ratio, out=ratio)
            ok = np.all(1.0 - ratio * ratio >= -1e-12, axis=1)  # False for NaN
            np.clip(ratio, -1, 1, out=ratio)
            err = np.arccos(ratio, out=ratio)
            err *= sign
            err += np.arctan2(Q, P)
            err -= np.asarray(k.phi2(phi1, rho[sl, None]), dtype=float)
            err = _wrap(err)
        err[~ok] = 0.0
        out_ok[sl] = ok
        out_rms[sl] = np.degrees(np.sqrt(np.mean(err * err, axis=1)))
        out_max[sl] = np.degrees(np.max(np.abs(err), axis=1))
    return out_ok, out_rms, out_max


def _solve_chunk(rho, lo, hi, n, n_eval) -> dict[str, np.ndarray]:
    k = kernels("numpy")
    c = rho.size
    M = _moments(rho, lo, hi, n)
    r = _bcast(k.octic(list(M)), (c,))
    ys, n_real, doubt = _real_roots(r)
    failed = np.zeros(c, dtype=bool)
    if doubt.any():
        ys = _certified_roots(M, doubt, ys, n_real, failed)
    # flat (case, y) pairs, y ascending within a case (as synthesize loops)
    case, slot = np.nonzero(np.isfinite(ys))
    pc, px, py = _x_candidates(case, ys[case, slot], M)
    order = np.argsort(pc, kind="stable")
    pc, px, py = pc[order], px[order], py[order]
    Mk = [m[pc] for m in M]
    px, py, _res = _newton(px, py, Mk)
    keep = ~((np.abs(px) < 1e-12) & (np.abs(py) < 1e-12))
    pc, px, py = pc[keep], px[keep], py[keep]
    keep = _dedupe(pc, px, py, c)
    pc, px, py = pc[keep], px[keep], py[keep]
    Mk = [m[pc] for m in M]
    z = np.broadcast_to(np.asarray(k.z(px, py, Mk), dtype=float), px.shape)
    kind, cond = _classify(*_bcast(k.hess(px, py, Mk), px.shape))
    touchy = np.bincount(pc, weights=~(cond >= KIND_DOUBT), minlength=c) > 0
    _k2, beta, a2, a3 = _bcast(k.links(px, py), px.shape)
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
        ok, e_rms, e_max = _structural(px[trial], py[trial], rho[cs], lo[cs], hi[cs],
                                       n_eval)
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

