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
count or a kind in doubt) reruns the whole pipeline from the data on the
high-precision route (:mod:`.precise`), and says why.

Where the C extension ``kinsym.fourbar._cengine`` is built (generated from
the derivation by ``scripts/gen_ckernels.py``), the float64 stages run in it
per case, with the same constants, arithmetic and escalation decisions; the
numpy stages here are the reference and the fallback (KINSYM_NO_COMPILED=1),
and the discs' Python tiers take the cases whose compiled discs meet.

``synthesize`` calls it with one case, ``synthesize_batch`` with many. No
stage reads or writes a global precision (FLINT's process-wide
``flint.ctx.prec``, mpmath's ``mpmath.mp``): precision is an argument or a
private context's.
"""

from kinsym.fourbar.engine.core import (
    ESCALATION,
    ESCALATION_DIGITS,
    points_of_moments,
    solve,
)
from kinsym.fourbar.engine.data import (
    data_errors,
    data_float,
    data_rounding_bound,
    phi_float,
)
from kinsym.fourbar.engine.kind import KINDS, classify, relative_residual
from kinsym.fourbar.engine.moments import moments_float
from kinsym.fourbar.engine.polish import newton
from kinsym.fourbar.engine.precise import (
    PROOF_DIGITS_MAX,
    _data_moments_hp,
    guard_digits,
    proof_digits_cap,
)
from kinsym.fourbar.engine.results import Points, Solution

__all__ = ["Points", "Solution", "solve", "phi_float", "data_float", "data_errors",
           "data_rounding_bound", "moments_float", "points_of_moments", "newton",
           "classify", "KINDS", "ESCALATION", "ESCALATION_DIGITS",
           "relative_residual", "guard_digits", "proof_digits_cap",
           "PROOF_DIGITS_MAX", "_data_moments_hp"]
