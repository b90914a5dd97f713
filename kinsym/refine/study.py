"""The chapter's worked examples, computed once per process (cached calls).

Dudita's data (Sec. 2.4.1: rho = 0.46, phi1 in [-40, 31.1918] deg, n = 40)
is the running example; the notebook and the report read these.
"""

from __future__ import annotations

from functools import cache

from kinsym.fourbar import FourBarSynthesis, synthesize
from kinsym.fourbar.paper import DUDITA
from kinsym.refine.convergence import DEFAULT_NS, Convergence, convergence
from kinsym.refine.minimax import MinimaxResult, minimax
from kinsym.refine.structural_opt import StructuralOptimum, refine_synthesis

__all__ = ["DUDITA", "dudita_synthesis", "dudita_refined", "dudita_minimax",
           "dudita_convergence"]



@cache
def dudita_synthesis() -> FourBarSynthesis:
    d = DUDITA
    return synthesize(d["rho"], phi1_deg=d["phi1_deg"], n=d["n"], digits=None)


@cache
def dudita_refined() -> tuple[StructuralOptimum, ...]:
    """The rms structural optimum from every critical point of z."""
    return tuple(refine_synthesis(dudita_synthesis()))


@cache
def dudita_minimax() -> MinimaxResult:
    """Minimax refinement started from the rms optimum of the global minimum."""
    res = dudita_synthesis()
    opt = dudita_refined()[res.global_minimum_index]
    return minimax(opt.x, opt.y, DUDITA["rho"], DUDITA["phi1_deg"])


@cache
def dudita_convergence(ns: tuple[int, ...] = DEFAULT_NS) -> Convergence:
    return convergence(DUDITA["rho"], DUDITA["phi1_deg"], ns)
