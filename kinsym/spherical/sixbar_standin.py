"""STAND-IN for kinsym.focal (Sec. 3), used only while it is unavailable.

gamma, the rotation of the six-bar's driving link SF, comes from the planar
four-bar A-P-F-S of the focal six-bar (derivation Step 7): AP turns with the
steering four-bar's AB, sigma1 = pi/2 - (beta + phi1) (eq. 7), and F is on the
side of AD opposite to B (the symmetric assembly of Fig. 8 with s = d/2).
The dimensions default to the six-bar printed in Sec. 3 (an input of Sec. 4,
not a result of it). :func:`kinsym.spherical.pairs.default_gamma_source`
prefers kinsym.focal whenever it provides ``gamma_from_phi1``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from kinsym.errors import NumericalError
from kinsym.spherical import _kernels

__all__ = ["StandInSixBar", "gamma_from_phi1"]


@dataclass(frozen=True)
class StandInSixBar:
    """AP = m, PF = p, SF = r, AS = s [m]; beta [rad] of the four-bar (eq. 6)."""

    m: float = 0.1602
    p: float = 0.6056
    r: float = 0.3774
    s: float = 0.5
    beta: float = math.radians(51.86)


def _psi(sixbar: StandInSixBar, phi1: np.ndarray) -> np.ndarray:
    sig = math.pi / 2 - (sixbar.beta + phi1)
    A, B, C = _kernels.stand_in()(sig, (sixbar.m, sixbar.p, sixbar.r, sixbar.s))
    A, B, C = (np.broadcast_to(np.asarray(t, float), sig.shape) for t in (A, B, C))
    h = np.hypot(A, B)
    if np.any(np.abs(C) > h):
        raise NumericalError("stand-in six-bar cannot be assembled over the range")
    # lower assembly: F below AD (psi in (-pi, 0) at the straight course)
    return np.arctan2(B, A) - np.arccos(-C / h)


def gamma_from_phi1(sixbar: StandInSixBar, phi1) -> np.ndarray:
    """gamma(phi1) [rad]: rotation of SF from its straight-course position."""
    ph = np.asarray(phi1, dtype=float)
    return _psi(sixbar, ph) - _psi(sixbar, np.zeros(1))[0]
