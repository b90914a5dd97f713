"""The steering four-bar (paper Sec. 2): derivations, kernels and synthesis.

>>> from kinsym.fourbar import synthesize
>>> res = synthesize(0.46, phi1_deg=(-40, 31.1918), n=40, digits=None)
>>> len(res.critical_points) >= 1
True
"""

from kinsym.fourbar.batch import BatchResult, synthesize_batch
from kinsym.fourbar.synthesis import CriticalPoint, FourBarSynthesis, synthesize

__all__ = ["BatchResult", "CriticalPoint", "FourBarSynthesis", "synthesize",
           "synthesize_batch"]
