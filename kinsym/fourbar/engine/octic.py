"""Stage 3, the octic (16) in y from the moments, with a rigorous bound on
its coefficients' error (float64 rounding plus the data's)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from kinsym.fourbar import certify
from kinsym.fourbar.engine.moments import Moments

__all__ = ["Octic", "float_octic"]


class Octic(NamedTuple):
    """r8..r0 of c cases and the bound on each coefficient's error."""

    r: np.ndarray  # (9, c)
    err: np.ndarray  # (9, c) >= |r - r(exact data)|
    shift: np.ndarray  # (9, c) the data's part of err alone


def float_octic(m: Moments) -> Octic:
    """Eq. (16) from the moments (:func:`certify.octic_with_bound`)."""
    return Octic(*certify.octic_with_bound(m.M, m.dM, m.box))
