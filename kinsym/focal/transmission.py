"""Transmission angles and quality of the focal six-bar, eq. (30) (Figs. 10, 11).

SF drives two four-bars, A-P-F-S (left) and D-Q-F-S (right).  The
transmission angles are mu_l = angle FPA and mu_r = angle FQD (in [0, pi]),
and the transmission quality (eq. 30) is the mean of sin^2 over the driving
range of gamma, Q = 1/(gamma1 - gamma2) int sin^2(mu) dgamma, evaluated by
Gauss-Legendre quadrature.  The range of gamma is the one that covers the
steering range of phi1 (eq. 7); Sec. 3.3's integration limits pi - gamma_i
are a shift of the same interval.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinsym.errors import InputError, NumericalError, check_int
from kinsym.focal.general import GeneralFocal, general_joints
from kinsym.focal.position import STEERING_RANGE_DEG, gamma_from_phi1, joints
from kinsym.focal.synthesis import FocalSixBar, synthesize
from kinsym.linkage import FourBar

__all__ = [
    "transmission_angles",
    "general_transmission_angles",
    "gamma_range",
    "quality",
    "general_quality",
    "QualityCurve",
    "quality_curve",
]


def _angle_at(vertex, x, y):
    """Unsigned angle x-vertex-y in [0, pi]."""
    return np.abs(np.angle((y - vertex) / (x - vertex)))


def transmission_angles(sixbar: FocalSixBar, gamma):
    """(mu_l, mu_r) in rad: angle FPA and angle FQD at SF rotation ``gamma``."""
    st = joints(sixbar, gamma)
    return _angle_at(st.P, st.F, st.A), _angle_at(st.Q, st.F, st.D)


def general_transmission_angles(gf: GeneralFocal, gamma):
    """(mu_l, mu_r) of the general form: angle F'P'A and angle F''Q'D."""
    J = general_joints(gf, gamma)
    return _angle_at(J["P'"], J["F'"], J["A"]), _angle_at(J["Q'"], J["F''"], J["D"])


def gamma_range(sixbar: FocalSixBar, phi1_deg=None) -> tuple[float, float]:
    """(gamma_lo, gamma_hi) in rad swept over the phi1 range (deg)."""
    lo, hi = phi1_deg if phi1_deg is not None else STEERING_RANGE_DEG
    g = gamma_from_phi1(sixbar, np.radians(np.linspace(lo, hi, 2001)))
    return float(g.min()), float(g.max())


def _mean_sin2(angles_fn, g_lo, g_hi, n):
    x, w = np.polynomial.legendre.leggauss(n)
    g = 0.5 * (g_hi - g_lo) * x + 0.5 * (g_hi + g_lo)
    ml, mr = angles_fn(g)
    return float(0.5 * w @ np.sin(ml) ** 2), float(0.5 * w @ np.sin(mr) ** 2)


def quality(sixbar: FocalSixBar, phi1_deg=None, *, n: int = 64) -> tuple[float, float]:
    """Eq. (30): (Q_l, Q_r) over the gamma range of the steering range."""
    n = check_int("n", n, 4, 2000)
    lo, hi = gamma_range(sixbar, phi1_deg)
    return _mean_sin2(lambda g: transmission_angles(sixbar, g), lo, hi, n)


def general_quality(gf: GeneralFocal, phi1_deg=None, *, n: int = 64):
    """Eq. (30) for the general form (same gamma range as its base)."""
    lo, hi = gamma_range(gf.base, phi1_deg)
    return _mean_sin2(lambda g: general_transmission_angles(gf, g), lo, hi, n)


@dataclass(frozen=True)
class QualityCurve:
    """Q_l(s), Q_r(s) (Fig. 11); ``ok`` False where no six-bar exists or it
    cannot assemble over the range (there Q is reported as 0.0, flagged)."""

    s: np.ndarray
    Q_l: np.ndarray
    Q_r: np.ndarray
    ok: np.ndarray
    lambda_: np.ndarray

    def argmax(self) -> int:
        Q = np.where(self.ok, np.minimum(self.Q_l, self.Q_r), -1.0)
        return int(np.argmax(Q))


def quality_curve(fourbar: FourBar, s_values, *, root="short", phi1_deg=None,
                  n: int = 64) -> QualityCurve:
    """Q_l and Q_r against s (Fig. 11) for the six-bars of one four-bar."""
    s = np.asarray(s_values, dtype=float)
    Ql, Qr, ok, lam = (np.zeros_like(s) for _ in range(4))
    for i, si in enumerate(s):
        try:
            sb = synthesize(fourbar, float(si), root=root)
            Ql[i], Qr[i] = quality(sb, phi1_deg, n=n)
            lam[i], ok[i] = sb.lambda_, 1.0
        except (InputError, NumericalError):
            pass
    return QualityCurve(s, Ql, Qr, ok.astype(bool), lam)
