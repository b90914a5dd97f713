"""The one-page drawing of a vehicle design: four-bar, six-bar, error curves."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from kinsym.fourbar.structural import structural_error
from kinsym.plotting.focal import plot_focal_linkage
from kinsym.plotting.fourbar import plot_fourbar
from kinsym.plotting.style import COLORS, finish, house_style

__all__ = ["plot_design", "plot_candidate_errors"]


def plot_candidate_errors(design, ax=None, name: str | None = None):
    """Structural error phi2_linkage - phi2_steering (deg) of every candidate,
    the recommended one bold."""
    from kinsym.plotting.style import new_axes

    fig, ax = new_axes(ax)
    lo, hi = design.phi1_deg
    for i, c in enumerate(design.candidates):
        se = structural_error(c.x, c.y, design.rho, lo, hi)
        rec = i == design.recommended
        ax.plot(np.degrees(se.phi1), np.degrees(se.error), color=COLORS[i % 8],
                lw=2.4 if rec else 1.2,
                label=f"{c.label}{' (recommended)' if rec else ''}: max "
                f"{c.max_deg:.4f} deg")
    ax.axhline(0, color="0.5", lw=0.8)
    ax.set_xlabel("phi1 (deg)")
    ax.set_ylabel("structural error (deg)")
    ax.legend(fontsize=7)
    return finish(fig, ax, name)


def plot_design(design, name: str | None = "design"):
    """Three panels: the recommended four-bar and its focal six-bar straight
    ahead (lengths in m), and the candidates' structural-error curves.
    Returns (fig, axes)."""
    house_style()
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
    c = design.choice
    plot_fourbar(c.x, c.y, 0.0, c.a1, ax=axes[0], label=c.label)
    axes[0].set_aspect("equal", adjustable="datalim")
    axes[0].set_title(f"four-bar, a1 = {c.a1:.3f} m, a2 = a4 = {c.a2:.3f} m, "
                      f"a3 = {c.a3:.3f} m", fontsize=9)
    if design.sixbar is not None:
        plot_focal_linkage(design.sixbar, 0.0, ax=axes[1], name=None)
        sb = design.sixbar
        axes[1].set_title(f"focal six-bar, s = {sb.s:.3f} m, lambda = "
                          f"{sb.lambda_:.3f}", fontsize=9)
    else:
        axes[1].text(0.5, 0.5, "no focal six-bar", ha="center",
                     transform=axes[1].transAxes)
    plot_candidate_errors(design, ax=axes[2])
    fig.suptitle(f"steering design: wheelbase {design.wheelbase:g} m, track "
                 f"{design.track:g} m, max inner {design.max_inner_deg:g} deg "
                 f"(rho = {design.rho:.4f})")
    fig.tight_layout()
    return finish(fig, axes, name)
