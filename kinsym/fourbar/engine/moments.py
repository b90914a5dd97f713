"""Stage 2, the moments: the ten sums sum_i J_i K_i (eq. 10 through 9b) of
the data, and the design error z (eq. 10a) from the data themselves."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from kinsym.fourbar.engine.data import Data, cols, data_rounding_bound, pairwise_sum
from kinsym.fourbar.kernels import kernels

__all__ = ["Moments", "float_moments", "moments_float", "design_error"]


class Moments(NamedTuple):
    """The moments of c cases and the data's rounding effect on them."""

    M: np.ndarray  # (10, c)
    dM: np.ndarray  # (10, c) signed estimate (long double minus float64)
    box: np.ndarray | None  # (10, c) a-priori bound, where no estimate exists


def _moment_sums(W: np.ndarray) -> np.ndarray:
    pairs = [(i, j) for i in range(4) for j in range(i, 4)]
    return pairwise_sum(np.stack([W[i] * W[j] for i, j in pairs]))


def moments_float(W: np.ndarray, W_ext: np.ndarray | None = None):
    """The ten moments sum_i J_i K_i (10, c) (eq. 10 through 9b) of the data
    W (4, c, n), summed pairwise in a fixed order, and their signed distance
    from the data's moments in extended precision (zero without W_ext): the
    estimate of the float64 data's rounding that the root proof includes."""
    M = _moment_sums(W)
    if W_ext is None:
        return M, np.zeros_like(M)
    return M, np.asarray(_moment_sums(W_ext) - M, dtype=float)


def float_moments(rho, lo, hi, data: Data) -> Moments:
    """The moments of ``data`` with the estimate of the data's rounding, or
    the a-priori bound where long double is plain double."""
    M, dM = moments_float(data.W, data.W_ext)
    box = None if data.W_ext is not None else data_rounding_bound(
        rho, lo, hi, data.p1, data.p2, data.W)
    return Moments(M, dM, box)


def design_error(W: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """z = 1/2 sum_i f_i^2 (eq. 10a) from the data themselves, per point:
    f_i = sum_J c_J(x, y) J_i (eq. 9) with W (4, P, n) the data of each
    point's case. Never negative, unlike the moment form near z = 0."""
    c = cols(kernels("numpy").fc(x, y), x.shape)
    f = c[0][:, None] * W[0] + c[1][:, None] * W[1] + c[2][:, None] * W[2] \
        + c[3][:, None] * W[3]
    return 0.5 * pairwise_sum(f * f)
