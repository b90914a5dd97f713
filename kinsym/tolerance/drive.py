"""Tolerances of the spherical four-bar drive of Sec. 4 (beyond the paper).

The drive couples the inclined steering column (input, total angle
Th = theta0 + sense*theta) with the six-bar's driving link SF (output, total
angle Ga = gamma0 + gamma_gen) through eq. (34), F(Th, Ga; alpha1..alpha4) = 0
with the k's of eq. (34) in the arcs. Its error is that of Fig. 15-16,
e = gamma_des - gamma_gen, at the n input-output pairs of Sec. 4.2 (eq. 33),
equally spaced over the steering-wheel range; the *maximum error* of a drive
is max |e| over those pairs.

Toleranced parameters: the arcs alpha1 (the column's inclination to the
six-bar's axis), alpha2 (input link), alpha3 (coupler), alpha4 (output link),
and the clockings theta0 (input crank on the column) and gamma0 (output crank
on the six-bar's shaft). Partials: G(gamma_gen; p) = F(theta0 + sense*theta,
gamma0 + gamma_gen; alphas) = 0 differentiated implicitly,
d gamma_gen / dp = -G_p / G_gamma, so de/dp = G_p / G_gamma (sympy, then one
lambdified kernel; derived on first use, cached in-process).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp

from kinsym.angles import wrap
from kinsym.derived import Derivation, kernel
from kinsym.errors import InputError, NumericalError, check_int, check_interval
from kinsym.spherical import SynthesisResult, output_angles, synthesize
from kinsym.spherical.derivation import (
    Ga,
    Th,
    alpha1,
    alpha2,
    alpha3,
    alpha4,
    derivation,
    k1,
    k2,
    k3,
    k4,
)
from kinsym.tolerance.models import iso2768_angular, parse_class

__all__ = ["DRIVE_NAMES", "DriveSensitivity", "DriveStudy", "derive_drive",
           "drive_kernels", "drive_mechanism", "drive_errors", "drive_partials",
           "drive_study", "drive_tolerances"]

#: the toleranced parameters, in the order of every array here
DRIVE_NAMES = ("alpha1", "alpha2", "alpha3", "alpha4", "theta0", "gamma0")
#: ISO 2768-1 Table 3 needs the shorter leg; the paper gives no link size, so
#: a 100 mm arm is assumed unless the caller says otherwise
DEFAULT_LEG_MM = 100.0
MAX_SAMPLES = 10**6
_CHUNK = 20000

theta0_, gamma0_, theta_, gamma_ = sp.symbols("theta0 gamma0 theta gamma_gen",
                                              real=True)
sense_ = sp.Symbol("s", real=True)
_PARAMS = (alpha1, alpha2, alpha3, alpha4, theta0_, gamma0_)


@dataclass(frozen=True)
class DriveSensitivity(Derivation):
    """``G``: eq. (34) with the k's in the arcs, at Th = theta0 + s theta,
    Ga = gamma0 + gamma_gen; ``de``: de/dp = G_p / G_gamma for p in
    :data:`DRIVE_NAMES` (e = gamma_des - gamma_gen)."""

    SYMBOLS = (theta_, gamma_, sense_, *_PARAMS)

    G: sp.Expr
    de: tuple[sp.Expr, ...]

    def residuals(self):
        Gg = sp.diff(self.G, gamma_)
        io = derivation().io
        direct = io.F_alpha.subs({Th: theta0_ + sense_ * theta_,
                                  Ga: gamma0_ + gamma_})
        # implicit differentiation: d/dp G(gamma_gen(p), p) = 0, one per p
        out = {f"G_gamma de/d{n} = G_{n}": Gg * d - sp.diff(self.G, p)
               for n, d, p in zip(DRIVE_NAMES, self.de, _PARAMS, strict=True)}
        # G through the k's is the closure u.v - cos(alpha3) divided by
        # sin(alpha2) sin(alpha4), derived independently in Sec. 4.3
        out["G = F_alpha"] = self.G - direct
        return out


@cache
def derive_drive() -> DriveSensitivity:
    """The drive's error partials (validated at random rational points)."""
    io = derivation().io
    F = io.F.subs(dict(zip((k1, k2, k3, k4), io.k, strict=True)))
    G = F.subs({Th: theta0_ + sense_ * theta_, Ga: gamma0_ + gamma_})
    Gg = sp.diff(G, gamma_)
    out = DriveSensitivity(G, tuple(sp.diff(G, p) / Gg for p in _PARAMS))
    out.spot_check(seed=0)
    return out


@dataclass(frozen=True)
class _Kernels:
    de: Callable  # ((theta, gamma_gen, s), params) -> [de/dp] (6,)


@cache
def drive_kernels() -> _Kernels:
    """``de((theta, gamma_gen, sense), (alpha1..alpha4, theta0, gamma0))``:
    the six partials [rad/rad], broadcasting over arrays."""
    D = derive_drive()
    return _Kernels(kernel(((theta_, gamma_, sense_), _PARAMS), list(D.de)))


def drive_mechanism(theta0_deg: float = 50.0, gamma0_deg: float = -80.0,
                    alpha1_deg: float = 45.0) -> SynthesisResult:
    """The paper's drive (Table 2: theta0 = 50 deg, gamma0 = -80 deg, column
    at alpha1 = 45 deg) from :func:`kinsym.spherical.synthesize`."""
    return synthesize(theta0_deg, gamma0_deg, alpha1_deg)


def _params(drive: SynthesisResult) -> np.ndarray:
    if not isinstance(drive, SynthesisResult):
        raise InputError(f"drive={type(drive).__name__} is not allowed; allowed: "
                         "a kinsym.spherical.SynthesisResult (drive_mechanism())")
    L = drive.linkage
    return np.array([*L.alphas, L.theta0, L.gamma0], dtype=float)


def _k(p: np.ndarray) -> tuple[np.ndarray, ...]:
    from kinsym.spherical import spherical_kernels

    return tuple(np.asarray(v, float) for v in
                 spherical_kernels().k_of_alpha(*(p[..., i] for i in range(4))))


def drive_errors(drive: SynthesisResult, params: np.ndarray | None = None
                 ) -> tuple[np.ndarray, np.ndarray]:
    """e = gamma_des - gamma_gen [rad], (N, n), for parameter rows ``params``
    (N, 6) in :data:`DRIVE_NAMES` order (default: the nominal), on the
    branch nearest the nominal's; and ``ok`` (N,), False where the drive
    cannot be assembled somewhere on the range (those rows are NaN-free 0)."""
    p0 = _params(drive)
    P = p0[None, :] if params is None else np.atleast_2d(np.asarray(params, float))
    pr = drive.pairs
    nominal = drive.pairs.total_output(p0[5]) - drive.error  # Ga_gen nominal
    Th = P[:, 4:5] + pr.sense * pr.theta[None, :]
    k = tuple(v[:, None] for v in _k(P))
    br = output_angles(Th, k)
    ok = np.all(br.ok, axis=1)
    ref = nominal[None, :]
    dp = np.sum(wrap(br.plus - ref) ** 2, axis=1)
    dm = np.sum(wrap(br.minus - ref) ** 2, axis=1)
    Ga_gen = np.where((dp <= dm)[:, None], br.plus, br.minus)
    e = wrap(pr.gamma[None, :] - (Ga_gen - P[:, 5:6]))
    return np.where(ok[:, None], e, 0.0), ok


def drive_partials(drive: SynthesisResult) -> np.ndarray:
    """J (n, 6): de/dp [rad/rad] at each pair, from :func:`derive_drive`."""
    p0 = _params(drive)
    pr = drive.pairs
    gam = pr.gamma - drive.error  # gamma_gen nominal
    cols = drive_kernels().de((pr.theta, gam, float(pr.sense)), tuple(p0))
    return np.column_stack([np.broadcast_to(np.asarray(c, float), pr.theta.shape)
                            for c in cols])


def drive_tolerances(tolerance: float | str, *, leg_mm: float = DEFAULT_LEG_MM
                     ) -> np.ndarray:
    """+- half-widths [rad] of the six parameters: ``tolerance`` in deg (one
    for all, 0 < T < 10) or an ISO 2768-1 class ('ISO2768-m'), Table 3's
    angular deviation for a shorter leg of ``leg_mm``."""
    if isinstance(tolerance, str):
        cls = parse_class(tolerance, "tolerance")
        leg = check_interval("leg_mm", leg_mm, 0.0, 1e5)
        t = iso2768_angular(leg, cls, "leg_mm")
    elif isinstance(tolerance, bool) or not isinstance(tolerance, (int, float)):
        raise InputError(f"tolerance={tolerance!r} is not allowed; allowed: "
                         "an angle in deg in (0, 10) or 'ISO2768-f/m/c'")
    else:
        t = check_interval("tolerance", tolerance, 0.0, 10.0)
    return np.full(len(DRIVE_NAMES), math.radians(t))


@dataclass
class DriveStudy:
    """A seeded Monte Carlo of the drive's maximum error (deg) and its
    first-order companion. ``max_error`` (N,) per assembled sample;
    ``gradient`` (6,) d(max|e|)/dp at the nominal's worst pair [deg/deg];
    ``ranking``: (name, gradient, +- tol deg, contribution to the
    first-order sd deg), largest first; ``failed``: samples left out;
    ``linearised_max`` (N,) max |e0 + J dp| on the same samples (follows the
    worst pair when it moves, which the single-pair sd cannot)."""

    tol_deg: np.ndarray
    samples: int
    seed: int
    nominal_max_deg: float
    worst_pair: int
    max_error: np.ndarray
    gradient: np.ndarray
    first_order_sd_deg: float
    failed: int
    linearised_max: np.ndarray

    def percentiles(self) -> dict[str, float]:
        v = self.max_error
        return {"p50": float(np.percentile(v, 50)),
                "p95": float(np.percentile(v, 95)),
                "p99": float(np.percentile(v, 99)), "max": float(np.max(v))}

    @property
    def monte_carlo_sd_deg(self) -> float:
        return float(np.std(self.max_error, ddof=1))

    @property
    def ranking(self) -> list[tuple[str, float, float, float]]:
        c = np.abs(self.gradient) * self.tol_deg / math.sqrt(3.0)
        rows = [(n, float(g), float(t), float(ci)) for n, g, t, ci in zip(
            DRIVE_NAMES, self.gradient, self.tol_deg, c, strict=True)]
        return sorted(rows, key=lambda r: -r[3])

    def to_dict(self) -> dict:
        return {"samples": self.samples, "seed": self.seed, "failed": self.failed,
                "nominal_max_error_deg": self.nominal_max_deg,
                "max_error_deg": self.percentiles(),
                "first_order_sd_deg": self.first_order_sd_deg,
                "monte_carlo_sd_deg": self.monte_carlo_sd_deg,
                "linearised_p99_deg": float(np.percentile(self.linearised_max, 99)),
                "ranking": [{"parameter": n, "deg_per_deg": g, "tol_deg": t,
                             "sd_contribution_deg": c}
                            for n, g, t, c in self.ranking]}


def drive_study(drive: SynthesisResult, tolerance: float | str = "ISO2768-m",
                samples: int = 10000, seed: int = 0, *,
                leg_mm: float = DEFAULT_LEG_MM) -> DriveStudy:
    """Monte Carlo (uniform within +- tolerance on every parameter of
    :data:`DRIVE_NAMES`, independent) of the maximum error max |gamma_des -
    gamma_gen| over the Sec. 4.2 pairs (Fig. 15), beside its first-order sd
    sqrt(sum (g_i T_i)^2 / 3), g = sign(e) de/dp at the nominal's worst pair
    (valid while the tolerances do not move the worst pair: well below the
    gap between the error's peaks; compare ``linearised_max`` otherwise).
    ``tolerance``: deg on every parameter, or an ISO 2768-1 class whose
    angular deviation (Table 3) is taken for a shorter leg of ``leg_mm``.
    """
    p0 = _params(drive)
    tol = drive_tolerances(tolerance, leg_mm=leg_mm)
    samples = check_int("samples", samples, 2, MAX_SAMPLES)
    seed = check_int("seed", seed, 0, 2**63 - 1)
    e0 = drive.error
    i = int(np.argmax(np.abs(e0)))
    J = drive_partials(drive)
    g = np.sign(e0[i]) * J[i]
    rng = np.random.default_rng(seed)
    out, lin, failed = [], [], 0
    for start in range(0, samples, _CHUNK):
        m = min(_CHUNK, samples - start)
        P = p0 + rng.uniform(-1.0, 1.0, (m, p0.size)) * tol
        e, ok = drive_errors(drive, P)
        failed += int(np.sum(~ok))
        out.append(np.max(np.abs(e[ok]), axis=1))
        lin.append(np.max(np.abs(e0[None, :] + (P[ok] - p0) @ J.T), axis=1))
    mx = np.degrees(np.concatenate(out))
    if mx.size < 2:
        raise NumericalError(f"only {mx.size} of {samples} samples assemble; "
                             "allowed: a tolerance the drive survives")
    sd = float(np.degrees(math.sqrt(float(np.sum((g * tol) ** 2)) / 3.0)))
    return DriveStudy(np.degrees(tol), samples, seed,
                      float(np.degrees(np.abs(e0[i]))), i, mx, g, sd, failed,
                      np.degrees(np.concatenate(lin)))
