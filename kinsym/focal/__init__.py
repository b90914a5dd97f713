"""Focal six-bar equivalent of the steering four-bar (paper Sec. 3).

Synthesis (eqs. 19a-20), position analysis driven by SF, the general form
(eqs. 21-29) and transmission quality (eq. 30).  Layers: derive_focal,
derive_general (sympy) -> derivation (validated object, cached) -> kernels
(lambdify) -> synthesis, position, general, transmission -> api.  The
four-bar type and the dyad kernel are :mod:`kinsym.linkage`'s.
"""

from kinsym.focal.api import focal, fourbar_from_json, summarize
from kinsym.focal.general import (
    GeneralFocal,
    equilateral_example,
    general_io_check,
    general_joints,
    generalize,
)
from kinsym.focal.position import (
    IOCheck,
    SixBarState,
    fourbar_sigma2,
    gamma_from_phi1,
    io_check,
    joints,
    mobility_range,
    reference,
)
from kinsym.focal.synthesis import (
    PAPER_EXAMPLE,
    STEERING_RANGE_DEG,
    FocalSixBar,
    fourbar_from_lengths,
    lambda_roots,
    paper_example,
    synthesize,
)
from kinsym.focal.transmission import (
    QualityCurve,
    gamma_range,
    general_quality,
    quality,
    quality_curve,
    transmission_angles,
)
from kinsym.linkage import FourBar

__all__ = [
    "PAPER_EXAMPLE",
    "STEERING_RANGE_DEG",
    "FocalSixBar",
    "FourBar",
    "GeneralFocal",
    "IOCheck",
    "QualityCurve",
    "SixBarState",
    "equilateral_example",
    "focal",
    "fourbar_from_json",
    "fourbar_from_lengths",
    "fourbar_sigma2",
    "gamma_from_phi1",
    "gamma_range",
    "general_io_check",
    "general_joints",
    "general_quality",
    "generalize",
    "io_check",
    "joints",
    "lambda_roots",
    "mobility_range",
    "paper_example",
    "quality",
    "quality_curve",
    "reference",
    "summarize",
    "synthesize",
    "transmission_angles",
]
