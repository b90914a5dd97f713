"""Every real critical point of the normalised least-squares problem, proven.

The problem (gauge p = 1, arm a = lam (cos alpha, sin alpha); see
:mod:`kinsym.rack.derive`): minimise Phi = sum_j G_j^2 over (alpha, lam, h),
G_j the normalised design error at data pair j (left wheel delta_i, right
wheel delta_o = target(delta_i)).  Both trivial sets of the unnormalised
error (no arm; joint on the kingpin) are gone: G is a polynomial with no
zero set of its own there.  Phi(lam, alpha) = Phi(-lam, alpha + pi), so
alpha in [-pi/2, pi/2] holds every design once; it is searched as
w = tan(alpha / 2) in [-W, W] (W slightly above 1, the partners beyond
|w| = 1 folded back), with (cos, sin) = ((1 - w^2), 2 w) / (1 + w^2), so
that every enclosure is built from +, *, / alone.

Certification (:func:`critical_points`): float Newton from scrambled-Sobol
starts in the domain finds the candidates; each is proven by Krawczyk's
test (Krawczyk 1969; Moore, Kearfott & Cloud, *Introduction to Interval
Analysis*, 2009, Thm. 8.2) with the gradient at the box centre exact (a
rational, FLINT ``fmpq``: the data and the point are rationals) and the
Jacobian enclosed over the box in rigorous float interval arithmetic
(:mod:`kinsym.rack.interval`): exactly one critical point in its box.  Each
kind (min / saddle / max) is proven from the Hessian enclosed over the box
(Weyl's inequality).  Completeness is not proven (``complete`` is False,
``proof`` says why); the tests compare the real points with PHCpack's.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from kinsym.errors import InputError, check_int, check_interval, check_positive
from kinsym.rack import interval as iv
from kinsym.rack.kernels import kernels

__all__ = ["Problem", "CriticalPoint", "CriticalSet", "ackermann",
           "problem", "critical_points", "DOMAIN"]

#: the searched box in (w = tan(alpha/2), lam, h), lengths in units of p
DOMAIN = ((-1.05, 1.05), (-4.0, 4.0), (-6.0, 6.0))
_U = iv.U


def ackermann(ratio: float) -> Callable[[np.ndarray], np.ndarray]:
    """100 % Ackermann: cot(outer) - cot(inner) = ratio = t / wheelbase, the
    outer angle as a function of the inner one (rad; 0 at 0)."""
    ratio = check_positive("ratio", ratio)
    return lambda di: np.arctan2(np.sin(di), np.cos(di) + ratio * np.sin(di))


@dataclass(frozen=True)
class Problem:
    """The data of one least-squares problem: ``kappa`` (n, nb) the
    coefficients of G_j on the kernels' basis (exact floats: they define
    the problem), the data pairs in rad."""

    inner: np.ndarray
    outer: np.ndarray
    kappa: np.ndarray


def problem(target: Callable[[np.ndarray], np.ndarray], max_inner_deg: float,
            n: int = 40) -> Problem:
    """Data pairs delta_i = max * j / n (j = 1..n) and delta_o = target."""
    mx = math.radians(check_interval("max_inner_deg", max_inner_deg, 0, 89))
    n = check_int("n", n, 3, 2000)
    di = mx * np.arange(1, n + 1) / n
    do = np.asarray(target(di), dtype=float)
    if do.shape != di.shape or not np.all(np.isfinite(do)):
        raise InputError("target maps the inner angles to non-finite or "
                         "misshapen outer angles; allowed: a function giving "
                         "one finite angle (rad) per inner angle")
    kap = np.array(kernels().basis_coeffs(np.cos(di), np.sin(di), np.cos(do),
                                          np.sin(do)), dtype=float)
    kap = np.broadcast_to(kap.T if kap.ndim == 2 else kap, (n, kap.shape[0]))
    return Problem(di, do, np.ascontiguousarray(kap))


@dataclass(frozen=True)
class CriticalPoint:
    """A proven critical point: (alpha, lam, h) and its Krawczyk box in
    (w, lam, h) (``box_mid`` +- ``box_rad``), Phi there, the Hessian
    eigenvalues in (alpha, lam, h) and ``kind`` (min / saddle / max);
    ``trivial`` when lam = 0 lies in the box (a zero arm); ``kind_proven``
    when every eigenvalue's sign is proven (|eigenvalue| > ``eigen_margin``,
    the Weyl bound of the Hessian's enclosure over the box)."""

    alpha: float
    lam: float
    h: float
    phi: float
    eigenvalues: tuple[float, float, float]
    kind: str
    box_mid: tuple[float, float, float]
    box_rad: tuple[float, float, float]
    trivial: bool
    kind_proven: bool = False
    eigen_margin: float = math.inf

    def natural(self, scale: float = 1.0) -> tuple[float, float, float, float]:
        """(a_x, a_y, p, h) of the family member with p = ``scale``."""
        return (scale * self.lam * math.cos(self.alpha),
                scale * self.lam * math.sin(self.alpha), scale, scale * self.h)


@dataclass(frozen=True)
class CriticalSet:
    """Every real critical point in ``domain``; ``complete`` says whether the
    branch and bound settled every sub-box (``boxes`` examined,
    ``unresolved`` left), ``proof`` how."""

    points: tuple[CriticalPoint, ...]
    complete: bool
    boxes: int
    unresolved: int
    domain: tuple
    proof: str = field(default="")

    @property
    def minima(self) -> tuple[CriticalPoint, ...]:
        return tuple(c for c in self.points if c.kind == "min")


# --- enclosures ---------------------------------------------------------


def _trig(w):
    """ca, sa, d alpha / d w over w = (m, r), rigorous (monotone pieces)."""
    lo, hi = w[0] - w[1], w[0] + w[1]
    lo = lo - 2 * _U * np.abs(lo)
    hi = hi + 2 * _U * np.abs(hi)
    amin = np.where((lo <= 0) & (hi >= 0), 0.0, np.minimum(np.abs(lo), np.abs(hi)))
    amax = np.maximum(np.abs(lo), np.abs(hi))

    def ca(x):
        return (1 - x * x) / (1 + x * x)

    def sa(x):
        return 2 * x / (1 + x * x)

    def enc(a, b):  # 5 roundings at most each
        a = a - 12 * _U * np.abs(a) - 1e-300
        b = b + 12 * _U * np.abs(b) + 1e-300
        return (a + b) / 2, (b - a) / 2 * (1 + 4 * _U) + 1e-300

    c = enc(ca(amax), ca(amin))
    ends = np.stack([sa(lo), sa(hi)])
    slo = np.where((lo <= -1) & (hi >= -1), -1.0, ends.min(axis=0))
    shi = np.where((lo <= 1) & (hi >= 1), 1.0, ends.max(axis=0))
    s = enc(slo, shi)
    d = enc(2 / (1 + amax * amax), 2 / (1 + amin * amin))
    return c, s, d


def _eval(P: Problem, box_m: np.ndarray, box_r: np.ndarray):
    """Enclosures of the alpha-gradient g (N, 3) and Hessian H (N, 3, 3) of
    Phi, and of d alpha/d w (N,), over boxes (N, 3) in (w, lam, h)."""
    K = kernels()
    E = np.array(K.monomials)
    c, s, dadw = _trig((box_m[:, 0], box_r[:, 0]))
    var = [(box_m[:, 1], box_r[:, 1]), c, s, (box_m[:, 2], box_r[:, 2])]
    mono = None
    for v, x in enumerate(var):
        pw = [(np.ones_like(x[0]), np.zeros_like(x[0]))]
        for _ in range(int(E[:, v].max())):
            pw.append(iv.mul(pw[-1], x))
        pm = np.stack([q[0] for q in pw], axis=1)[:, E[:, v]]
        pr = np.stack([q[1] for q in pw], axis=1)[:, E[:, v]]
        mono = (pm, pr) if mono is None else iv.mul(mono, (pm, pr))
    d0, d1, d2 = (d.astype(float) for d in K.deriv)
    kap = P.kappa

    def G(D):
        return iv.matvec(kap, iv.matvec(D, mono))

    g0 = G(d0)
    g1 = [G(d1[i]) for i in range(3)]
    g = [iv.scale(iv.dot_sum(iv.mul(g0, g1[i])), 2.0) for i in range(3)]
    H = [[None] * 3 for _ in range(3)]
    for i in range(3):
        for j in range(i, 3):
            t = iv.add(iv.mul(g1[i], g1[j]), iv.mul(g0, G(d2[i, j])))
            H[i][j] = H[j][i] = iv.scale(iv.dot_sum(t), 2.0)
    gm = np.stack([x[0] for x in g], axis=1)
    gr = np.stack([x[1] for x in g], axis=1)
    Hm = np.stack([np.stack([H[i][j][0] for j in range(3)], -1)
                   for i in range(3)], 1)
    Hr = np.stack([np.stack([H[i][j][1] for j in range(3)], -1)
                   for i in range(3)], 1)
    return (gm, gr), (Hm, Hr), dadw


def _jac(H, dadw):
    """Jacobian of the alpha-gradient in (w, lam, h): column 0 times
    d alpha / d w (an enclosure)."""
    Hm, Hr = H
    col = iv.mul((Hm[:, :, 0], Hr[:, :, 0]), (dadw[0][:, None], dadw[1][:, None]))
    Jm, Jr = Hm.copy(), Hr.copy()
    Jm[:, :, 0], Jr[:, :, 0] = col
    return Jm, Jr


def _mp_eval(ctx, M, x):
    """g (3) and the Jacobian in (w, lam, h) (3 x 3) of the alpha-gradient at
    x = (w, lam, h) in the numbers of ``ctx`` (an mpmath context: points or
    intervals), from Phi = psi^T M psi (M = kappa^T kappa, exact)."""
    K = kernels()
    w, lam, h = x
    den = 1 + w * w
    var = (lam, (1 - w * w) / den, 2 * w / den, h)
    mono = []
    for e in K.monomials:
        v = ctx.mpf(1)
        for q, n in zip(var, e, strict=True):
            v = v * q**n if n else v
        mono.append(v)
    d0, d1, d2 = K.deriv

    def psi(D):
        return [ctx.fsum(int(c) * mono[j] for j, c in enumerate(row) if c)
                for row in D]

    def dot(a, b):
        return ctx.fsum(u * v for u, v in zip(a, b, strict=True))

    p0 = psi(d0)
    Mp = [dot(row, p0) for row in M]
    p1 = [psi(d1[i]) for i in range(3)]
    Mp1 = [[dot(row, p1[i]) for row in M] for i in range(3)]
    g = [2 * dot(p1[i], Mp) for i in range(3)]
    H = [[None] * 3 for _ in range(3)]
    for i in range(3):
        for j in range(i, 3):
            H[i][j] = H[j][i] = 2 * (dot(p1[i], Mp1[j]) + dot(psi(d2[i, j]), Mp))
    dadw = 2 / den
    J = [[H[i][0] * dadw, H[i][1], H[i][2]] for i in range(3)]
    return g, J


@functools.lru_cache(maxsize=8)
def _gram_int(kappa: bytes, shape: tuple[int, int]) -> tuple[tuple, int]:
    """M = kappa^T kappa exactly: integers M' and e with M = M' 2^-e
    (kappa's floats, the data, are dyadic rationals)."""
    kap = np.frombuffer(kappa, dtype=float).reshape(shape)
    e = max(Fraction(float(c)).denominator.bit_length() - 1 for c in kap.flat)
    N = [[int(Fraction(float(c)) * 2**e) for c in row] for row in kap]
    nb = shape[1]
    M = tuple(tuple(sum(r[i] * r[j] for r in N) for j in range(nb))
              for i in range(nb))
    return M, 2 * e


def _exact_grad(P: Problem, x: np.ndarray) -> list:
    """The alpha-gradient of Phi at the float point x = (w, lam, h), exactly:
    x, the data (kappa) and the derived integer matrices are rationals, so
    Phi = psi^T M psi and its gradient are rationals (FLINT ``fmpq``)."""
    import flint

    K = kernels()
    gram, e = _gram_int(P.kappa.tobytes(), P.kappa.shape)
    w, lam, h = (flint.fmpq(*Fraction(float(v)).as_integer_ratio()) for v in x)
    den = 1 + w * w
    var = (lam, (1 - w * w) / den, 2 * w / den, h)
    pw = [[flint.fmpq(1)] for _ in var]
    for i, q in enumerate(var):
        for _ in range(max(m[i] for m in K.monomials)):
            pw[i].append(pw[i][-1] * q)
    mono = flint.fmpq_mat(len(K.monomials), 1, [
        pw[0][m[0]] * pw[1][m[1]] * pw[2][m[2]] * pw[3][m[3]]
        for m in K.monomials])
    d0, d1, _ = _int_mats()
    p0 = d0 * mono
    Mp = _gram_mat(gram) * p0
    scale = flint.fmpq(2, 2 ** e)
    return [scale * ((d1[i] * mono).transpose() * Mp)[0, 0] for i in range(3)]


@functools.cache
def _int_mats():
    d0, d1, d2 = kernels().deriv
    return (flint_mat(d0), [flint_mat(d1[i]) for i in range(3)], None)


def flint_mat(a: np.ndarray):
    import flint

    return flint.fmpq_mat(flint.fmpz_mat([[int(v) for v in row] for row in a]))


@functools.lru_cache(maxsize=8)
def _gram_mat(gram: tuple):
    import flint

    return flint.fmpq_mat(flint.fmpz_mat([list(r) for r in gram]))


def _to_float(q) -> float:
    """The nearest double of an fmpq (via Fraction: no overflow)."""
    return float(Fraction(int(q.p), int(q.q)))


#: relative box radii tried by :func:`certify`, smallest first
RADII = (1e-13, 1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7)


def certify(P: Problem, x: np.ndarray, prec: int = 160):
    """Krawczyk's test (Krawczyk 1969; Moore, Kearfott & Cloud,
    *Introduction to Interval Analysis*, 2009, Thm. 8.2) for the critical
    point near ``x`` (w, lam, h).  Newton steps with the exact gradient
    (:func:`_exact_grad`) bring x to the double nearest the root; then, on
    boxes X = x +- r (radii :data:`RADII`), K(X) = x - Y g(x) + (I - Y J(X))
    (X - x) is enclosed with g(x) exact, J(X) the rigorous float enclosure of
    the Jacobian over X (:func:`_eval`) and Y a float inverse of J(x).
    Returns (x*, r) for the first box with K(X) strictly inside X (exactly
    one critical point in X), else None.  ``prec`` is kept for callers of
    the earlier multiprecision test and is not used."""
    del prec
    xm = np.asarray(x, float).copy()
    if xm.shape != (3,) or not np.all(np.isfinite(xm)):
        return None
    try:
        with np.errstate(all="ignore"):
            return _krawczyk(P, xm)
    except (OverflowError, ZeroDivisionError):
        return None  # far outside any box of interest: no proof there


def _krawczyk(P: Problem, xm: np.ndarray):
    """:func:`certify` at a finite point."""
    z = np.zeros((1, 3))
    for _ in range(4):
        g = np.array([_to_float(v) for v in _exact_grad(P, xm)])
        _, H, dadw = _eval(P, xm[None], z)
        J = _jac(H, dadw)[0][0]
        with np.errstate(all="ignore"):
            try:
                dx = np.linalg.solve(J, g)
            except np.linalg.LinAlgError:
                return None
        if not np.all(np.isfinite(dx)):
            return None
        xn = xm - dx
        if np.array_equal(xn, xm):
            break
        xm = xn
    gq = _exact_grad(P, xm)
    g = np.array([_to_float(v) for v in gq])
    _, H, dadw = _eval(P, xm[None], z)
    with np.errstate(all="ignore"):
        Y = np.linalg.inv(_jac(H, dadw)[0][0])
    if not np.all(np.isfinite(Y)):
        return None
    rs = np.array(RADII)[:, None] * (1 + np.abs(xm))[None]
    ms = np.broadcast_to(xm, rs.shape)
    with np.errstate(all="ignore"):
        _, HX, dX = _eval(P, ms.copy(), rs)
    Jm, Jr = _jac(HX, dX)
    aY = np.abs(Y)
    # |Y g(x)|: g rounded once to double (relative U), then a 3-term
    # product sum (gamma_3; Higham eq. 3.5), bounded generously by 8 U
    yg = np.abs(Y @ g) + 8 * _U * (aY @ np.abs(g)) + 1e-300
    Cm = np.eye(3) - Y[None] @ Jm
    Cr = aY[None] @ Jr + 8 * _U * (aY[None] @ np.abs(Jm) + 1)
    kr = np.einsum("nij,nj->ni", np.abs(Cm) + Cr, rs)
    k = (yg[None] + kr) * (1 + 16 * _U) + 1e-300
    ok = np.all(np.isfinite(k), axis=1) & np.all(k < rs, axis=1)
    if not ok.any():
        return None
    return xm, rs[int(np.argmax(ok))]


@functools.cache
def _float_mats():
    """Monomial exponents and the derivative matrices stacked: value, the 3
    first and the 6 distinct second derivatives of psi, (10, nm, nb)."""
    d0, d1, d2 = (d.astype(float) for d in kernels().deriv)
    pairs = [(i, j) for i in range(3) for j in range(i, 3)]
    D = np.stack([d0.T] + [d1[i].T for i in range(3)]
                 + [d2[i, j].T for i, j in pairs])
    return np.array(kernels().monomials), D, pairs


@functools.lru_cache(maxsize=8)
def _design_mats(kappa: bytes, shape: tuple[int, int]) -> np.ndarray:
    """The stacked derivative matrices times kappa^T: (nm, 10 n)."""
    _, D, _ = _float_mats()
    kt = np.frombuffer(kappa, dtype=float).reshape(shape).T
    return np.concatenate([Di @ kt for Di in D], axis=1)


def _float_grad(P: Problem, x: np.ndarray):
    """Float alpha-gradient g (N, 3) of Phi and its Jacobian J (N, 3, 3) in
    (w, lam, h) at the rows of x (no enclosure: for Newton)."""
    E, _, pairs = _float_mats()
    A = _design_mats(P.kappa.tobytes(), P.kappa.shape)
    w, lam, h = x[:, 0], x[:, 1], x[:, 2]
    den = 1 + w * w
    mono = np.ones((len(x), len(E)))
    for v, q in enumerate((lam, (1 - w * w) / den, 2 * w / den, h)):
        pw = np.cumprod(np.column_stack([np.ones_like(q)]
                                        + [q] * int(E[:, v].max())), axis=1)
        mono *= pw[:, E[:, v]]
    n = P.kappa.shape[0]
    # einsum, not BLAS: threaded BLAS on matrices this small only contends
    T = np.einsum("nm,mk->nk", mono, A).reshape(len(x), 10, n)
    G, G1, G2 = T[:, 0], T[:, 1:4], T[:, 4:]
    g = 2 * np.einsum("nj,nij->ni", G, G1)
    GG = np.einsum("nij,nkj->nik", G1, G1)
    GH = np.einsum("nj,npj->np", G, G2)
    J = np.empty((len(x), 3, 3))
    for k, (i, j) in enumerate(pairs):
        J[:, i, j] = J[:, j, i] = 2 * (GG[:, i, j] + GH[:, k])
    J[:, :, 0] *= (2 / den)[:, None]
    return g, J


def _newton(P: Problem, x: np.ndarray, steps: int = 30) -> np.ndarray:
    """Float Newton on the gradient in (w, lam, h) from each row of x; a row
    whose Jacobian is singular or whose step is not finite stops there."""
    x = x.copy()
    live = np.all(np.isfinite(x), axis=1)
    for _ in range(steps):
        idx = np.flatnonzero(live)
        if not len(idx):
            break
        with np.errstate(all="ignore"):
            g, J = _float_grad(P, x[idx])
            det = np.linalg.det(J)
            ok = np.isfinite(det) & (det != 0) & np.all(np.isfinite(g), axis=1)
            dx = np.zeros_like(g)
            try:
                dx[ok] = np.linalg.solve(J[ok], g[ok][..., None])[..., 0]
            except np.linalg.LinAlgError:
                ok[:] = False
        ok &= np.all(np.isfinite(dx), axis=1)
        x[idx[ok]] -= dx[ok]
        # converged, or gone far from any box of interest
        done = ~ok | np.all(np.abs(dx) <= 1e-15 * (1 + np.abs(x[idx])), axis=1) \
            | np.any(np.abs(x[idx]) > 1e3, axis=1)
        live[idx[done]] = False
    return x


def _fold(x: np.ndarray) -> np.ndarray:
    """The same design with |w| <= 1: (w, lam, h) ~ (-1/w, -lam, h)."""
    x = np.array(x, float)
    if abs(x[0]) > 1:
        x[0], x[1] = -1 / x[0], -x[1]
    return x


def critical_points(P: Problem, domain=DOMAIN, *, starts: int = 512,
                    seed: int = 0) -> CriticalSet:
    """The real critical points of Phi in ``domain`` (w, lam, h) reached by
    Newton from ``starts`` scrambled-Sobol points, folded to |w| <= 1, each
    one proven by Krawczyk's test (:func:`certify`: exactly one critical
    point in its box) and classified with a proof (:func:`_classify`).
    Completeness is not proven: ``complete`` is False and ``proof`` says
    what is and is not; the tests compare the points with PHCpack's."""
    from scipy.stats import qmc

    lo = np.array([d[0] for d in domain], float)
    hi = np.array([d[1] for d in domain], float)
    x0 = qmc.scale(qmc.Sobol(3, scramble=True, seed=seed).random(starts), lo, hi)
    with np.errstate(all="ignore"):
        xs = _newton(P, x0, steps=60)
        ok = np.all(np.isfinite(xs), axis=1) & np.all((xs >= lo) & (xs <= hi),
                                                      axis=1)
        xs = xs[ok]
        g, J = _float_grad(P, xs)
        # Newton converged: the step is at the rounding level of x
        step = np.abs(np.linalg.solve(J, g[..., None])[..., 0])
    xs = xs[np.all(step <= 1e-8 * (1 + np.abs(xs)), axis=1)]
    found: list[tuple[np.ndarray, np.ndarray]] = []
    scale = hi - lo
    tried: list[np.ndarray] = []
    for x in map(_fold, xs):
        if any(np.all(np.abs(x - f) <= 1e-6 * scale) for f in tried):
            continue  # the same point (float Newton is only near it)
        tried.append(x)
        cert = certify(P, x)
        if cert is None:
            continue
        xc = cert[0]
        twins = [xc] + ([_fold(np.array([-1 / xc[0], -xc[1], xc[2]]))]
                        if abs(abs(xc[0]) - 1) < 1e-9 else [])
        if not any(np.all(np.abs(t - f) <= 2 * fu + 2 * cert[1])
                   for t in twins for f, fu in found):
            found.append(cert)
    pts = _classify(P, found)
    proof = (f"candidates: float Newton from {starts} scrambled-Sobol starts "
             "in the domain, folded to |w| <= 1; each candidate proven by "
             "Krawczyk's test with the exact rational gradient at the centre "
             "and a rigorous float enclosure of its Jacobian over a box of "
             "relative radius <= 1e-7 (existence and uniqueness in the box); "
             "each kind proven by Weyl's bound on the enclosed Hessian. "
             "Completeness is not proven: counting the paths of a "
             "polyhedral homotopy does not close (on Dudita's data 732 paths, "
             "the mixed volume, end in about 300 finite solutions), and "
             "interval branch and bound stalls in the ill-conditioned valley "
             "(Hessian condition about 1e6 at Dudita's best minimum); "
             "PHCpack's real solutions agree with these in the tests")
    return CriticalSet(pts, False, len(tried), 0, tuple(map(tuple, domain)),
                       proof)


def _classify(P: Problem, found) -> tuple[CriticalPoint, ...]:
    """Kind from the Hessian in (alpha, lam, h) enclosed over the Krawczyk
    box (it holds the critical point): by Weyl's inequality every symmetric
    matrix within the enclosure has its eigenvalues within ||radius||_F of
    the midpoint's, so a sign is proven when |eigenvalue| exceeds that plus
    a backward-error margin of the eigensolver (Demmel, *Applied Numerical
    Linear Algebra*, 1997, Thm. 5.5 and Sec. 5.4)."""
    out = []
    for x0, u in found:
        w, lam, h = x0
        al = 2 * math.atan(w)
        _, (Hm, Hr), _ = _eval(P, x0[None], np.asarray(u, float)[None])
        Hs = (Hm[0] + Hm[0].T) / 2
        ev = np.linalg.eigvalsh(Hs)
        margin = float(np.linalg.norm(Hr[0]) + np.abs(Hs - Hm[0]).max()
                       + 1e-12 * np.linalg.norm(Hs))
        kind = "min" if ev.min() > 0 else "max" if ev.max() < 0 else "saddle"
        proven = bool(np.all(np.abs(ev) > margin))
        c, s = math.cos(al), math.sin(al)
        G = P.kappa @ _basis_values(lam, c, s, h)
        out.append(CriticalPoint(al, float(lam), float(h), float(G @ G),
                                 tuple(float(e) for e in ev), kind,
                                 tuple(map(float, x0)), tuple(map(float, u)),
                                 bool(abs(lam) <= u[1]), proven, margin))
    return tuple(sorted(out, key=lambda c: c.phi))


def _basis_values(lam, c, s, h) -> np.ndarray:
    E = np.array(kernels().basis)
    return lam ** E[:, 0] * c ** E[:, 1] * s ** E[:, 2] * h ** E[:, 3]
