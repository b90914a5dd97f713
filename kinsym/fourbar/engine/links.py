"""Stage 8, the linkage of each critical point: k2, beta and the link ratios
of eqs. (17)-(18), and the design rule for a usable one."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from kinsym.fourbar.engine.data import cols
from kinsym.fourbar.kernels import kernels

__all__ = ["Links", "links", "point_links", "usable", "COUPLER_MIN", "NEAR_ZERO"]

COUPLER_MIN = 0.01  # |a3| / a1 below this: "virtually a triangle" (Sec. 2.4.1)
NEAR_ZERO = 1e-6  # |x| or |y| below this: a parallelogram or aligned linkage


class Links(NamedTuple):
    """Per point, lengths in the unit of a1."""

    k2: np.ndarray
    beta: np.ndarray  # rad, eq. (17)
    a2: np.ndarray  # a2/a1 = a4/a1, eq. (18)
    a3: np.ndarray  # a3/a1, signed (negative: crossed)
    shape_ok: np.ndarray  # bool: usable but for the assembly (see usable)


def links(x, y) -> tuple[np.ndarray, ...]:
    """(k2, beta rad, a2/a1, a3/a1) of every point, eqs. (17)-(18) derived."""
    x = np.asarray(x, dtype=float)
    return tuple(cols(kernels("numpy").links(x, np.asarray(y, dtype=float)),
                      x.shape))


def usable(a3, x, y, assemblable):
    """The design rule for a usable linkage (elementwise): a coupler |a3|/a1
    >= COUPLER_MIN, x and y away from zero, assemblable over the range."""
    return ((np.abs(a3) >= COUPLER_MIN) & (np.abs(x) >= NEAR_ZERO)
            & (np.abs(y) >= NEAR_ZERO) & np.asarray(assemblable, dtype=bool))


def point_links(x: np.ndarray, y: np.ndarray) -> Links:
    """:func:`links` of the points (x, y) (P,) and their :func:`usable`
    shape before the assembly test."""
    k2, beta, a2, a3 = links(x, y)
    return Links(k2, beta, a2, a3, usable(a3, x, y, True))
