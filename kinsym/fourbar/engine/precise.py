"""The high-precision route, one case at ``digits`` from the decimal data:
data and moments as Arb balls (FLINT, under ``certify.flint_prec``), the
count proven for every octic within the moments' balls by inclusion discs
(raising the data's precision until it holds, or refusing at a cap), x,
Newton and z in Arb midpoint arithmetic, the kernels in a local mpmath
context. The rules it shares with the float64 route (x kept, points merged,
distinct y, kind) are the stage modules' own."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from kinsym.errors import NumericalError
from kinsym.fourbar import certify
from kinsym.fourbar.certify import Certificate
from kinsym.fourbar.engine.kind import classify
from kinsym.fourbar.engine.polish import is_origin, new_y, same_point, same_tol
from kinsym.fourbar.engine.results import Points
from kinsym.fourbar.engine.xcubic import x_kept
from kinsym.fourbar.kernels import kernels, mp_context

__all__ = ["Precise", "solve_mp", "guard_digits", "proof_digits_cap",
           "PROOF_DIGITS_MAX", "PROOF_BUDGET"]

PROOF_DIGITS_MAX = 3000  # the data's digits for a proof rise at most to this ...
PROOF_BUDGET = 8_000_000  # ... while n * digits stays within this


class Precise(NamedTuple):
    """One case solved at high precision."""

    points: Points  # its critical points (case 0), sorted by z
    certificate: Certificate
    octic: list  # r8..r0 as floats (the balls' midpoint octic)
    moments: list  # (10) as floats
    digits: int  # working digits finally used
    notes: list
    n_distinct: int  # distinct polished y at the case's precision


def guard_digits(rho: float) -> int:
    """Extra digits for phi1 - phi2, which shrinks like rho (tiny rho)."""
    return 10 + max(0, math.ceil(-math.log10(rho)))


def _to_mpf_any(v):
    """A float seed's real value as float or mpf (numpy scalars to float)."""
    return float(v) if isinstance(v, np.floating | int) else v


def _to_mpf(ctx, a):
    m, e = a.mid().man_exp()
    return ctx.mpf((int(m), int(e)))


def _data_moments_hp(ctx, rho, lo, hi, n) -> tuple[list, list, list]:
    """A..D (4 lists of n) and the ten moments at the context's precision,
    from the decimals, in Arb ball arithmetic (FLINT precision set by
    certify.flint_prec). Per point one cos/sin of phi1/2; phi2 of (3a) is
    atan2(v, u), with u > 0 on the validated range (|phi2| < 90 deg), so its
    half-angle cos and sin are algebraic in (u, v); the data kernel is eq.
    (9b) in half angles. The moments are summed in a fixed order; the working
    precision rises until every moment's ball radius is within 2^-prec of the
    sum of its |terms|, so the midpoints are as accurate as the context's own
    arithmetic would make them. Returns (A..D as Arb balls, mpf moments, the
    moments' Arb balls)."""
    import flint

    k = kernels("mpctx")
    A = flint.arb
    extra = 32
    for _ in range(6):
        with certify.flint_prec(ctx.prec + extra):
            bits = ctx.prec + extra
            lo_, hi_, r = A(repr(lo)), A(repr(hi)), A(repr(rho))
            step = (hi_ - lo_) / (n - 1)
            to_half = A.pi() / 360
            rows = []
            for i in range(n):
                s1, c1 = ((lo_ + i * step) * to_half).sin_cos()
                v, u = k.phi2_dir(c1 * c1 - s1 * s1, 2 * s1 * c1, r)
                if u > 0:
                    h = (u * u + v * v).sqrt()
                    c2 = ((1 + u / h) / 2).sqrt()
                    s2 = v / (2 * h * c2)
                else:  # outside the validated range: the angle itself
                    s2, c2 = (A.atan2(v, u) / 2).sin_cos()
                rows.append(k.data_half(c1, s1, c2, s2))
            W = list(zip(*rows, strict=True))
            M, size = [], []
            for a in range(4):
                for b in range(a, 4):
                    acc, mag = A(0), A(0)
                    for p, q in zip(W[a], W[b], strict=True):
                        t = p * q
                        acc += t
                        mag += abs(t)
                    M.append(acc)
                    size.append(mag.mid())
            tol = A(2) ** (-ctx.prec)
            if all(m.rad() <= tol * z for m, z in zip(M, size, strict=True)):
                break
        extra *= 2
    else:
        raise NumericalError(
            f"the moments of rho={rho!r}, phi1 in [{lo!r}, {hi!r}] deg, "
            f"n={n} do not reach {ctx.dps} digits at {bits} bits")
    return W, [_to_mpf(ctx, m) for m in M], M


def _z_hp(ctx, W, c) -> object:
    """z = 1/2 sum_i f_i^2 (eq. 10a) from the data W (Arb balls of A..D) with
    f_i = sum_J c_J J_i (eq. 9), c the mpf coefficients at the point: Arb,
    a fixed order, 32 guard bits (FLINT precision under the lock)."""
    import flint

    with certify.flint_prec(ctx.prec + 32):
        cA, cB, cC, cD = (flint.arb(certify.to_fmpq(v)) for v in c)
        acc = flint.arb(0)
        for a, b, cc, d in zip(*W, strict=True):
            f = cA * a + cB * b + cC * cc + cD * d
            acc += f * f
    return _to_mpf(ctx, acc) / 2


def _newton_real(prec: int, p: list, seeds: list[float]) -> list:
    """Newton on the polynomial p (mpf, highest first) from each float seed, in
    Arb midpoint arithmetic at ``prec`` bits (FLINT precision under the lock):
    the converged roots (step <= 2^(8 - prec) (1 + |x|)) as exact balls."""
    import flint

    A = flint.arb
    out = []
    with certify.flint_prec(prec):
        P = [A(certify.to_fmpq(t)) for t in p]
        tol = A(2) ** (8 - prec)
        for seed in seeds:
            xv = A(certify.to_fmpq(seed if isinstance(seed, float) else
                                   _to_mpf_any(seed)))
            for _ in range(200):
                v, dv = P[0], A(0)
                for t in P[1:]:
                    dv = dv * xv + v
                    v = v * xv + t
                dv = dv.mid()
                if dv == 0:
                    break
                step = (v.mid() / dv).mid()
                xv = (xv - step).mid()
                if abs(step) <= tol * (1 + abs(xv)):
                    out.append(xv)
                    break
    return out


def _polygon_seeds(ctx, p) -> list:
    """Seeds +-r for the real roots of p (mpf, highest first, p[0] != 0) whose
    coefficients span more than float64's range: the magnitudes r of its
    roots from the slopes of the Newton polygon of log|p_k| (each within a
    small factor of a root's magnitude for well-separated scales)."""
    d = len(p) - 1
    pts = [(d - i, ctx.log(abs(c))) for i, c in enumerate(p) if c != 0][::-1]
    hull: list = []
    for pt in pts:  # upper convex hull, by increasing power
        while len(hull) >= 2 and ((hull[-1][0] - hull[-2][0]) * (pt[1] - hull[-2][1])
                                  - (hull[-1][1] - hull[-2][1])
                                  * (pt[0] - hull[-2][0])) >= 0:
            hull.pop()
        hull.append(pt)
    seeds = [ctx.mpf(0)] if p[-1] == 0 else []
    for (i, li), (j, lj) in zip(hull, hull[1:], strict=False):
        r = ctx.exp((li - lj) / (j - i))
        seeds += [r, -r]
    return seeds


def _x_mp(ctx, y, M) -> list:
    """Real roots x of the cubic (12) at y where (13) nearly vanishes: float
    seeds refined by Newton on (12) at the context's precision (in Arb)."""
    c = kernels("mpctx").cubics(y, M)
    p, q = c[:4], c[4:]
    while p and p[0] == 0:
        p = p[1:]
    if len(p) < 2:
        return []
    big = max(abs(t) for t in p)
    fp = [float(t / big) for t in p]
    if abs(fp[0]) >= 1e-200 and all(t == 0 or abs(t) >= 1e-300 for t in fp):
        roots = np.roots(fp)
        roots = [z0.real for z0 in roots
                 if abs(z0.imag) <= 1e-3 * (1 + abs(z0))]  # else a complex pair
    else:  # coefficients far beyond float64's range (a tiny phi1 range)
        roots = _polygon_seeds(ctx, p)
    seeds = list(roots)
    xs = [_to_mpf(ctx, v) for v in _newton_real(ctx.prec, p, seeds)]
    rel = []
    for xv in xs:
        qv = abs(ctx.polyval(q, xv))
        qs = ctx.polyval([abs(t) for t in q], abs(xv))
        rel.append(qv / qs if qs > 0 else qv)
    if not rel:
        return []
    best = min(rel)
    return [xv for xv, rv in zip(xs, rel, strict=True) if x_kept(rv, best)]


def _newton_mp(ctx, x, y, M, digits: int, iters: int = 60):
    """Newton on (11a)-(11b) from (x, y) to ``digits`` digits, in Arb
    midpoint arithmetic at the context's precision (FLINT precision under the
    lock). Returns mpf (x, y, residual max |grad z|) and whether it converged."""
    import flint

    k = kernels("mpctx")
    A = flint.arb
    ok = False
    with certify.flint_prec(ctx.prec):
        X, Y = A(certify.to_fmpq(x)), A(certify.to_fmpq(y))
        Ma = [A(certify.to_fmpq(m)) for m in M]
        tol = (A(10) ** (-digits)).mid()
        for _ in range(iters):
            gx, gy = (v.mid() for v in k.grad(X, Y, Ma))
            hxx, hxy, hyy = (v.mid() for v in k.hess(X, Y, Ma))
            det = (hxx * hyy - hxy * hxy).mid()
            if det == 0:
                break
            dx = ((-gx * hyy + gy * hxy) / det).mid()
            dy = ((gx * hxy - gy * hxx) / det).mid()
            X, Y = (X + dx).mid(), (Y + dy).mid()
            if abs(dx) <= tol * (1 + abs(X)) and abs(dy) <= tol * (1 + abs(Y)):
                ok = True
                break
        gx, gy = (v.mid() for v in k.grad(X, Y, Ma))
        res = max(abs(gx), abs(gy))
    return _to_mpf(ctx, X), _to_mpf(ctx, Y), _to_mpf(ctx, res), ok


def proof_digits_cap(work: int, n: int) -> int:
    """Digits up to which the data's precision rises until the count is
    proven: four times the working digits, or more while n * digits stays
    within the high-precision budget (about a minute on 2 cores)."""
    return max(4 * work, min(PROOF_DIGITS_MAX, PROOF_BUDGET // n))


def _proven_data(ctx, rho, lo, hi, n):
    """Data, moments and the proof of the octic's real-root count for every
    moment vector within the moments' balls: the data's precision (the local
    context's, raised in place) doubles until the proof holds, up to
    :func:`proof_digits_cap`, then refuses. Returns (W, M, (roots, radii,
    r0 == 0, octic floats), notes)."""
    dps, notes = ctx.dps, []
    cap = proof_digits_cap(dps, n)
    while True:
        ctx.dps = dps
        W, M, balls = _data_moments_hp(ctx, rho, lo, hi, n)
        got = certify.isolate_balls(balls, int(3.4 * dps) + 64)
        if got is not None:
            return W, M, got, notes
        if dps >= cap:
            raise NumericalError(
                f"the octic's real-root count is not decided by the data of "
                f"rho={rho!r}, phi1 in [{lo!r}, {hi!r}] deg, n={n} even at "
                f"{dps} digits: within the moments' rounding its roots meet or "
                "its degree drops (a double root at a fold, or a range too "
                "narrow to resolve); allowed: data away from the fold, or a "
                "wider phi1 range")
        nxt = min(2 * dps, cap)
        notes.append(f"the moments' balls at {dps} digits left the octic's "
                     f"real-root count undecided; the data reran at {nxt} digits")
        dps = nxt


class _Row(NamedTuple):
    """One polished point of the Arb route (floats, and decimal strings)."""

    x: float
    y: float
    residual: float
    z: float
    ev_lo: float
    ev_hi: float
    ill: bool
    x_hp: str
    y_hp: str


class _Once(NamedTuple):
    rows: list  # of _Row
    certificate: Certificate
    octic: list
    moments: list
    ok: bool
    n_distinct: int
    notes: list


def _solve_mp_once(rho, lo, hi, n, digits, work) -> _Once:
    k = kernels("mpctx")
    with mp_context(work + 10) as ctx:
        W, M, (roots, radii, r0z, octic), notes = _proven_data(ctx, rho, lo, hi, n)
        cert = certify.certify_balls(roots, radii, r0z, M)
        real = sorted((_to_mpf(ctx, t.real) for t, _m in roots
                       if t.imag == 0))
        tol = same_tol(real)
        pts, all_ok = [], True
        for yv in real:
            for xv in _x_mp(ctx, yv, M):
                x, y, res, ok = _newton_mp(ctx, xv, yv, M, work)
                all_ok &= ok
                if not is_origin(x, y):
                    pts.append((x, y, res, ok))
        if not all(ctx.isfinite(p[0]) and ctx.isfinite(p[1])
                   and abs(p[0]) < 1e308 and abs(p[1]) < 1e308 for p in pts):
            raise NumericalError(
                f"a critical point lies beyond the float64 range (|x| or |y| > "
                f"1.8e308) for rho={rho:g}: the wheels turn alike and the linkage "
                "degenerates; allowed: a larger rho")
        kept = []
        for p in pts:  # in the order of the roots y
            if not any(same_point(p[0], p[1], q[0], q[1], tol) for q in kept):
                kept.append(p)
        ys = sorted(p[1] for p in kept)
        distinct = sum(1 for i, v in enumerate(ys)
                       if i == 0 or new_y(v, ys[i - 1], tol))
        out = []
        for x, y, res, ok in kept:
            hxx, hxy, hyy = k.hess(x, y, M)
            mid = (hxx + hyy) / 2
            rad = ctx.sqrt(((hxx - hyy) / 2) ** 2 + hxy ** 2)
            z = _z_hp(ctx, W, k.fc(x, y))
            out.append(_Row(x=x, y=y, residual=float(res), z=float(z),
                            ev_lo=float(mid - rad), ev_hi=float(mid + rad),
                            ill=not ok, x_hp=ctx.nstr(x, digits),
                            y_hp=ctx.nstr(y, digits)))
        moms = [float(v) for v in M]
        return _Once(out, cert, octic, moms, all_ok and distinct == cert.n_real,
                     distinct, notes)


def _points(rows: list[_Row]) -> Points:
    def col(name, dtype=float):
        return np.array([getattr(r, name) for r in rows], dtype=dtype)

    lo, hi = col("ev_lo"), col("ev_hi")
    kind, _ = classify(lo, hi)
    return Points(case=np.zeros(len(rows), dtype=int), x=col("x"), y=col("y"),
                  residual=col("residual"), z=col("z"), kind=kind.astype(int),
                  ev_lo=lo, ev_hi=hi, ill=col("ill", bool),
                  x_hp=[r.x_hp for r in rows], y_hp=[r.y_hp for r in rows])


def solve_mp(rho: float, lo: float, hi: float, n: int, digits: int) -> Precise:
    """One case at ``digits`` from the decimal data; precision doubles (up to
    twice) where Newton does not converge."""
    guard = guard_digits(rho)
    notes = []
    for attempt in range(3):
        # a retry recomputes the data from the new working digits, so that
        # the proof's own precision rises with them
        once = _solve_mp_once(rho, lo, hi, n, digits, digits + guard)
        notes += [t for t in once.notes if t not in notes]
        if once.ok:
            break
        if attempt < 2:
            notes.append(f"Newton did not converge at {digits} digits; precision "
                         f"raised to {2 * digits}")
            digits *= 2
    else:
        notes.append(f"some points remain ill-conditioned at {digits} digits "
                     "(flag 'ill_conditioned')")
    return Precise(_points(once.rows), once.certificate, once.octic, once.moments,
                   digits, notes, once.n_distinct)
