"""Least-squares synthesis of the spherical drive, eqs. (35)-(36).

With alpha1, theta0 and gamma0 fixed, eq. (34) is linear in (k1, k2, k4)
(derivation.regressors), so z = 1/2 sum F_i^2 is minimised by one linear
least-squares solve; alpha2, alpha3, alpha4 follow from derivation.inverse_k.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from kinsym.errors import NumericalError, check_interval, collect
from kinsym.spherical.kernels import kernels
from kinsym.spherical.mobility import Mobility, full_rotation, mobility
from kinsym.spherical.pairs import IOPairs, io_pairs
from kinsym.spherical.position import track_branch, wrap

__all__ = ["SphericalLinkage", "SynthesisResult", "alphas_from_k",
           "least_squares_k", "transmission_quality", "structural_error",
           "evaluate", "synthesize"]


@dataclass(frozen=True)
class SphericalLinkage:
    """Arcs alpha1..alpha4 (fixed, input, coupler, output) and offsets [rad]."""

    alpha1: float
    alpha2: float
    alpha3: float
    alpha4: float
    theta0: float
    gamma0: float

    @property
    def alphas(self) -> tuple[float, float, float, float]:
        return (self.alpha1, self.alpha2, self.alpha3, self.alpha4)

    @property
    def k(self) -> tuple[float, float, float, float]:
        """(k1, k2, k3, k4) of eq. (34)."""
        return tuple(float(v) for v in kernels().k_of_alpha(*self.alphas))


def alphas_from_k(k1: float, k2: float, k4: float, alpha1: float):
    """(alpha2, alpha3, alpha4) [rad] in (0, pi); NumericalError if no real alpha3."""
    a2, a4, c3 = (float(v) for v in kernels().inverse((k1, k2, k4), alpha1))
    if abs(c3) > 1:
        raise NumericalError(
            f"no real alpha3: cos(alpha3) = {c3:.6g} is outside [-1, 1]")
    return a2, math.acos(c3), a4


def least_squares_k(pairs: IOPairs, theta0: float, gamma0: float,
                    alpha1: float) -> tuple[np.ndarray, float]:
    """(k1, k2, k4) minimising z of eq. (35) and z itself."""
    Th, Ga = pairs.total_input(theta0), pairs.total_output(gamma0)
    p1, p2, p4, b0 = kernels().regressors((Th, Ga), math.cos(alpha1))
    Phi = np.column_stack([np.broadcast_to(p, Th.shape) for p in (p1, p2, p4)])
    sol, *_ = np.linalg.lstsq(Phi, b0, rcond=None)
    res = Phi @ sol - b0
    return sol, 0.5 * float(res @ res)


def transmission_quality(linkage: SphericalLinkage, Th_a: float, Th_b: float) -> float:
    """Mean of sin^2(mu) over Th in [Th_a, Th_b] (closed form, derivation Step 6),
    mu = transmission angle at the coupler-output joint (cf. eq. 30)."""
    return float(kernels().quality((Th_a, Th_b), linkage.alphas))


def structural_error(linkage: SphericalLinkage, pairs: IOPairs) -> np.ndarray:
    """gamma_des - gamma_gen [rad] on the branch through the desired outputs."""
    Th = pairs.total_input(linkage.theta0)
    Ga_des = pairs.total_output(linkage.gamma0)
    return wrap(Ga_des - track_branch(Th, linkage.k, Ga_des))


@dataclass(frozen=True)
class SynthesisResult:
    """A synthesised drive, its errors (rad), quality and mobility."""

    linkage: SphericalLinkage
    z: float
    error: np.ndarray
    quality: float
    mobility: Mobility
    input_full_turn: bool
    output_full_turn: bool
    pairs: IOPairs

    @property
    def max_error_deg(self) -> float:
        return float(np.degrees(np.max(np.abs(self.error))))

    @property
    def rms_error_deg(self) -> float:
        return float(np.degrees(np.sqrt(np.mean(self.error**2))))

    def to_dict(self) -> dict:
        L = self.linkage
        k = L.k
        return {
            **{f"k{i + 1}": k[i] for i in range(4)},
            **{f"alpha{i + 1}": math.degrees(a) for i, a in enumerate(L.alphas)},
            "theta0": math.degrees(L.theta0), "gamma0": math.degrees(L.gamma0),
            "transmission_quality": self.quality,
            "input_is_crank": self.mobility.input_is_crank,
            "output_is_crank": self.mobility.output_is_crank,
            "max_error_deg": self.max_error_deg, "rms_error_deg": self.rms_error_deg,
            "z": self.z, "n": self.pairs.n, "spacing": self.pairs.spacing,
            "gamma_source": self.pairs.source,
        }


def evaluate(linkage: SphericalLinkage, pairs: IOPairs) -> SynthesisResult:
    """Errors, quality and mobility of a given linkage on the given pairs."""
    k = linkage.k
    Th = pairs.total_input(linkage.theta0)
    F = kernels().F((Th, pairs.total_output(linkage.gamma0)), k)
    q = transmission_quality(linkage, float(Th.min()), float(Th.max()))
    return SynthesisResult(
        linkage, 0.5 * float(np.sum(np.asarray(F) ** 2)),
        structural_error(linkage, pairs), q, mobility(k),
        full_rotation(k, "input"), full_rotation(k, "output"), pairs)


def synthesize(theta0_deg: float = 50.0, gamma0_deg: float = -80.0,
               alpha1_deg: float = 45.0, pairs: IOPairs | None = None
               ) -> SynthesisResult:
    """Table 2: the least-squares drive (35)-(36) for given offsets [deg]."""
    t0, g0, a1 = collect([
        (check_interval, "theta0", theta0_deg, -360.0, 360.0),
        (check_interval, "gamma0", gamma0_deg, -360.0, 360.0),
        (check_interval, "alpha1", alpha1_deg, 0.0, 180.0),
    ])
    pairs = pairs or io_pairs()
    t0, g0, a1 = (math.radians(v) for v in (t0, g0, a1))
    (k1, _k2, k4), _ = least_squares_k(pairs, t0, g0, a1)
    a2, a3, a4 = alphas_from_k(k1, _k2, k4, a1)
    return evaluate(SphericalLinkage(a1, a2, a3, a4, t0, g0), pairs)
