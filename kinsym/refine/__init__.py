"""Beyond the paper: structural-error optima, convergence with n,
minimax refinement.

>>> from kinsym.refine import structural_optimum
>>> opt = structural_optimum(3.6218, 1.2529, 0.46, (-40, 31.1918), n_eval=101)
>>> opt.converged and opt.rms_after_deg < opt.rms_before_deg
True
"""

from kinsym.refine.convergence import (
    DEFAULT_NS,
    Convergence,
    ConvergenceRow,
    continuum_design_optimum,
    continuum_structural_optimum,
    convergence,
)
from kinsym.refine.minimax import MinimaxResult, alternation_points, minimax
from kinsym.refine.structural_opt import (
    StructuralOptimum,
    refine_synthesis,
    residual_and_jacobian,
    structural_optimum,
)

__all__ = [
    "DEFAULT_NS", "Convergence", "ConvergenceRow", "MinimaxResult",
    "StructuralOptimum", "alternation_points", "continuum_design_optimum",
    "continuum_structural_optimum", "convergence", "minimax", "refine_synthesis",
    "residual_and_jacobian", "structural_optimum",
]
