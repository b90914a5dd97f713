"""Input-output pairs of the spherical drive (Sec. 4.2, eq. 33).

theta = kappa(phi1)/k (eq. 33, steering-wheel rotation, rad) and gamma = the
rotation of the six-bar's driving link SF that produces phi1 (Sec. 3). gamma's
sign is normalised to increase with phi1, so gamma(theta) rises (Fig. 14).

Assumptions (the paper leaves them open):
- "40 equally spaced pairs": equally spaced in theta over [theta(phi1^a),
  theta(phi1^b)] (default), or in phi1 (``spacing="phi1"``, as in Sec. 2.4.1).
- Pairing with eq. (34): its total angles are Th = theta0 + sense*theta and
  Ga = gamma0 + gamma, with sense = -1 by default (the steering-wheel angle
  of (33) measured about the input axis opposite to the positive sense of
  eq. (34)'s derivation). The notebook compares all four sign choices.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from kinsym.errors import InputError, check_int, check_positive
from kinsym.focal import gamma_from_phi1, paper_example
from kinsym.spherical.vehicle import (
    K_PAPER,
    PHI1_RANGE_DEG,
    Vehicle,
    curvature,
    phi1_from_curvature,
)

__all__ = ["IOPairs", "io_pairs", "default_gamma_source",
           "transmission_ratio", "K_PAPER"]


def default_gamma_source() -> tuple[str, Callable[[np.ndarray], np.ndarray]]:
    """(name, gamma(phi1)): the driving-link rotation of kinsym.focal's six-bar."""
    six = paper_example()
    return "kinsym.focal.paper_example()", lambda ph: gamma_from_phi1(six, ph)


@dataclass(frozen=True)
class IOPairs:
    """n pairs (rad): phi1, kappa [1/m], theta, gamma; plus their provenance."""

    phi1: np.ndarray
    kappa: np.ndarray
    theta: np.ndarray
    gamma: np.ndarray
    k: float
    sense: int
    spacing: str
    vehicle: Vehicle
    source: str = ""
    meta: dict = field(default_factory=dict)

    @property
    def n(self) -> int:
        return int(self.theta.size)

    def total_input(self, theta0: float) -> np.ndarray:
        """Th = theta0 + sense*theta [rad] (eq. 34's input angle)."""
        return theta0 + self.sense * self.theta

    def total_output(self, gamma0: float) -> np.ndarray:
        """Ga = gamma0 + gamma [rad] (eq. 34's output angle)."""
        return gamma0 + self.gamma


def io_pairs(n: int = 40, k: float = K_PAPER, *, spacing: str = "theta",
             sense: int = -1, vehicle: Vehicle | None = None,
             gamma_of_phi1: Callable[[np.ndarray], np.ndarray] | None = None,
             phi1_range_deg: tuple[float, float] = PHI1_RANGE_DEG) -> IOPairs:
    """The n input-output pairs of Sec. 4.2 (eq. 33 plus the six-bar's gamma)."""
    n = check_int("n", n, 2, 100000)
    k = check_positive("k", k)
    if spacing not in ("theta", "phi1"):
        raise InputError(
            f"spacing={spacing!r} is not allowed; allowed: 'theta', 'phi1'")
    if sense not in (1, -1):
        raise InputError(f"sense={sense!r} is not allowed; allowed: 1 or -1")
    v = vehicle or Vehicle()
    lo, hi = (math.radians(t) for t in phi1_range_deg)
    if not -math.pi / 2 < lo < hi < math.pi / 2:
        raise InputError(f"phi1_range_deg={phi1_range_deg!r} is out of range; "
                         "allowed: -90 < lo < hi < 90")
    if spacing == "theta":
        ka, kb = curvature(np.array([lo, hi]), v)
        theta = np.linspace(ka / k, kb / k, n)
        kap = k * theta
        ph = phi1_from_curvature(kap, v)
    else:
        ph = np.linspace(lo, hi, n)
        kap = curvature(ph, v)
        theta = kap / k
    if gamma_of_phi1 is None:
        source, gamma_of_phi1 = default_gamma_source()
    else:
        source = "user"
    gam = np.asarray(gamma_of_phi1(ph), dtype=float)
    if gam[-1] < gam[0]:  # normalise the sign: gamma increases with phi1
        gam = -gam
    if not np.all(np.isfinite(gam)):
        raise InputError("gamma_of_phi1 returned non-finite values over the range")
    return IOPairs(ph, kap, theta, gam, k, sense, spacing, v, source)


def transmission_ratio(pairs: IOPairs) -> np.ndarray:
    """d theta / d gamma along the pairs (target 2 for a 2:1 reduction)."""
    return np.gradient(pairs.theta, pairs.gamma)
