"""Readings of the spherical drive's transmission quality (Sec. 4.3).

The paper prints 0.9642 (Table 2) and 0.7689 (Table 3) without a formula.
kinsym's design figure, :func:`kinsym.spherical.transmission_quality`, is the
mean of sin^2(mu) over the input range, mu being the transmission angle at
the coupler-output joint V of the linkage that satisfies eq. (34) (the
analogue of eq. (30)). This module evaluates that reading a second way, from
the joint axes themselves, next to the alternatives a reader might have
used, so that the comparison can be scripted:

- ``mu_V_dtheta``: mean of sin^2(mu_V) over the input angle (kinsym's reading);
- ``mu_V_dgamma``: the same, weighted by the output rotation dgamma;
- ``mu_U_dtheta``: the angle at the input-coupler joint U instead of V;
- ``pi_minus_theta_dtheta``: the input angle replaced by pi - Theta in the
  diagonal U-W (a sign slip), mean over the input angle;
- ``pi_minus_theta_dgamma``: the same slip, weighted by dgamma.

Axes (derivation Step 3): T = z, W = R_y(alpha1) z, U = R_z(Theta) R_y(alpha2) z,
V = R_y(alpha1) R_z(Gamma) R_y(alpha4) z, Theta and Gamma the total angles.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np

from kinsym.derived import kernel
from kinsym.errors import NumericalError
from kinsym.spherical import derive_io
from kinsym.spherical.position import track_branch
from kinsym.spherical.synthesis import (
    SphericalLinkage,
    SynthesisResult,
    transmission_quality,
)

__all__ = ["CONVENTIONS", "PRIMARY", "axes", "angle_at", "alternatives",
           "mean_sin2_at_V", "slip_evidence"]

PRIMARY = "mu_V_dtheta"
CONVENTIONS = {
    "mu_V_dtheta": "mean of sin^2(mu) over the input angle, mu at the "
                   "coupler-output joint V of the linkage of eq. (34)",
    "mu_V_dgamma": "mean of sin^2(mu_V) weighted by the output rotation dgamma",
    "mu_U_dtheta": "mean of sin^2 of the angle at the input-coupler joint U",
    "pi_minus_theta_dtheta": "input angle replaced by pi - Theta in the diagonal "
                             "U-W (sign slip), mean over the input angle",
    "pi_minus_theta_dgamma": "the same sign slip, weighted by dgamma",
}
N_DENSE = 2001  # uniform grid over the input range for the dgamma weighting


@cache
def _axes_kernel():
    """The derived joint axes (derivation Step 1) as one kernel:
    ((Th, Ga), alphas) -> the 12 components of T, W, U, V."""
    d = derive_io
    uv = d.unit_vectors()
    return kernel(((d.Th, d.Ga), d.ALPHAS),
                  [c for name in ("eT", "eW", "u", "v") for c in uv[name]])


def axes(linkage: SphericalLinkage, Th, Ga) -> dict[str, np.ndarray]:
    """Unit joint axes T, U, V, W [shape (..., 3)] at total angles Th, Ga [rad]."""
    Th, Ga = np.broadcast_arrays(np.asarray(Th, float), np.asarray(Ga, float))
    comps = [np.broadcast_to(c, Th.shape)
             for c in _axes_kernel()((Th, Ga), tuple(linkage.alphas))]
    t, w, u, v = (np.stack(comps[i:i + 3], -1) for i in range(0, 12, 3))
    return {"T": t, "U": u, "V": v, "W": w}


def angle_at(p: np.ndarray, q: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Angle [rad, 0..pi] at vertex p between the great arcs p-q and p-r."""
    tq = q - np.sum(q * p, -1, keepdims=True) * p
    tr = r - np.sum(r * p, -1, keepdims=True) * p
    c = np.sum(tq * tr, -1) / (np.linalg.norm(tq, axis=-1)
                               * np.linalg.norm(tr, axis=-1))
    return np.arccos(np.clip(c, -1.0, 1.0))


def _motion(result: SynthesisResult, n: int):
    """Dense input angles over the pairs' range and the generated outputs."""
    L, pairs = result.linkage, result.pairs
    Th = pairs.total_input(L.theta0)
    Ga_des = pairs.total_output(L.gamma0)
    order = np.argsort(Th)
    Thd = np.linspace(float(Th.min()), float(Th.max()), n)
    Ga_ref = np.interp(Thd, Th[order], np.unwrap(Ga_des[order]))
    return Thd, track_branch(Thd, L.k, Ga_ref)


def _slip_sin2(linkage: SphericalLinkage, Th) -> np.ndarray:
    """sin^2 of the angle at V computed from the diagonal U-W at pi - Th."""
    _, _, a3, a4 = linkage.alphas
    ax = axes(linkage, math.pi - np.asarray(Th), 0.0)
    uw = np.sum(ax["U"] * ax["W"], -1)
    cos_mu = (uw - math.cos(a3) * math.cos(a4)) / (math.sin(a3) * math.sin(a4))
    return 1.0 - cos_mu**2


def _mean(y: np.ndarray, x: np.ndarray) -> float:
    return float(np.trapezoid(y, x) / (x[-1] - x[0]))


def alternatives(result: SynthesisResult, n: int = N_DENSE) -> dict[str, float]:
    """Every reading of :data:`CONVENTIONS` for a synthesised drive.

    ``mu_V_dtheta`` is ``result.quality`` (the closed form); the readings
    that need the motion are left out where the linkage cannot follow the
    whole input range (never NaN).
    """
    L = result.linkage
    Th = result.pairs.total_input(L.theta0)
    out = {"mu_V_dtheta": float(result.quality),
           "pi_minus_theta_dtheta": transmission_quality(
               L, math.pi - float(Th.max()), math.pi - float(Th.min()))}
    try:
        Thd, Gad = _motion(result, n)
    except NumericalError:
        return out
    ax = axes(L, Thd, Gad)
    sin2_V = np.sin(angle_at(ax["V"], ax["U"], ax["W"])) ** 2
    sin2_U = np.sin(angle_at(ax["U"], ax["V"], ax["T"])) ** 2
    Gu = np.unwrap(Gad)
    out.update({"mu_V_dgamma": _mean(sin2_V, Gu), "mu_U_dtheta": _mean(sin2_U, Thd),
                "pi_minus_theta_dgamma": _mean(_slip_sin2(L, Thd), Gu)})
    return {k: out[k] for k in CONVENTIONS if k in out}


def mean_sin2_at_V(result: SynthesisResult, n: int = N_DENSE) -> float:
    """kinsym's reading from the joint axes (second path to the closed form)."""
    Thd, Gad = _motion(result, n)
    ax = axes(result.linkage, Thd, Gad)
    return _mean(np.sin(angle_at(ax["V"], ax["U"], ax["W"])) ** 2, Thd)


def slip_evidence(result: SynthesisResult, n: int = N_DENSE) -> dict[str, float]:
    """Why pi - Theta is not the geometry of eq. (34), in numbers.

    - ``closure``: max |u.v - cos(alpha3)| on the motion of eq. (34) (zero:
      the axes above are that linkage);
    - ``diagonal_deg``: max difference between the arc U-W of that motion and
      the arc U-W the slip uses;
    - ``mirror_quality``: the quality of the mirror linkage (fixed axis W at
      -alpha1), equal to the slip's value;
    - ``mirror_residual``: max |F| of eq. (34) with k2, k4 negated (the mirror
      linkage's equation) on the motion of eq. (34): it is not that motion.
    """
    L = result.linkage
    Thd, Gad = _motion(result, n)
    ax = axes(L, Thd, Gad)
    closure = np.sum(ax["U"] * ax["V"], -1) - math.cos(L.alpha3)
    slip = axes(L, math.pi - Thd, Gad)
    arc = np.arccos(np.clip(np.sum(ax["U"] * ax["W"], -1), -1, 1))
    arc_slip = np.arccos(np.clip(np.sum(slip["U"] * slip["W"], -1), -1, 1))
    mirror = SphericalLinkage(-L.alpha1, L.alpha2, L.alpha3, L.alpha4, L.theta0,
                              L.gamma0)
    q_mirror = transmission_quality(mirror, float(Thd[0]), float(Thd[-1]))
    k1, k2, k3, k4 = L.k
    F = (k1 - k2 * np.cos(Thd) + k3 * np.cos(Thd) * np.cos(Gad)
         + k4 * np.cos(Gad) + np.sin(Gad) * np.sin(Thd))
    return {"closure": float(np.max(np.abs(closure))),
            "diagonal_deg": float(np.degrees(np.max(np.abs(arc - arc_slip)))),
            "mirror_quality": float(q_mirror),
            "mirror_residual": float(np.max(np.abs(F)))}
