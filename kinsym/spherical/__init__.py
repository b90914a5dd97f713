"""Sec. 4: the spherical four-bar driving the steering six-bar from the column.

Layers: derive_vehicle, derive_io, derive_transmission (sympy) -> derivation
(validated object, cached) -> kernels (lambdify) -> vehicle, pairs, position,
mobility, synthesis, offsets.  Tables 2 and 3 are :func:`synthesize` and
:func:`optimize_offsets`.
"""

from kinsym.spherical.kernels import kernels as spherical_kernels
from kinsym.spherical.mobility import Mobility, full_rotation, mobility
from kinsym.spherical.offsets import canonical_offsets, optimize_offsets
from kinsym.spherical.pairs import (
    K_PAPER,
    IOPairs,
    default_gamma_source,
    io_pairs,
    transmission_ratio,
)
from kinsym.spherical.position import Branches, input_angles, output_angles
from kinsym.spherical.synthesis import (
    SphericalLinkage,
    SynthesisResult,
    alphas_from_k,
    evaluate,
    least_squares_k,
    structural_error,
    synthesize,
    transmission_quality,
)
from kinsym.spherical.vehicle import (
    PHI1_RANGE_DEG,
    Vehicle,
    curvature,
    phi1_from_curvature,
    phi2_from_phi1,
    theta_range,
    turning_radius,
)

__all__ = [
    "spherical_kernels",
    "K_PAPER", "PHI1_RANGE_DEG", "Branches", "IOPairs", "Mobility",
    "SphericalLinkage", "SynthesisResult", "Vehicle", "alphas_from_k",
    "canonical_offsets", "curvature", "default_gamma_source", "evaluate",
    "full_rotation", "input_angles", "io_pairs", "least_squares_k", "mobility",
    "optimize_offsets", "output_angles", "phi1_from_curvature", "phi2_from_phi1",
    "structural_error", "synthesize", "theta_range", "transmission_quality",
    "transmission_ratio", "turning_radius",
]
