"""The steering four-bar (paper Sec. 2): derivations, kernels and synthesis.

>>> from kinsym.fourbar import synthesize
>>> res = synthesize(0.46, phi1_deg=(-40, 31.1918), n=40, digits=None)
>>> len(res.critical_points) >= 1
True
"""

from kinsym.fourbar.batch import REASONS as BATCH_REASONS
from kinsym.fourbar.batch import BatchResult, synthesize_batch
from kinsym.fourbar.data import RHO_MAX, make_problem, phi1_upper_limit_deg
from kinsym.fourbar.distributed import connect, synthesize_chunks
from kinsym.fourbar.engine import newton
from kinsym.fourbar.kernels import kernels as fourbar_kernels
from kinsym.fourbar.structural import N_EVAL, structural_error
from kinsym.fourbar.synthesis import (
    CriticalPoint,
    FourBarSynthesis,
    design_error_function,
    structural_error_against,
    synthesize,
    synthesize_pairs,
)

# the derivation-level API (sympy), imported on first use so that a numeric
# synthesis stays free of sympy (PEP 562)
_DERIVATION = ("f_xy", "freudenstein_geometric", "random_rational",
               "rational_unit", "steering_condition", "steering_reference")


def __getattr__(name: str):
    if name not in _DERIVATION:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    from kinsym.fourbar import derivation, derive_freudenstein, derive_steering

    return {"f_xy": derive_freudenstein.f_xy,
            "freudenstein_geometric": derivation._freudenstein_geometric,
            "random_rational": derivation._rat,
            "rational_unit": derivation._unit,
            "steering_condition": derive_steering.steering_condition,
            "steering_reference": derivation.steering_reference}[name]


# the public API that design, refine, charts and explorer build on;
# fourbar_kernels is kernels.kernels (the name kernels is the submodule's)
__all__ = ["BATCH_REASONS", "BatchResult", "CriticalPoint", "FourBarSynthesis",
           "N_EVAL", "RHO_MAX", "connect", "design_error_function",
           "fourbar_kernels", "make_problem", "newton", "phi1_upper_limit_deg",
           "structural_error", "synthesize", "synthesize_batch",
           "synthesize_chunks", "synthesize_pairs", "structural_error_against",
           *sorted(_DERIVATION)]
