"""The general focal six-bar, eqs. (21)-(29) (Fig. 9).

A spiral similarity about A (stretch ``mu_g``, rotation ``varphi1``) maps the
left four-bar APFS to AP'F'S' (eqs. 22, 24-26); the one about D (factor
``nu e^{i varphi2}``) maps DQFS to DQ'F''S' (eqs. 27-29) and must send S to
the same S', which fixes nu and varphi2 (:mod:`kinsym.focal.derive_general`).
Eq. (23)'s "BQFS ~ BQ'F''S'" is read with B = D (the right pivot): see the errata.
The driving link becomes the ternary link S'F'F''.

``mu_g`` is the paper's second use of the letter mu (eq. 21), unrelated to
mu = s/(d - s) of eq. (19b); angles are counter-clockwise in the frame of
Fig. 7, so the paper's "varphi1 = varphi2 = 30 deg" is varphi1 = 30 deg,
varphi2 = -30 deg here (mirror senses).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from kinsym.angles import wrap
from kinsym.errors import NumericalError, check_finite, check_positive
from kinsym.focal.kernels import kernels
from kinsym.focal.position import (
    STEERING_RANGE_DEG,
    _e,
    gamma_from_phi1,
    joints,
    reference,
)
from kinsym.focal.synthesis import FocalSixBar
from kinsym.linkage import branch_through, dyad_angle

__all__ = [
    "GeneralFocal",
    "generalize",
    "equilateral_example",
    "general_joints",
    "general_io_check",
]


@dataclass(frozen=True)
class GeneralFocal:
    """General focal six-bar AP'F'S' + DQ'F''S' with ternary link S'F'F''.

    Straight-ahead points (complex): S1 = S', P1 = P', F1 = F', Q1 = Q',
    F2 = F''.  ``nu``, ``varphi2`` from eq. (27) and the common S'.
    """

    base: FocalSixBar
    mu_g: float
    varphi1: float
    nu: float
    varphi2: float
    S1: complex
    P1: complex
    F1: complex
    Q1: complex
    F2: complex

    def lengths(self) -> dict[str, float]:
        """Link lengths AP', P'F', DQ', Q'F'', S'F', S'F'', F'F''."""
        return {"AP'": abs(self.P1), "P'F'": abs(self.F1 - self.P1),
                "DQ'": abs(self.Q1 - self.base.d), "Q'F''": abs(self.F2 - self.Q1),
                "S'F'": abs(self.F1 - self.S1), "S'F''": abs(self.F2 - self.S1),
                "F'F''": abs(self.F2 - self.F1)}


def generalize(sixbar: FocalSixBar, mu_g: float, varphi1_rad: float) -> GeneralFocal:
    """Eqs. (22)-(29) applied to the straight-ahead configuration of ``sixbar``."""
    mu_g = check_positive("mu_g", mu_g)
    varphi1_rad = check_finite("varphi1", varphi1_rad)
    ref = reference(sixbar)
    z1 = mu_g * complex(math.cos(varphi1_rad), math.sin(varphi1_rad))
    z2 = complex(kernels().z2(mu_g, varphi1_rad, sixbar.s, sixbar.d))
    d = sixbar.d
    S1 = z1 * sixbar.s
    if abs((d + z2 * (sixbar.s - d)) - S1) > 1e-12 * max(1.0, d):
        raise NumericalError("the two similarities do not share S'")
    phi2 = math.atan2(z2.imag, z2.real)
    return GeneralFocal(sixbar, mu_g, varphi1_rad, abs(z2), phi2, S1, z1 * ref.P,
                        z1 * ref.F, d + z2 * (ref.Q - d), d + z2 * (ref.F - d))


def equilateral_example(sixbar: FocalSixBar) -> GeneralFocal:
    """Sec. 3.2's example: S' on the perpendicular bisector of AD and
    S'F' = S'F'' = F'F'' (needs s = d/2): varphi1 = 30 deg, mu_g = 1/cos(30 deg)
    (derived in :mod:`kinsym.focal.derive_general`)."""
    if not math.isclose(sixbar.s, sixbar.d / 2, rel_tol=1e-12):
        raise NumericalError("the equilateral example needs s = d/2")
    K = kernels()
    ph = K.equilateral_varphi1
    return generalize(sixbar, float(K.equilateral_mu(ph)), ph)


def general_joints(gf: GeneralFocal, gamma) -> dict[str, np.ndarray]:
    """Joints of the general form with S'F'F'' rotated by ``gamma`` (rad) from
    straight ahead (counter-clockwise).  Raises NumericalError where it cannot
    assemble."""
    d = gf.base.d
    lP, kP = abs(gf.P1), abs(gf.F1 - gf.P1)
    lQ, kQ = abs(gf.Q1 - d), abs(gf.F2 - gf.Q1)
    el = branch_through(0.0, gf.F1, lP, kP, gf.P1)
    er = branch_through(d, gf.F2, lQ, kQ, gf.Q1)
    g = np.atleast_1d(np.asarray(gamma, dtype=float))
    rot = _e(g)
    F1 = gf.S1 + (gf.F1 - gf.S1) * rot
    F2 = gf.S1 + (gf.F2 - gf.S1) * rot
    tp, okl = dyad_angle(0.0, 0.0, F1.real, F1.imag, lP, kP, el)
    tq, okr = dyad_angle(d, 0.0, F2.real, F2.imag, lQ, kQ, er)
    if not np.all(okl & okr):
        raise NumericalError("the general six-bar cannot assemble over this gamma")
    return {"A": 0 * g + 0j, "D": d + 0 * g + 0j, "S'": gf.S1 + 0 * g,
            "P'": lP * _e(tp), "F'": F1, "F''": F2, "Q'": d + lQ * _e(tq)}


def general_io_check(gf: GeneralFocal, phi1_deg: tuple[float, float] | None = None,
                     *, n: int = 801) -> float:
    """Max deviation (deg) of the general form's DQ' displacement from the
    four-bar's DC displacement, at the same AP'/AB displacement, by simulation
    over the gamma range of the steering range."""
    lo, hi = phi1_deg if phi1_deg is not None else STEERING_RANGE_DEG
    sb = gf.base
    gs = gamma_from_phi1(sb, np.radians(np.linspace(lo, hi, 2001)))
    g = np.linspace(gs.min(), gs.max(), n)
    J = general_joints(gf, g)
    fb = sb.fourbar
    d1 = np.angle(J["P'"]) - np.angle(gf.P1)  # displacement of AP'
    d2 = np.angle(J["Q'"] - sb.d) - np.angle(gf.Q1 - sb.d)
    s2, ok = fb.sigma2(fb.sigma1_0 + d1)
    if not np.all(ok):
        raise NumericalError("the four-bar cannot assemble over the general motion")
    dev = np.abs(wrap(d2 - (s2 - fb.sigma2_0)))
    # the driving rotation is the base six-bar's: same gamma, same AP angle
    base = joints(sb, g)
    dev1 = np.abs(wrap(d1 - (base.theta1 - fb.sigma1_0)))
    return float(np.degrees(max(dev.max(), dev1.max())))
