"""The input rule of ``kinsym design``, shared with ``kinsym chart``.

A chart cell is valid exactly where a design succeeds, so both read rho and
n from here (a small module: the chart does not import the design pipeline).
"""

from __future__ import annotations

from kinsym.errors import InputError
from kinsym.fourbar import RHO_MAX

__all__ = ["LENGTH_RANGE_M", "N_RANGE", "RHO_RANGE", "check_rho"]

LENGTH_RANGE_M = (1e-3, 1e3)  # wheelbase and track, m, closed
N_RANGE = (5, 100_000)  # data points of the design error, closed
# rho = track / wheelbase, closed: every ratio of two lengths in
# LENGTH_RANGE_M, up to the four-bar's own RHO_MAX
RHO_RANGE = (LENGTH_RANGE_M[0] / LENGTH_RANGE_M[1], RHO_MAX)


def check_rho(rho_v: float, track: float, wheelbase: float) -> float:
    """The one rule for rho = track / wheelbase, shared with ``kinsym chart``
    (:data:`RHO_RANGE`): the four-bar's own range (0, RHO_MAX], closed at the
    top; the ratio itself is compared, never track against RHO_MAX *
    wheelbase (which rounds differently)."""
    if not rho_v <= RHO_MAX:
        raise InputError(f"track={track!r} is out of range; allowed: track / "
                         f"wheelbase <= {RHO_MAX:g} (track <= "
                         f"{RHO_MAX * wheelbase:g} m for wheelbase "
                         f"{wheelbase:g} m), in metres")
    return rho_v
