"""Sec. 4's derivation as one validated object (cached on disk).

:func:`derivation` returns a :class:`SphericalDerivation` whose steps come
from :mod:`~kinsym.spherical.derive_vehicle` (eqs. 31-32),
:mod:`~kinsym.spherical.derive_io` (eq. 34 from the unit vectors, its planar
limit, position form, mobility, inversion and regressors of eqs. 35-36) and
:mod:`~kinsym.spherical.derive_transmission`.  It is validated once, whether
it was derived or loaded; its results are read by name, e.g.
``derivation().io.k`` (k1..k4 of eq. 34).  The printed forms are references
for comparison only.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from functools import cache

import sympy as sp

from kinsym import symbols
from kinsym.derived import Derivation, load
from kinsym.fourbar import derive_freudenstein, derive_steering
from kinsym.spherical import derive_io, derive_transmission, derive_vehicle
from kinsym.spherical.derive_io import (
    Ga,
    Th,
    alpha1,
    alpha2,
    alpha3,
    alpha4,
    eps,
    k1,
    k2,
    k3,
    k4,
    printed_34,
    printed_k,
    x_,
)
from kinsym.spherical.derive_vehicle import kappa

__all__ = [
    "alpha1", "alpha2", "alpha3", "alpha4", "k1", "k2", "k3", "k4", "Th", "Ga",
    "kappa", "eps", "x_", "SphericalDerivation", "derivation", "printed_k",
    "printed_34",
]


@dataclass(frozen=True)
class SphericalDerivation(Derivation):
    """Sec. 4 derived, step by step (each step validates itself)."""

    vehicle: derive_vehicle.VehicleRotation
    io: derive_io.IOEquation
    position: derive_io.PositionForm
    mobility: derive_io.Mobility
    inversion: derive_io.Inversion
    regressors: derive_io.Regressors
    transmission: derive_transmission.Transmission

    def residuals(self):
        F = self.io.F
        return {"steps share eq. (34)": (self.position.F - sp.expand(F),
                                         self.regressors.F - F) == (0, 0),
                "inversion uses the k's of (34)": self.inversion.k == self.io.k}


def _derive() -> SphericalDerivation:
    io = derive_io.derive_io()
    pos = derive_io.derive_position(io)
    return SphericalDerivation(
        derive_vehicle.derive(), io, pos, derive_io.derive_mobility(pos),
        derive_io.derive_inversion(io), derive_io.derive_regressors(io),
        derive_transmission.derive())


@cache
def derivation() -> SphericalDerivation:
    """The validated Sec. 4 derivation (from the disk cache when warm)."""
    return load(SphericalDerivation, "spherical", _derive,
                (symbols, derive_steering, derive_freudenstein, derive_vehicle,
                 derive_io, derive_transmission, sys.modules[__name__]))

