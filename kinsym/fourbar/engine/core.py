"""``solve``: the stages in the paper's order for a batch of cases, the
undecided ones rerun on the Arb route, ending with link lengths and
structural errors."""

from __future__ import annotations

from dataclasses import replace
from typing import Literal, NamedTuple

import numpy as np

from kinsym.errors import NumericalError
from kinsym.fourbar import certify
from kinsym.fourbar.engine import data as data_stage
from kinsym.fourbar.engine import octic as octic_stage
from kinsym.fourbar.engine import polish as polish_stage
from kinsym.fourbar.engine.data import float_data
from kinsym.fourbar.engine.kind import (
    KIND_DOUBT,
    POINT_TOL,
    float_kinds,
    forward_error,
    relative_residual,
)
from kinsym.fourbar.engine.links import point_links
from kinsym.fourbar.engine.moments import design_error, float_moments
from kinsym.fourbar.engine.octic import Octic, float_octic
from kinsym.fourbar.engine.polish import distinct_y, polish
from kinsym.fourbar.engine.precise import solve_mp
from kinsym.fourbar.engine.results import Points, Solution
from kinsym.fourbar.engine.roots import Roots, disc_certificate, float_roots
from kinsym.fourbar.engine.structural import N_EVAL, structural_all, structural_optimum
from kinsym.fourbar.engine.xcubic import x_candidates
from kinsym.fourbar.structural import compiled

__all__ = ["solve", "ESCALATION", "ESCALATION_DIGITS", "DISCS", "RESIDUAL",
           "COUNT", "KIND", "CONDITION", "FLOAT_REL_TOL", "points_of_moments"]

ESCALATION_DIGITS = 30
FLOAT_REL_TOL = 1e-8  # float64 points above this relative residual: escalate

# why a case left float64 (bit flags)
DISCS, RESIDUAL, COUNT, KIND, CONDITION = 1, 2, 4, 8, 16
ESCALATION = {
    DISCS: "the octic's inclusion discs overlap within the data's rounding (a "
    "near-double root, a near-singular data set or a tiny rho)",
    RESIDUAL: f"a float64 point kept a relative residual above {FLOAT_REL_TOL:g}",
    COUNT: "float64 polished fewer distinct points than the proven real roots",
    KIND: f"a Hessian eigenvalue below {KIND_DOUBT:g} of the size of its terms "
    "left the kind in doubt",
    CONDITION: "a float64 point's forward error estimate (the gradient's noise "
    "from the moments' rounding over the Hessian's smaller eigenvalue) exceeded "
    f"{POINT_TOL:g} of its size",
}


# the compiled kernel is these reference functions' arithmetic: where one of
# them has been replaced (an instrumented run), the numpy stages run instead
_REFERENCE = {(certify, "disc_roots"): certify.disc_roots,
              (certify, "octic_with_bound"): certify.octic_with_bound,
              (octic_stage, "data_term"): octic_stage.data_term,
              (data_stage, "data_errors"): data_stage.data_errors,
              (polish_stage, "newton"): polish_stage.newton}


def _reference_intact() -> bool:
    return all(getattr(m, name) is f for (m, name), f in _REFERENCE.items())


class _Float(NamedTuple):
    points: Points
    n_real: np.ndarray
    escalated: np.ndarray
    octic: np.ndarray  # (9, c)
    moments: np.ndarray  # (10, c)
    disc_y: np.ndarray
    disc_radius: np.ndarray
    n_complex: np.ndarray
    n_distinct: np.ndarray
    octic_err: np.ndarray  # (9, c) >= |octic - that of the exact data|


def _solve_float(rho, lo, hi, n: int) -> _Float:
    """The float64 stages: data -> moments -> octic -> roots -> x -> polish
    -> kind and z, and why a case cannot be decided here (ESCALATION): the
    compiled kernel (``kinsym.fourbar._cengine``, generated from the
    derivation) where it is built, else the numpy reference stages."""
    mod = compiled("_cengine")
    if mod is None or not _reference_intact():
        return _solve_float_numpy(rho, lo, hi, n)
    return _solve_float_compiled(mod, rho, lo, hi, n)


def _solve_float_compiled(mod, rho, lo, hi, n: int) -> _Float:
    """:func:`_solve_float_numpy`'s stages, the same arithmetic per case in
    C (data, moments, the octic and its bound; then x, Newton, kind, z),
    the roots' proof between them by the same discs and tiers
    (:func:`float_roots`)."""
    c = rho.size
    M, Mlo, sig, box = (np.empty((c, 10)) for _ in range(4))
    r, err, shift = (np.empty((c, 9)) for _ in range(3))
    W = np.empty((c, 4, n))
    ys, rad, cnt = np.empty((c, 8)), np.empty((c, 8)), np.empty((c, 3))
    rho, lo, hi = (np.ascontiguousarray(v, dtype=float) for v in (rho, lo, hi))
    mod.front(c, n, rho, lo, hi, M, Mlo, sig, box, r, err, shift, W, ys, rad, cnt)
    roots = Roots(ys, rad, cnt[:, 0].astype(int), cnt[:, 1].astype(int),
                  cnt[:, 2] != 0)
    todo = np.flatnonzero(~roots.proven)
    if todo.size:  # the discs around other centres, then the tiers
        sub = float_roots(Octic(r.T[:, todo], err.T[:, todo], shift.T[:, todo]),
                          M.T[:, todo])
        for dst, src in zip(roots, sub, strict=True):
            dst[todo] = src
    pts = np.empty((24 * c, 9))
    per = np.empty((c, 2))
    k = mod.back(c, n, FLOAT_REL_TOL, POINT_TOL, M, box,
                 np.ascontiguousarray(roots.y, dtype=float),
                 roots.n_real.astype(float), roots.proven.astype(float), W, pts, per)
    pts = pts[:k]
    proven = roots.proven
    esc = np.where(proven, 0, DISCS) | per[:, 1].astype(int)
    points = Points(case=pts[:, 0].astype(int), x=pts[:, 1].copy(),
                    y=pts[:, 2].copy(), residual=pts[:, 3].copy(), z=pts[:, 4].copy(),
                    kind=pts[:, 5].astype(int), ev_lo=pts[:, 6].copy(),
                    ev_hi=pts[:, 7].copy(), ill=np.zeros(k, bool))
    return _Float(points, roots.n_real, esc, r.T, M.T, roots.y, roots.radius,
                  roots.n_complex, per[:, 0].astype(int), err.T)


def _solve_float_numpy(rho, lo, hi, n: int) -> _Float:
    """The numpy reference stages (KINSYM_NO_COMPILED=1, or no extension)."""
    c = rho.size
    data = float_data(rho, lo, hi, n)
    mom = float_moments(data)
    M = mom.M
    octic = float_octic(mom, data)
    roots = float_roots(octic, M)
    case, slot = np.nonzero(np.isfinite(roots.y))
    pol = polish(x_candidates(case, roots.y[case, slot], M), M, roots.y)
    pc, px, py, res = pol.case, pol.x, pol.y, pol.residual
    Mk = M[:, pc]
    kinds = float_kinds(px, py, Mk)
    z = design_error(data.W[:, pc], px, py)
    proven = roots.proven
    esc = np.where(proven, 0, DISCS)
    bad = ~(relative_residual(px, py, res, Mk) <= FLOAT_REL_TOL)
    esc |= np.where(np.bincount(pc, weights=bad, minlength=c) > 0, RESIDUAL, 0)
    n_dist = distinct_y(pc, py, c, pol.tol)
    esc |= np.where(proven & (n_dist != roots.n_real), COUNT, 0)
    esc |= np.where(np.bincount(pc, weights=kinds.doubt, minlength=c) > 0, KIND, 0)
    loose = ~(forward_error(px, py, Mk, kinds.ev_lo, kinds.ev_hi) <= POINT_TOL)
    esc |= np.where(np.bincount(pc, weights=loose, minlength=c) > 0, CONDITION, 0)
    pts = Points(case=pc, x=px, y=py, residual=res, z=z, kind=kinds.kind,
                 ev_lo=kinds.ev_lo, ev_hi=kinds.ev_hi, ill=np.zeros(pc.size, bool))
    return _Float(pts, roots.n_real, esc, octic.r, M, roots.y, roots.radius,
                  roots.n_complex, n_dist, octic.err)


def solve(rho, lo, hi, n: int, digits: int | None = None, *,
          structural: Literal["all", "optimum"] = "all",
          n_eval: int = N_EVAL, certificates: bool = False) -> Solution:
    """Every real critical point of z for each case (arrays rho, lo, hi in
    degrees; validated by the caller), with its linkage (17)-(18) and
    structural error on ``n_eval`` points: of every point (``"all"``) or of
    the usable minima only until each case's optimum (``"optimum"``).
    ``digits=None``: float64, with each undecided case rerun at
    ESCALATION_DIGITS on the Arb route; else every case there at ``digits``.
    ``certificates``: also build the proof of every float case that did not
    fail (the Arb route's are always kept)."""
    rho, lo, hi = (np.asarray(v, dtype=float).reshape(-1) for v in (rho, lo, hi))
    c = rho.size
    route = np.zeros(c, dtype=np.int8)
    used = np.zeros(c, dtype=int)
    dy, drad = np.full((c, 8), np.inf), np.full((c, 8), np.inf)
    n_real, n_cx = np.zeros(c, dtype=int), np.zeros(c, dtype=int)
    n_dist, esc = np.zeros(c, dtype=int), np.zeros(c, dtype=int)
    octic, moms = np.zeros((c, 9)), np.zeros((c, 10))
    octic_err = np.full((c, 9), np.inf)
    parts = []
    if digits is None:
        f = _solve_float(rho, lo, hi, n)
        n_real, esc, n_dist, n_cx = f.n_real, f.escalated, f.n_distinct, f.n_complex
        octic_err = f.octic_err.T
        octic, moms, dy, drad = f.octic.T.copy(), f.moments.T.copy(), f.disc_y, \
            f.disc_radius
        todo = np.flatnonzero(esc)
        target = ESCALATION_DIGITS
        parts.append(f.points.select(~np.isin(f.points.case, todo))
                     if todo.size else f.points)
    else:
        todo = np.arange(c)
        target = digits
    certs, notes = {}, {}
    failed = np.zeros(c, dtype=bool)
    undecided = np.zeros(c, dtype=bool)
    for i in todo:
        route[i] = 1
        try:
            hp = solve_mp(float(rho[i]), float(lo[i]), float(hi[i]), n, target)
        except NumericalError as exc:
            failed[i], n_real[i], n_dist[i] = True, 0, 0
            undecided[i] = "vanishes identically" not in str(exc)
            notes[int(i)] = [str(exc)]
            continue
        cert = hp.certificate
        n_dist[i] = hp.n_distinct
        parts.append(replace(hp.points, case=np.full(hp.points.x.size, int(i))))
        n_real[i], n_cx[i], used[i] = cert.n_real, cert.n_complex, hp.digits
        octic[i], moms[i], certs[int(i)] = hp.octic, hp.moments, cert
        nt = hp.notes
        why = [t for b, t in ESCALATION.items() if esc[i] & b]
        if why:
            nt = [f"float64 could not decide this case ({'; '.join(why)}); the "
                  f"whole pipeline reran from the data at {hp.digits} digits, "
                  "which decides the result", *nt]
        if nt:
            notes[int(i)] = nt
    dy[todo], drad[todo] = np.inf, np.inf
    if certificates:
        for i in np.flatnonzero(~failed & (route == 0)):
            certs[int(i)] = disc_certificate(dy[i], drad[i], int(n_cx[i]), moms[i],
                                             octic[i, 8], octic_err[i, 8])
    pts = Points.cat(parts)
    lk = point_links(pts.x, pts.y)
    tail = structural_all if structural == "all" else structural_optimum
    se = tail(pts.case, pts.x, pts.y, pts.kind, lk.shape_ok, rho, lo, hi, c, n_eval)
    return Solution(points=pts, links=lk, structural=se, n_real=n_real, route=route,
                    digits=used, escalated=esc, octic=octic, moments=moms,
                    failed=failed, disc_y=dy, disc_radius=drad, n_complex=n_cx,
                    n_distinct=n_dist, undecided=undecided,
                    certificates=certs, notes=notes)


def points_of_moments(M) -> list[tuple[float, float, float]]:
    """(x, y, residual) of every real critical point for given moments (10,)
    by the float64 stages; the y are proven by discs or, failing them, by
    exact isolation of these moments."""
    M = np.asarray(M, dtype=float).reshape(10, 1)
    r, err, _ = certify.octic_with_bound(M)
    ys, _rad, n_real, _nc, proven = certify.disc_roots(r, err)
    y = ys[0, :n_real[0]]
    if not proven[0]:
        cert = certify.certify_octic(M[:, 0].tolist())
        y = np.array([0.5 * (a + b) for a, b, _ in cert.intervals])
    pol = polish(x_candidates(np.zeros(y.size, dtype=int), y, M), M, y[None, :])
    return [(float(a), float(b), float(c)) for a, b, c in
            zip(pol.x, pol.y, pol.residual, strict=True)]
