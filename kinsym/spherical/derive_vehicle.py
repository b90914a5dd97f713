"""The vehicle's rotation, eqs. (31)-(32), derived (Sec. 4.1).

Fig. 2: rear axle on y = 0, front axle on y = a, kingpins at x = -b/2
(wheel 1) and x = +b/2 (wheel 2).  The axis of wheel 1, steered by phi1,
meets the rear-axle line at the turning centre x = R (eq. 31); kappa = 1/R
(eq. 32) and its inverse phi1(kappa).  Wheel 2 through the same centre gives
the steering condition of Sec. 2 (eq. 2), which is checked, not assumed.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from kinsym.derived import Derivation
from kinsym.fourbar import derive_steering
from kinsym.symbols import a, b, phi1, theta_e, theta_i

__all__ = ["kappa", "VehicleRotation", "derive", "printed_31", "printed_32"]

kappa = sp.Symbol("kappa", real=True)
_t = sp.Symbol("t", real=True)  # tan(phi1)


@dataclass(frozen=True)
class VehicleRotation(Derivation):
    """``R`` (eq. 31) and ``kappa`` (eq. 32) in (phi1, a, b); ``cot_phi2``:
    wheel 2 through the same centre; ``phi1_of_kappa``: inverse of (32)."""

    SYMBOLS = (phi1, a, b, kappa)

    R: sp.Expr
    kappa: sp.Expr
    cot_phi2: sp.Expr
    phi1_of_kappa: sp.Expr

    def _geometry(self) -> dict[str, sp.Expr]:
        return {
            "wheel-1 axis through (R, 0)": sp.tan(phi1) * (self.R + b / 2) - a,
            "kappa = 1/R": self.kappa * self.R - 1,
            "wheel-2 axis through (R, 0)": a * self.cot_phi2 - (self.R - b / 2),
            "inverse of (32)": self.kappa.subs(phi1, self.phi1_of_kappa) - kappa,
        }

    def residuals(self):
        eq2 = derive_steering.steering_condition_cot().subs(
            {sp.cot(theta_e): 1 / sp.tan(phi1), sp.cot(theta_i): self.cot_phi2})
        return {**self._geometry(), "steering condition (eq. 2)": eq2}

    def spot_residuals(self):
        # eq. (2) without solving it again: its definition, eq. (1), (b +
        # DE)/a = cot(theta_e) with DE = a cot(theta_i), in the wheels' angles
        eq1 = (b + a * self.cot_phi2) / a - 1 / sp.tan(phi1)
        return {**self._geometry(), "steering condition (eq. 1)": eq1}


def derive() -> VehicleRotation:
    X = sp.Symbol("X", real=True)
    # wheel-1 axis from (-b/2, a) to (X, 0): tan(phi1) = a / (X + b/2)
    (R,) = sp.solve(sp.Eq(sp.tan(phi1) * (X + b / 2), a), X)
    curv = sp.together(1 / R)
    (t,) = sp.solve(sp.Eq(kappa, curv.subs(sp.tan(phi1), _t)), _t)
    return VehicleRotation(R, curv, sp.expand((R - b / 2) / a), sp.atan(t))


def printed_31() -> sp.Expr:
    """Eq. (31) as printed (reference only)."""
    return a / sp.tan(phi1) - b / 2


def printed_32() -> sp.Expr:
    """Eq. (32) as printed (reference only; it equals R, see the errata)."""
    return (2 * a - b * sp.tan(phi1)) / (2 * sp.tan(phi1))
