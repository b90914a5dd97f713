"""Focal six-bar equivalent of the steering four-bar (paper Sec. 3)."""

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
    FourBar,
    fourbar_from_lengths,
    lambda_roots,
    paper_example,
    synthesize,
)

__all__ = [
    "PAPER_EXAMPLE",
    "STEERING_RANGE_DEG",
    "FocalSixBar",
    "FourBar",
    "IOCheck",
    "SixBarState",
    "fourbar_from_lengths",
    "fourbar_sigma2",
    "gamma_from_phi1",
    "io_check",
    "joints",
    "lambda_roots",
    "mobility_range",
    "paper_example",
    "reference",
    "synthesize",
]
