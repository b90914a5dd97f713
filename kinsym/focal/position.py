"""Position analysis of the focal six-bar driven by SF (Figs. 7, 10).

Frame of Fig. 7: A = (0, 0), D = (d, 0), S = (s, 0); the four-bar's B and C lie
above AD (y > 0).  Angles are counter-clockwise from the direction A -> D.
Driving SF by its angle puts F on a circle about S; P then closes the left
dyad A-P-F (circles |P| = m, |P - F| = p) and Q the right dyad D-Q-F
(|Q - D| = n, |Q - F| = q), each on one of two assembly branches
(``eps = +-1`` of :func:`kinsym.linkage.dyad_angle`).  The working branches are those
through the straight-ahead configuration, found by simulation: F is the
circle intersection that is also at distance q from Q.

Nothing here assumes the focal property: :func:`io_check` compares the
simulated six-bar against the four-bar solved on its own.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.optimize import brentq

from kinsym.angles import wrap
from kinsym.errors import InputError, NumericalError, check_interval, collect
from kinsym.fourbar.paper import DUDITA
from kinsym.linkage import assembly_margin, branch_through, dyad_angle

__all__ = [
    "STEERING_RANGE_DEG",
    "Reference",
    "reference",
    "SixBarState",
    "joints",
    "gamma_from_phi1",
    "fourbar_sigma2",
    "mobility_range",
    "io_check",
    "IOCheck",
]

#: phi1 range (deg) of Sec. 2.4.1 used for every simulation, eq. (7).
STEERING_RANGE_DEG: tuple[float, float] = tuple(DUDITA["phi1_deg"])


def _e(th):
    return np.cos(th) + 1j * np.sin(th)


def _check_sign(name: str, e: object) -> int:
    if e not in (1, -1):
        raise InputError(f"{name}={e!r} is not allowed; allowed: +1 or -1")
    return int(e)


def fourbar_sigma2(fourbar, sigma1, *, eps: int | None = None):
    """The four-bar's own output sigma2(sigma1) by exact loop closure
    (:meth:`kinsym.linkage.FourBar.sigma2`).  Returns ``(sigma2, ok)``."""
    return fourbar.sigma2(sigma1, eps=eps)


@dataclass(frozen=True)
class Reference:
    """Straight-ahead configuration and the branch signs through it.

    ``eps_f``: F from P in the left four-bar A-P-F-S (AP driving);
    ``eps_l``, ``eps_r``: P and Q from F (SF driving); ``gamma0``: angle of SF.
    """

    P: complex
    Q: complex
    F: complex
    gamma0: float
    eps_f: int
    eps_l: int
    eps_r: int
    closure_error: float  # | |F - Q| - q | of the chosen F (should be ~1e-16)


@lru_cache(maxsize=64)
def reference(sixbar) -> Reference:
    """Find the straight-ahead F by simulation and the branches through it."""
    fb = sixbar.fourbar
    P = sixbar.m * complex(math.cos(fb.sigma1_0), math.sin(fb.sigma1_0))
    Q = fb.d + sixbar.n * complex(math.cos(fb.sigma2_0), math.sin(fb.sigma2_0))
    best = None
    for eps in (1, -1):
        th, ok = dyad_angle(sixbar.s, 0.0, P.real, P.imag, sixbar.r, sixbar.p, eps)
        if not bool(ok):
            continue
        F = sixbar.s + sixbar.r * complex(math.cos(th), math.sin(th))
        err = abs(abs(F - Q) - sixbar.q)
        if best is None or err < best[0]:
            best = (err, eps, F, float(th))
    if best is None or best[0] > 1e-8 * max(1.0, sixbar.d):
        raise NumericalError(
            f"no point F at distances p, r, q from P, S, Q (best {best and best[0]}); "
            "the focal conditions failed")
    err, eps_f, F, g0 = best

    return Reference(P, Q, F, g0, eps_f, branch_through(0.0, F, sixbar.m, sixbar.p, P),
                     branch_through(fb.d, F, sixbar.n, sixbar.q, Q), err)


def _degs(values) -> str:
    """Angles for a message: '-30, -29.98 ... -22.1 deg (40 values)'."""
    v = [f"{float(a):.4g}" for a in np.atleast_1d(values)]
    shown = ", ".join(v) if len(v) <= 3 else f"{v[0]}, {v[1]} ... {v[-1]}"
    return f"{shown} deg ({len(v)} value{'s' if len(v) != 1 else ''})"


def gamma_from_phi1(sixbar, phi1_rad):
    """Rotation gamma (rad) of the driving link SF that makes phi1 the left wheel angle.

    Zero and sign: gamma = 0 in the straight-ahead configuration (phi1 = 0);
    gamma > 0 is a counter-clockwise rotation of SF in the frame of Fig. 7
    (A at the origin, D on the +x axis, B and C above AD), i.e. gamma is the
    angle of SF minus its straight-ahead angle ``reference(sixbar).gamma0``,
    wrapped to (-pi, pi].  Eq. (7) gives sigma1 = pi/2 - (beta + phi1) for
    link AP (parallel to AB); F closes the left four-bar A-P-F-S on the branch
    through straight ahead.  Vectorized over numpy arrays.

    Raises NumericalError where the left four-bar cannot assemble.
    """
    ref = reference(sixbar)
    s1 = sixbar.fourbar.sigma1(phi1_rad)
    P = sixbar.m * _e(s1)
    th, ok = dyad_angle(sixbar.s, 0.0, P.real, P.imag, sixbar.r, sixbar.p, ref.eps_f)
    if not np.all(ok):
        bad = np.degrees(np.atleast_1d(np.asarray(phi1_rad, dtype=float)
                                       + 0 * s1)[~np.atleast_1d(ok)])
        raise NumericalError(f"the six-bar cannot assemble at phi1 = {_degs(bad)}")
    g = wrap(th - ref.gamma0)
    return g if np.ndim(g) else float(g)


@dataclass(frozen=True)
class SixBarState:
    """Joint coordinates (complex arrays, x + iy) for a set of gamma values."""

    gamma: np.ndarray
    A: np.ndarray
    D: np.ndarray
    S: np.ndarray
    P: np.ndarray
    Q: np.ndarray
    F: np.ndarray
    ok: np.ndarray  # both dyads assemble

    @property
    def theta1(self) -> np.ndarray:
        """Angle of AP (compare with sigma1)."""
        return np.angle(self.P - self.A)

    @property
    def theta2(self) -> np.ndarray:
        """Angle of DQ (compare with sigma2)."""
        return np.angle(self.Q - self.D)

    def as_xy(self, i: int = 0) -> dict[str, list[float]]:
        out = {}
        for k in "ADSPQF":
            z = complex(np.atleast_1d(getattr(self, k))[i])
            out[k] = [z.real, z.imag]
        return out


def joints(sixbar, gamma, *, branch: tuple[int, int] | None = None,
           strict: bool = True) -> SixBarState:
    """Coordinates of A, D, S, P, Q, F for SF rotated by ``gamma`` (rad, see
    :func:`gamma_from_phi1`).  ``branch`` = (eps_l, eps_r), default the
    straight-ahead branches.  ``strict``: raise NumericalError where the
    linkage cannot assemble; else flag it in ``ok`` (coordinates there are
    those of the nearest dead centre).
    """
    ref = reference(sixbar)
    el, er = (ref.eps_l, ref.eps_r) if branch is None else branch
    collect([(_check_sign, "eps_l", el), (_check_sign, "eps_r", er)])
    g = np.atleast_1d(np.asarray(gamma, dtype=float))
    F = sixbar.s + sixbar.r * _e(g + ref.gamma0)
    tp, okl = dyad_angle(0.0, 0.0, F.real, F.imag, sixbar.m, sixbar.p, el)
    tq, okr = dyad_angle(sixbar.d, 0.0, F.real, F.imag, sixbar.n, sixbar.q, er)
    ok = okl & okr
    if strict and not np.all(ok):
        raise NumericalError(
            f"the six-bar cannot assemble at gamma = {_degs(np.degrees(g[~ok]))}")
    one = np.ones_like(g)
    return SixBarState(g, 0 * one + 0j, sixbar.d * one + 0j, sixbar.s * one + 0j,
                       sixbar.m * _e(tp), sixbar.d + sixbar.n * _e(tq), F, ok)


def mobility_range(sixbar, *, n: int = 3601) -> dict[str, tuple[float, float]]:
    """gamma intervals (rad) around straight ahead where each dyad assembles.

    Returns {"left": (lo, hi), "right": (lo, hi), "both": (lo, hi)}; a side
    with no dead centre in (-pi, pi] gets (-pi, pi).  Edges refined by brentq
    on :func:`assembly_margin`.
    """
    ref = reference(sixbar)

    def margin(side, g):
        F = sixbar.s + sixbar.r * _e(np.asarray(g) + ref.gamma0)
        if side == "left":
            return assembly_margin(0.0, 0.0, F.real, F.imag, sixbar.m, sixbar.p)
        return assembly_margin(sixbar.d, 0.0, F.real, F.imag, sixbar.n, sixbar.q)

    out = {}
    grid = np.linspace(-np.pi, np.pi, n)
    i0 = int(np.argmin(np.abs(grid)))
    for side in ("left", "right"):
        mg = margin(side, grid)
        if mg[i0] < 0:
            raise NumericalError(f"{side} dyad does not assemble at straight ahead")
        neg = np.flatnonzero(mg < 0)
        hi_idx, lo_idx = neg[neg > i0], neg[neg < i0]
        hi = (brentq(lambda g, sd=side: float(margin(sd, g)), grid[hi_idx[0] - 1],
                     grid[hi_idx[0]], xtol=1e-14) if hi_idx.size else np.pi)
        lo = (brentq(lambda g, sd=side: float(margin(sd, g)), grid[lo_idx[-1]],
                     grid[lo_idx[-1] + 1], xtol=1e-14) if lo_idx.size else -np.pi)
        out[side] = (float(lo), float(hi))
    out["both"] = (max(out["left"][0], out["right"][0]),
                   min(out["left"][1], out["right"][1]))
    return out


@dataclass(frozen=True)
class IOCheck:
    """Six-bar vs four-bar over the steering range, by simulation."""

    gamma: np.ndarray  # driving angles (rad), uniform grid
    theta1: np.ndarray  # six-bar AP angle
    theta2: np.ndarray  # six-bar DQ angle
    sigma2: np.ndarray  # four-bar output at sigma1 = theta1
    max_io_deviation_deg: float
    phi1_covered_deg: tuple[float, float]
    gamma_range_deg: tuple[float, float]


def io_check(sixbar, phi1_deg: tuple[float, float] | None = None, *, n: int = 801,
             branch: tuple[int, int] | None = None) -> IOCheck:
    """Drive SF over the gamma range of the steering range and compare DQ with DC.

    The gamma grid is uniform between the extreme gamma of the phi1 range
    (eq. 7); AP's simulated angle theta1 is fed to the four-bar, solved on
    its own (exact loop closure, straight-ahead branch), and its sigma2 is
    compared with the six-bar's simulated theta2.
    """
    lo, hi = phi1_deg if phi1_deg is not None else STEERING_RANGE_DEG
    check_interval("phi1_lo", lo, -90, hi)
    phis = np.radians(np.linspace(lo, hi, 2001))
    gs = gamma_from_phi1(sixbar, phis)
    g = np.linspace(gs.min(), gs.max(), n)
    st = joints(sixbar, g, branch=branch)
    s2, ok = fourbar_sigma2(sixbar.fourbar, st.theta1)
    if not np.all(ok):
        raise NumericalError("the four-bar cannot assemble over the six-bar's motion")
    dev = np.abs(wrap(st.theta2 - s2))
    phi_cov = np.degrees(np.pi / 2 - sixbar.fourbar.beta - st.theta1)
    return IOCheck(g, st.theta1, st.theta2, s2, float(np.degrees(dev.max())),
                   (float(phi_cov.min()), float(phi_cov.max())),
                   (float(np.degrees(g[0])), float(np.degrees(g[-1]))))
