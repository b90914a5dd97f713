"""The staged core of the octic route (Sec. 2.3) for a batch of cases.

One module per stage, in the paper's order: :mod:`.data` (3a), (9b) ->
:mod:`.moments` (10) -> :mod:`.octic` (16) with a rigorous error bound ->
:mod:`.roots`, real roots y with their count proven by inclusion discs ->
:mod:`.xcubic`, x from the cubics (12)-(13) -> :mod:`.polish`, Newton on
(11a)-(11b) -> :mod:`.kind` from the Hessian, and z from the data (10a) ->
:mod:`.links` (17)-(18) -> :mod:`.structural`, the structural error from
exact loop closure. :func:`solve` (:mod:`.core`) runs them and returns typed
results (:mod:`.results`) that end with link lengths and structural errors.
A case the float64 stages cannot decide (discs that overlap, a residual, a
count or a kind in doubt) reruns the whole pipeline from the data on the Arb
route (:mod:`.precise`), and says why.

``synthesize`` calls it with one case, ``synthesize_batch`` with many. FLINT's
arb precision is process-wide in python-flint: kinsym sets it only inside
``certify.flint_prec`` blocks and restores it.
"""

from kinsym.fourbar.engine.core import (
    COUNT,
    DISCS,
    ESCALATION,
    ESCALATION_DIGITS,
    FLOAT_REL_TOL,
    KIND,
    RESIDUAL,
    points_of_moments,
    solve,
)
from kinsym.fourbar.engine.data import (
    DATA_BOUND,
    data_extended,
    data_float,
    data_rounding_bound,
    pairwise_sum,
    phi_float,
)
from kinsym.fourbar.engine.kind import (
    DEGENERATE,
    KIND_DOUBT,
    KINDS,
    classify,
    relative_residual,
)
from kinsym.fourbar.engine.links import COUPLER_MIN, NEAR_ZERO, usable
from kinsym.fourbar.engine.moments import design_error, moments_float
from kinsym.fourbar.engine.polish import (
    ORIGIN,
    SAME_POINT,
    dedupe,
    distinct_y,
    is_origin,
    newton,
    same_tol,
    same_tols,
)
from kinsym.fourbar.engine.precise import (
    PROOF_BUDGET,
    PROOF_DIGITS_MAX,
    _data_moments_hp,
    guard_digits,
    proof_digits_cap,
    solve_mp,
)
from kinsym.fourbar.engine.results import Points, Solution
from kinsym.fourbar.engine.xcubic import X_KEEP, x_candidates

__all__ = ["Points", "Solution", "solve", "phi_float", "data_float", "data_extended",
           "data_rounding_bound", "moments_float", "design_error", "pairwise_sum",
           "points_of_moments", "newton", "usable", "classify", "KINDS",
           "ESCALATION", "ESCALATION_DIGITS", "relative_residual", "guard_digits",
           "proof_digits_cap", "solve_mp", "x_candidates", "dedupe", "distinct_y",
           "is_origin", "same_tol", "same_tols", "COUPLER_MIN", "NEAR_ZERO",
           "DISCS", "RESIDUAL", "COUNT", "KIND", "FLOAT_REL_TOL", "KIND_DOUBT",
           "DEGENERATE", "SAME_POINT", "ORIGIN", "X_KEEP", "DATA_BOUND",
           "PROOF_DIGITS_MAX", "PROOF_BUDGET", "_data_moments_hp"]
