"""Plots of Sec. 4: Figs. 12, 14, 15/16 and a 3-D drawing of the spherical drive."""

from __future__ import annotations

import numpy as np

from kinsym.plotting.style import COLORS, finish, fit_title, new_axes
from kinsym.plotting.style import label as _L

__all__ = ["plot_curvature", "plot_io", "plot_error", "plot_linkage_3d"]


def plot_curvature(vehicle=None, ax=None, name: str | None = "fig12_phi1_vs_kappa"):
    """Fig. 12: phi1 [deg] against kappa [1/m] (eq. 32 as derived)."""
    from kinsym.spherical.vehicle import PHI1_RANGE_DEG, curvature

    fig, ax = new_axes(ax)
    ph = np.radians(np.linspace(*PHI1_RANGE_DEG, 301))
    ax.plot(curvature(ph, vehicle), np.degrees(ph), color=COLORS[0])
    ax.set_xlabel(_L("kappa", "1/m"))
    ax.set_ylabel(_L("phi1", "deg"))
    fit_title(ax, r"left-wheel angle $\varphi_1$ against path curvature $\kappa$")
    return finish(fig, ax, name)


def plot_io(pairs, ax=None, name: str | None = "fig14_gamma_vs_theta"):
    """Fig. 14: the desired input-output function gamma(theta) [deg]."""
    fig, ax = new_axes(ax)
    th, ga = np.degrees(pairs.theta), np.degrees(pairs.gamma)
    ax.plot(th, ga, "o", ms=3, color=COLORS[0], label=f"{pairs.n} pairs")
    ax.plot(th, th / 2, "--", color=COLORS[1], label="2:1")
    ax.set_xlabel(_L("theta", "deg"))
    ax.set_ylabel(_L("gamma", "deg"))
    fit_title(ax, r"desired input-output function $\gamma(\vartheta)$")
    ax.legend()
    return finish(fig, ax, name)


def plot_error(result, ax=None, name: str | None = None, label: str | None = None):
    """Figs. 15/16: gamma_des - gamma_gen [deg] against theta [deg]."""
    fig, ax = new_axes(ax)
    p = result.pairs
    ax.plot(np.degrees(p.theta), np.degrees(result.error), "-o", ms=2.5,
            label=label)
    ax.set_xlabel(_L("theta", "deg"))
    ax.set_ylabel(_L(r"$\gamma_{\mathrm{des}} - \gamma_{\mathrm{gen}}$", "deg"))
    fit_title(ax, f"structural error of the spherical drive: max "
              f"{np.degrees(np.max(np.abs(result.error))):.4f}°")
    if label:
        ax.legend()
    return finish(fig, ax, name)


def _arc(p, q, n=40):
    """Great-circle arc from unit vector p to unit vector q."""
    ang = np.arccos(np.clip(np.dot(p, q), -1, 1))
    if ang < 1e-12:
        return np.array([p, q])
    t = np.linspace(0, 1, n)[:, None]
    return (np.sin((1 - t) * ang) * p + np.sin(t * ang) * q) / np.sin(ang)


def plot_linkage_3d(linkage, thetas, ax=None, name: str | None = "spherical_3d"):
    """The joint axes T, W, U, V on the unit sphere for the total inputs
    ``thetas`` [rad] (output on the branch through gamma0 at theta0): the
    ground link TW black, one colour per input angle, a legend naming them."""
    from matplotlib.lines import Line2D

    from kinsym.spherical.derivation_numeric import axes_at

    fig, ax = new_axes(ax, projection="3d", figsize=(6.4, 6.0))
    uu, vv = np.mgrid[0:2 * np.pi:30j, 0:np.pi:15j]
    ax.plot_wireframe(np.cos(uu) * np.sin(vv), np.sin(uu) * np.sin(vv), np.cos(vv),
                      color="0.88", lw=0.4)
    handles = [Line2D([], [], color="k", lw=3, label="ground link T-W")]
    for i, Th in enumerate(np.atleast_1d(thetas)):
        eT, eW, u, v = axes_at(linkage, float(Th))
        c = COLORS[i % len(COLORS)]
        for p, q, lw in ((eT, eW, 3.0), (eT, u, 2.0), (u, v, 1.5), (eW, v, 2.0)):
            a = _arc(p, q)
            ax.plot(a[:, 0], a[:, 1], a[:, 2], color=c if lw < 3 else "k", lw=lw)
        for w in (eT, eW, u, v):
            ax.plot([0, w[0]], [0, w[1]], [0, w[2]], color=c, lw=0.6, ls=":")
        handles.append(Line2D([], [], color=c, lw=2,
                              label=rf"$\vartheta$ = {np.degrees(Th):.1f}°"))
    for w, k in zip(axes_at(linkage, float(np.atleast_1d(thetas)[0]))[:2], "TW",
                    strict=True):
        ax.text(*(1.12 * w), k, fontsize=11, ha="center", va="center")
    ax.set_box_aspect((1, 1, 1))
    ticks = [-1.0, 0.0, 1.0]
    ax.set_xticks(ticks)
    ax.set_yticks(ticks)
    ax.set_zticks(ticks)
    ax.tick_params(labelsize=8, pad=1)
    ax.set_xlabel(_L("x", "-"), labelpad=2)
    ax.set_ylabel(_L("y", "-"), labelpad=2)
    ax.set_zlabel(_L("z", "-"), labelpad=2)
    ax.legend(handles=handles, loc="upper left", fontsize=8,
              title="arcs T-U, U-V, W-V (unit sphere)", title_fontsize=8)
    ax.set_title("spherical four-bar drive: joint axes on the unit sphere",
                 fontsize=11)
    return finish(fig, ax, name)
