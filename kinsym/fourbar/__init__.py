"""The steering four-bar (paper Sec. 2): derivations, kernels and synthesis.

>>> from kinsym.fourbar import synthesize
>>> res = synthesize(0.46, phi1_deg=(-40, 31.1918), n=40, digits=None)
>>> len(res.critical_points) >= 1
True
"""

from kinsym.fourbar.batch import BatchResult, synthesize_batch
from kinsym.fourbar.data import phi1_upper_limit_deg
from kinsym.fourbar.synthesis import (
    CriticalPoint,
    FourBarSynthesis,
    design_error_function,
    synthesize,
)

__all__ = ["BatchResult", "CriticalPoint", "FourBarSynthesis", "design_error_function",
           "phi1_upper_limit_deg", "synthesize", "synthesize_batch"]
