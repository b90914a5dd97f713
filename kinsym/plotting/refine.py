"""Figures of the 'beyond the paper' chapter: convergence with n and the
structural-error curves of the design, rms and minimax optima."""

from __future__ import annotations

import numpy as np

from kinsym.fourbar.structural import structural_error
from kinsym.plotting.style import COLORS, finish, fit_title, new_axes
from kinsym.plotting.style import label as _L

__all__ = ["plot_convergence", "plot_refined_errors"]


def plot_convergence(conv, ax=None, name: str | None = "refine_convergence"):
    """|design optimum(n) - structural optimum| in (x, y) against n, log-log,
    with the n -> infinity limit (continuum design optimum) as a line."""
    fig, ax = new_axes(ax)
    n = np.array([r.n for r in conv.rows], dtype=float)
    d = np.array([r.distance_xy for r in conv.rows])
    s = np.array([r.distance_same_n for r in conv.rows])
    ax.loglog(n, d, "o-", color=COLORS[0],
              label="design(n) vs structural optimum (continuum)")
    ax.loglog(n, s, "s--", color=COLORS[2], ms=4,
              label="design(n) vs structural optimum on the same n points")
    ax.axhline(conv.limit_distance_xy, color=COLORS[1], ls=":",
               label=f"limit n → ∞: {conv.limit_distance_xy:.2e}")
    ax.set_xlabel(_L("number of data points n", "-"))
    ax.set_ylabel(_L("distance in (x, y)", "-"))
    fit_title(ax, rf"design vs structural optimum, $\rho$ = {conv.rho:g}")
    ax.legend(fontsize=8)
    return finish(fig, ax, name)


def plot_refined_errors(rho: float, phi1_deg, linkages, ax=None,
                        name: str | None = "refine_errors"):
    """Structural error (deg) against phi1 (deg) for ``linkages``, a list of
    (label, x, y)."""
    fig, ax = new_axes(ax)
    for i, (label, x, y) in enumerate(linkages):
        se = structural_error(x, y, rho, *phi1_deg)
        ax.plot(np.degrees(se.phi1), np.degrees(se.error), color=COLORS[i % 8],
                label=f"{label}: max {se.max_deg:.4f}°, rms {se.rms_deg:.5f}°")
    ax.axhline(0, color="0.5", lw=0.8)
    ax.set_xlabel(_L("phi1", "deg"))
    ax.set_ylabel(_L("structural error", "deg"))
    fit_title(ax, "structural error of the design, rms and minimax optima")
    ax.legend(fontsize=8)
    return finish(fig, ax, name)
