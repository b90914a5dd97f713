"""Every critical point of the steering four-bar's design error (Sec. 2.3).

``synthesize`` runs the octic route: moments -> r8..r0 -> all real roots y
(none dropped) -> x by back-substitution -> Newton polish (float64, then
mpmath at ``digits``) -> kind from the Hessian -> link lengths -> structural
error from exact loop closure.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import mpmath as mp
import numpy as np

from kinsym.errors import InputError, NumericalError, check_int, check_positive
from kinsym.fourbar import polish, vectorized
from kinsym.fourbar.certify import Certificate, certify_octic
from kinsym.fourbar.data import Problem, make_problem, moments, moments_mp
from kinsym.fourbar.kernels import kernels
from kinsym.fourbar.roots import real_roots_float, real_roots_mp
from kinsym.fourbar.structural import structural_many

__all__ = ["CriticalPoint", "FourBarSynthesis", "synthesize", "classify",
           "relative_residual", "DIGITS_RANGE", "A1_MAX"]

DIGITS_RANGE = (15, 1000)
A1_MAX = 1e6  # metres: lengths stay finite and printable
FLOAT_REL_TOL = 1e-8  # float64 points above this relative residual: escalate
ESCALATION_DIGITS = 30
COUPLER_MIN = 0.01  # |a3| / a1 below this: "virtually a triangle" (Sec. 2.4.1)
SAME_POINT = vectorized.SAME_POINT


@dataclass
class CriticalPoint:
    """One real critical point of z (eq. 10a) and the linkage it defines."""

    x: float
    y: float
    k2: float
    beta_deg: float
    a1: float
    a2: float
    a3: float
    a4: float
    kind: str  # "minimum", "saddle", "maximum" or "degenerate"
    z: float
    residual: float  # max |dz/dx|, |dz/dy| at the polished point
    structural_error_rms_deg: float | None
    structural_error_max_deg: float | None
    assemblable: bool
    hessian_eigenvalues: tuple[float, float]
    flags: list[str] = field(default_factory=list)
    x_hp: str | None = None  # high-precision decimal strings (digits path)
    y_hp: str | None = None

    def to_dict(self) -> dict:
        d = asdict(self)
        d["hessian_eigenvalues"] = list(self.hessian_eigenvalues)
        return d


@dataclass
class FourBarSynthesis:
    """Result of :func:`synthesize`; ``to_dict()`` is the CLI's JSON."""

    problem: Problem
    digits: int | None  # precision actually used (None: float64)
    requested_digits: int | None
    octic: list[float]  # r8..r0, highest degree first
    critical_points: list[CriticalPoint]
    root_method: str
    moments: list[float]
    certificate: Certificate | None = None
    notes: list[str] = field(default_factory=list)

    @property
    def global_minimum(self) -> int | None:
        """Index of the lowest-z assemblable minimum, or None."""
        for i, cp in enumerate(self.critical_points):
            if cp.kind == "minimum" and cp.assemblable:
                return i
        return None

    def to_dict(self) -> dict:
        p = self.problem
        out = {
            "input": {"rho": p.rho, "phi1_deg": [p.lo_deg, p.hi_deg], "n": p.n,
                      "digits": self.requested_digits,
                      "a1": self.critical_points[0].a1
                      if self.critical_points else None,
                      "data_convention": "n points uniform in phi1 over [lo, hi], "
                      "ends included; phi2 from the steering condition (3a)"},
            "precision": {"digits": self.digits,
                          "arithmetic": "mpmath" if self.digits else "float64",
                          "residual": "max(|dz/dx|, |dz/dy|) at the polished point",
                          "root_count_method": self.root_method},
            "octic": self.octic,
            "critical_points": [cp.to_dict() for cp in self.critical_points],
            "global_minimum": self.global_minimum,
            "notes": self.notes,
        }
        if self.certificate is not None:
            out["certificate"] = self.certificate.to_dict()
        return out


def _check_digits(digits) -> int | None:
    if digits is None:
        return None
    return check_int("digits", digits, *DIGITS_RANGE)


def classify(hxx: float, hxy: float, hyy: float) -> tuple[str, tuple[float, float]]:
    """Kind of a critical point and the Hessian's eigenvalues (one point)."""
    lo, hi = vectorized.eigen2(hxx, hxy, hyy)
    kind, _ = vectorized.classify(hxx, hxy, hyy)
    return vectorized.KINDS[int(kind)], (float(lo), float(hi))


def relative_residual(x: float, y: float, residual: float, M) -> float:
    """|grad z| relative to the size of its terms, max|M| (1 + |x| + |y|)^3."""
    scale = max(abs(float(m)) for m in M) * (1 + abs(x) + abs(y)) ** 3
    return float(residual) / scale if scale > 0 else float(residual)


def _dedupe(points: list[tuple]) -> list[tuple]:
    out: list[tuple] = []
    for pt in points:
        if not any(abs(pt[0] - q[0]) <= SAME_POINT * (1 + abs(q[0]))
                   and abs(pt[1] - q[1]) <= SAME_POINT * (1 + abs(q[1])) for q in out):
            out.append(pt)
    return out


def _is_origin(x, y) -> bool:
    return abs(x) < 1e-12 and abs(y) < 1e-12


def _float_points(M, ys) -> list[tuple[float, float, float]]:
    """x for every real root y, Newton-polished in float64 (all points at once)."""
    if len(ys) == 0:
        return []
    Mc = np.asarray(M, dtype=float)[:, None]
    y = np.asarray(ys, dtype=float)
    pc, px, py = vectorized.x_candidates(np.zeros(y.size, dtype=int), y, Mc)
    px, py, res = vectorized.newton(px, py, [np.full(px.size, m) for m in Mc[:, 0]])
    pts = [(float(a), float(b), float(c)) for a, b, c in zip(px, py, res, strict=True)
           if not _is_origin(a, b)]
    return _dedupe(pts)


def _mp_points(problem: Problem, digits: int, seeds: list[tuple], notes: list[str]):
    """All critical points at ``digits``; precision is raised where in doubt.

    The real roots of the high-precision octic are counted by exact isolation
    of its (exactly converted) moments and refined by Newton from the isolating
    intervals; the float64 points only seed x.
    """
    work = digits
    for _attempt in range(3):
        with mp.workdps(work + 10):
            p1, p2 = problem.phi_mp()
            M = moments_mp(p1, p2)
            r = kernels("mpmath").octic(M)
            cert = certify_octic(M)
            mids = [0.5 * (lo + hi) for lo, hi, _ in cert.intervals]
            roots = real_roots_mp(r, M, work, seeds=mids)
            if len(roots.y) != cert.n_real:  # Newton merged two seeds: full solve
                roots = real_roots_mp(r, M, work)
            roots.certificate = cert
            roots.method = f"certified (exact isolation), refined by {roots.method}"
            pts, all_ok = [], True
            for yv in roots.y:
                seeds_y = [s for s in seeds
                           if abs(s[1] - float(yv)) < 1e-6 * (1 + abs(s[1]))]
                xs = [s[0] for s in seeds_y] or polish.x_candidates_mp(mp.mpf(yv), M)
                for xv in xs:
                    x, y, res, ok = polish.newton_mp(xv, yv, M, work)
                    all_ok &= ok
                    if not _is_origin(x, y):
                        pts.append((x, y, res, ok))
            pts = _dedupe(pts)
            if all_ok:
                return pts, M, r, roots, work
        notes.append(f"Newton did not converge at {work} digits; precision raised "
                     f"to {2 * work}")
        work *= 2
    notes.append(f"some points remain ill-conditioned at {work // 2} digits "
                 "(flag 'ill_conditioned')")
    return pts, M, r, roots, work // 2


def synthesize(rho: float, phi1_deg: tuple[float, float] = (-40.0, 31.1918),
               n: int = 40, digits: int | None = 50, a1: float = 1.0,
               certify: bool = False) -> FourBarSynthesis:
    """All real critical points of the design error z (eq. 10a).

    Parameters
    ----------
    rho : b/a, kingpin track over wheelbase (eq. 3b), 0 < rho <= 10.
    phi1_deg : (lo, hi) range of phi1 in degrees, -90 < lo < 0 < hi < acot(rho).
    n : number of data points (>= 3), uniform in phi1, ends included.
    digits : mpmath precision for polishing (15..1000); None = float64 fast path,
        which raises precision to 30 digits by itself (and says so in
        ``notes``) when a float64 point's relative residual exceeds 1e-8.
    a1 : kingpin distance AD in metres (> 0); link lengths scale with it.
    certify : attach the certificate to the result. The real-root count is
        proved by exact isolation (flint) on every call either way.

    Returns
    -------
    FourBarSynthesis whose critical points are sorted by z, lowest first.
    """
    problems = []
    try:
        problem = make_problem(rho, phi1_deg, n)
    except InputError as exc:
        problems.append(str(exc))
    try:
        digits = _check_digits(digits)
    except InputError as exc:
        problems.append(str(exc))
    try:
        a1 = check_positive("a1", a1, upper=A1_MAX, upper_closed=True)
    except InputError as exc:
        problems.append(str(exc))
    if problems:
        raise InputError("; ".join(problems))

    k = kernels("numpy")
    p1, p2 = problem.phi()
    M = moments(p1, p2)
    Ml = M.tolist()  # Python floats: the scalar kernels run ~3x faster
    r = np.array(k.octic(Ml), dtype=float)
    try:
        roots = real_roots_float(r, M)
    except NumericalError as exc:
        raise NumericalError(
            f"{exc}; data: rho={problem.rho:g}, phi1 in [{problem.lo_deg:g}, "
            f"{problem.hi_deg:g}] deg, n={problem.n} (a rho this small makes the "
            "wheels turn alike, phi2 = phi1, and leaves nothing to fit)"
            if problem.rho < 1e-3 else f"{exc}; data: rho={problem.rho:g}, "
            f"phi1 in [{problem.lo_deg:g}, {problem.hi_deg:g}] deg, n={problem.n}"
        ) from None
    notes: list[str] = []
    requested = digits
    method = roots.method
    cert = roots.certificate
    ys = roots.y
    if digits is None:
        # the real-root count is always proved exactly (~2 ms): float64 alone can
        # turn a cluster of real roots into a complex pair (seen for small rho)
        cert = cert or certify_octic(Ml)
        ys = [0.5 * (lo + hi) for lo, hi, _ in cert.intervals]
        if len(roots.y) != cert.n_real:
            notes.append(f"float64 saw {len(roots.y)} real roots of the octic, "
                         f"exact isolation proves {cert.n_real}; the certified roots "
                         "are used")
        method = "certified (exact isolation)"
    pts = _float_points(Ml, ys)
    bad = [p for p in pts if relative_residual(p[0], p[1], p[2], Ml) > FLOAT_REL_TOL]
    n_found = len({round(p[1], 9) for p in pts})
    if digits is None and (bad or n_found != cert.n_real):
        # float64 could not polish every root into a critical point: raise precision
        digits = ESCALATION_DIGITS
        why = (f"{len(bad)} point(s) with relative residual > {FLOAT_REL_TOL:g}"
               if bad else f"{n_found} distinct points for {cert.n_real} real roots")
        notes.append(f"float64 left {why} (ill-conditioned data); precision raised "
                     f"to {digits} digits, which decides the result")
    hp: dict[int, tuple[str, str]] = {}
    ill: set[int] = set()
    Mk = list(M)
    Mcert = Mk
    if digits is not None:
        mpts, Mmp, rmp, mroots, used = _mp_points(problem, digits, pts, notes)
        if len(mpts) != len(pts):
            notes.append(f"float64 found {len(pts)} critical points, mpmath at "
                         f"{used} digits found {len(mpts)}; the higher precision wins")
        for fx, fy, _ in pts:
            if not any(abs(fx - float(q[0])) < 1e-6 * (1 + abs(fx))
                       and abs(fy - float(q[1])) < 1e-6 * (1 + abs(fy)) for q in mpts):
                notes.append(f"float64 point ({fx:.8g}, {fy:.8g}) has no mpmath "
                             "counterpart; dropped in favour of the higher precision")
        r = [float(c) for c in rmp]
        Mk = [float(m) for m in Mmp]
        Mcert = Mmp  # certify the high-precision problem, not its float rounding
        method = mroots.method
        cert = mroots.certificate
        pts = []
        for i, (x, y, res, ok) in enumerate(mpts):
            pts.append((float(x), float(y), float(res)))
            hp[i] = (mp.nstr(x, digits), mp.nstr(y, digits))
            if not ok:
                ill.add(i)
    if certify and cert is None:
        cert = certify_octic(Mcert)
    if cert is not None and cert.n_real != len({round(p[1], 9) for p in pts}):
        raise NumericalError(
            f"certificate proves {cert.n_real} real roots of the octic but "
            f"{len({round(p[1], 9) for p in pts})} distinct y were polished")
    se = _structural(pts, problem)
    zs = _design_errors(pts, p1, p2)
    cps = [_critical_point(i, x, y, res, a1, Mk, hp, ill, se[i], zs[i])
           for i, (x, y, res) in enumerate(pts)]
    cps.sort(key=lambda c: c.z)
    return FourBarSynthesis(problem=problem, digits=digits, requested_digits=requested,
                            octic=list(map(float, r)),
                            critical_points=cps, root_method=method,
                            moments=[float(m) for m in Mk], certificate=cert,
                            notes=notes)


def _structural(pts: list[tuple], problem: Problem) -> list[tuple]:
    """(assemblable, rms deg, max deg) of every point's linkage, in one pass."""
    if not pts:
        return []
    x = np.array([p[0] for p in pts])
    y = np.array([p[1] for p in pts])
    full = np.ones_like(x)
    ok, rms, mx = structural_many(x, y, problem.rho * full, problem.lo_deg * full,
                                  problem.hi_deg * full)
    return [(bool(o), float(r) if o else None, float(m) if o else None)
            for o, r, m in zip(ok, rms, mx, strict=True)]


def _design_errors(pts: list[tuple], p1: np.ndarray, p2: np.ndarray) -> list[float]:
    """z = 1/2 sum f_i^2 from the data themselves: the moment form of z is exact
    algebra but cancels in float64 near z = 0 (it can even come out < 0)."""
    f = kernels("numpy").f
    return [0.5 * float(np.sum(np.asarray(f(p1, p2, x, y), dtype=float) ** 2))
            for x, y, _ in pts]


def _critical_point(i, x, y, res, a1, M, hp, ill, se, z) -> CriticalPoint:
    k = kernels("numpy")
    k2, beta, a2n, a3n = (float(v) for v in k.links(x, y))
    kind, ev = classify(*(float(v) for v in k.hess(x, y, M)))
    se_ok, se_rms, se_max = se
    flags = []
    if abs(a3n) < COUPLER_MIN:
        flags.append("near_zero_coupler")
    if a3n < 0:
        flags.append("crossed")
    if not se_ok:
        flags.append("not_assemblable_over_range")
    if abs(x) < 1e-6:
        flags.append("x_near_zero_parallelogram")
    if abs(y) < 1e-6:
        flags.append("y_near_zero_aligned")
    if i in ill:
        flags.append("ill_conditioned")
    assemblable = se_ok and abs(a3n) >= COUPLER_MIN and abs(x) >= 1e-6 \
        and abs(y) >= 1e-6
    xs, ys = hp.get(i, (None, None))
    return CriticalPoint(
        x=x, y=y, k2=k2, beta_deg=math.degrees(beta), a1=a1, a2=a1 * a2n,
        a3=a1 * a3n, a4=a1 * a2n, kind=kind, z=z, residual=res,
        structural_error_rms_deg=se_rms, structural_error_max_deg=se_max,
        assemblable=assemblable, hessian_eigenvalues=ev, flags=flags,
        x_hp=xs, y_hp=ys)
