"""Symmetric rack-and-pinion steering with central take-off (beyond the paper).

Layers: derive (sympy: loop equations, the rack travel eliminated, the
design-error polynomial, its cognate family and gauge) -> derivation
(validated, cached) -> kernels (lambdify) -> simulate, lsq (proven critical
points of the normalised least-squares problem), optimum (constrained
minimax, the family in the box) -> api.
"""

from kinsym.rack.api import RackAndPinion, family, hardpoints, rack_and_pinion
from kinsym.rack.lsq import CriticalPoint, CriticalSet, ackermann, critical_points
from kinsym.rack.optimum import DEFAULT_BOX, Box, LocalOptimum
from kinsym.rack.simulate import Motion, errors_many, simulate, simulate_many

__all__ = ["Box", "CriticalPoint", "CriticalSet", "DEFAULT_BOX", "LocalOptimum",
           "Motion", "RackAndPinion", "ackermann", "critical_points", "errors_many",
           "family", "hardpoints", "rack_and_pinion", "simulate", "simulate_many"]
