"""Position analysis of the spherical four-bar from eq. (34) (derivation Step 5).

Given the input Th, eq. (34) reads A cos(Ga) + B sin(Ga) + C = 0, whence the
two branches Ga = atan2(B, A) +- arccos(-C / hypot(A, B)); likewise for the
input given the output. Where the discriminant A^2 + B^2 - C^2 < 0 the
linkage cannot be assembled: flagged, never NaN.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinsym.angles import wrap
from kinsym.errors import NumericalError
from kinsym.spherical.kernels import kernels

__all__ = ["Branches", "output_angles", "input_angles", "io_residual", "track_branch",
           "wrap"]


@dataclass(frozen=True)
class Branches:
    """plus/minus roots [rad], discriminant, and where it is real (``ok``)."""

    plus: np.ndarray
    minus: np.ndarray
    discriminant: np.ndarray

    @property
    def ok(self) -> np.ndarray:
        return self.discriminant >= 0

    def require(self) -> Branches:
        if not np.all(self.ok):
            raise NumericalError(
                f"linkage cannot be assembled at {int(np.sum(~self.ok))} of "
                f"{self.ok.size} configurations (discriminant < 0)")
        return self


def _solve(A, B, C, shape) -> Branches:
    A, B, C = (np.broadcast_to(np.asarray(t, float), shape) for t in (A, B, C))
    h = np.hypot(A, B)
    disc = A**2 + B**2 - C**2
    base = np.arctan2(B, A)
    with np.errstate(invalid="ignore", divide="ignore"):
        w = np.arccos(np.clip(-C / np.where(h > 0, h, 1.0), -1.0, 1.0))
    w = np.where(disc >= 0, w, 0.0)  # unassemblable: flagged via discriminant
    return Branches(wrap(base + w), wrap(base - w), disc)


def output_angles(Th, k) -> Branches:
    """Both output branches Ga(Th) [rad] of eq. (34) for k = (k1, k2, k3, k4)."""
    Th = np.asarray(Th, dtype=float)
    A, B, C = kernels().out(Th, tuple(k))
    return _solve(A, B, C, Th.shape)


def input_angles(Ga, k) -> Branches:
    """Both input branches Th(Ga) [rad] of eq. (34)."""
    Ga = np.asarray(Ga, dtype=float)
    A, B, C = kernels().inp(Ga, tuple(k))
    return _solve(A, B, C, Ga.shape)


def io_residual(Th, Ga, k) -> np.ndarray:
    """F(Th, Ga) of eq. (34)."""
    return np.asarray(kernels().F((Th, Ga), tuple(k)), dtype=float)


def track_branch(Th, k, Ga_ref) -> np.ndarray:
    """The branch closest (in wrapped angle) to the reference outputs Ga_ref."""
    br = output_angles(Th, k).require()
    ep = np.abs(wrap(br.plus - Ga_ref))
    em = np.abs(wrap(br.minus - Ga_ref))
    if np.sum(ep**2) <= np.sum(em**2):
        return br.plus
    return br.minus

