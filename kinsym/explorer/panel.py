"""The explorer's panel as one static picture: what the live widgets show for
one setting (the sliders, the table of critical points, the optimum linkage
straight ahead and at phi1 = hi, the structural-error curves and the octic),
for readers without a running kernel (a code host, the README)."""

from __future__ import annotations

import matplotlib.pyplot as plt

from kinsym.explorer.state import ExplorerState
from kinsym.explorer.widgets import RANGES, hi_top
from kinsym.plotting.fourbar import plot_fourbar, plot_octic, plot_structural_errors
from kinsym.plotting.style import COLORS, finish, house_style

__all__ = ["plot_explorer"]

_FORMATS = {"rho": "{:.2f}", "lo": "{:.1f}", "hi": "{:.4f}", "n": "{:d}"}


def _sliders(ax, state: ExplorerState) -> None:
    """The four sliders as the widgets draw them: track, knob, readout."""
    values = {"rho": state.rho, "lo": state.lo_deg, "hi": state.hi_deg,
              "n": state.n}
    ax.set_xlim(0, 2)
    ax.set_ylim(-0.5, 1.5)
    ax.set_axis_off()
    for k, (name, v) in enumerate(values.items()):
        desc, lo, hi = RANGES[name]
        hi = hi_top(state.rho) if hi is None else hi
        col, row = k % 2, 1 - k // 2
        x0, x1, y = col + 0.22, col + 0.78, row
        t = min(max((v - lo) / (hi - lo), 0.0), 1.0)
        ax.plot([x0, x1], [y, y], color="0.75", lw=4, solid_capstyle="round")
        ax.plot([x0, x0 + t * (x1 - x0)], [y, y], color=COLORS[0], lw=4,
                solid_capstyle="round")
        ax.plot([x0 + t * (x1 - x0)], [y], "o", color="w", mec=COLORS[0], ms=8,
                mew=2)
        ax.text(x0 - 0.02, y, desc, ha="right", va="center", fontsize=8)
        ax.text(x1 + 0.02, y, _FORMATS[name].format(v), ha="left", va="center",
                fontsize=8)


def plot_explorer(state: ExplorerState, name: str | None = None):
    """The explorer panel for ``state`` (from :func:`kinsym.explorer.explore`):
    sliders and table on top, then the optimum four-bar at phi1 = 0 and at
    phi1 = hi, the structural errors of every assemblable critical point and
    the octic (16). Returns (fig, axes) with the four plot axes."""
    house_style()
    fig = plt.figure(figsize=(11.0, 8.6))
    grid = fig.add_gridspec(3, 2, height_ratios=[0.5, 1.0, 1.0], hspace=0.45, top=0.97,
                            wspace=0.25)
    top = fig.add_subfigure(grid[0, :])
    sl, tb = top.subplots(2, 1, height_ratios=[0.9, 1.1])
    _sliders(sl, state)
    tb.set_axis_off()
    text = "\n".join(state.table + ([state.note] if state.note else []))
    tb.text(0.0, 1.0, text, family="monospace", fontsize=6.6, va="top",
            ha="left", transform=tb.transAxes)
    axes = [fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[1, 1]),
            fig.add_subplot(grid[2, 0]), fig.add_subplot(grid[2, 1])]
    cp = state.optimum
    if cp is not None:
        for ax, p1 in zip(axes[:2], (0.0, state.hi_deg), strict=True):
            plot_fourbar(cp.x, cp.y, p1, ax=ax)
            ax.title.set_fontsize(8)
    else:
        for ax in axes[:2]:
            ax.set_axis_off()
        axes[0].text(0.0, 0.5, state.note, transform=axes[0].transAxes)
    if any(c.usable for c in state.result.critical_points):
        plot_structural_errors(state.result, ax=axes[2])
    else:
        axes[2].set_axis_off()
    plot_octic(state.result, ax=axes[3])
    for ax in axes[2:]:
        ax.title.set_fontsize(8)
    return finish(fig, axes, name)
