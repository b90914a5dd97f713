"""Angles: the one wrap rule every section uses."""

from __future__ import annotations

import numpy as np

__all__ = ["wrap"]


def wrap(x):
    """Angle(s) [rad] wrapped to [-pi, pi): (x + pi) mod 2 pi - pi."""
    return (np.asarray(x) + np.pi) % (2 * np.pi) - np.pi
