"""Plots of Sec. 4: Figs. 12, 14, 15/16 and a 3-D drawing of the spherical drive."""

from __future__ import annotations

import numpy as np

from kinsym.plotting.style import COLORS, finish, new_axes

__all__ = ["plot_curvature", "plot_io", "plot_error", "plot_linkage_3d"]


def plot_curvature(vehicle=None, ax=None, name: str | None = "fig12_phi1_vs_kappa"):
    """Fig. 12: phi1 [deg] against kappa [1/m] (eq. 32 as derived)."""
    from kinsym.spherical.vehicle import PHI1_RANGE_DEG, curvature

    fig, ax = new_axes(ax)
    ph = np.radians(np.linspace(*PHI1_RANGE_DEG, 301))
    ax.plot(curvature(ph, vehicle), np.degrees(ph), color=COLORS[0])
    ax.set_xlabel(r"$\kappa$ [1/m]")
    ax.set_ylabel(r"$\phi_1$ [deg]")
    return finish(fig, ax, name)


def plot_io(pairs, ax=None, name: str | None = "fig14_gamma_vs_theta"):
    """Fig. 14: the desired input-output function gamma(theta) [deg]."""
    fig, ax = new_axes(ax)
    th, ga = np.degrees(pairs.theta), np.degrees(pairs.gamma)
    ax.plot(th, ga, "o", ms=3, color=COLORS[0], label=f"{pairs.n} pairs")
    ax.plot(th, th / 2, "--", color=COLORS[1], label="2:1")
    ax.set_xlabel(r"$\vartheta$ [deg]")
    ax.set_ylabel(r"$\gamma$ [deg]")
    ax.legend()
    return finish(fig, ax, name)


def plot_error(result, ax=None, name: str | None = None, label: str | None = None):
    """Figs. 15/16: gamma_des - gamma_gen [deg] against theta [deg]."""
    fig, ax = new_axes(ax)
    p = result.pairs
    ax.plot(np.degrees(p.theta), np.degrees(result.error), "-o", ms=2.5,
            label=label)
    ax.set_xlabel(r"$\vartheta$ [deg]")
    ax.set_ylabel(r"$\gamma_{des}-\gamma_{gen}$ [deg]")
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
    ``thetas`` [rad] (output on the branch through gamma0 at theta0)."""
    from kinsym.spherical.derivation_numeric import axes_at

    fig, ax = new_axes(ax, projection="3d", figsize=(6.0, 6.0))
    uu, vv = np.mgrid[0:2 * np.pi:30j, 0:np.pi:15j]
    ax.plot_wireframe(np.cos(uu) * np.sin(vv), np.sin(uu) * np.sin(vv), np.cos(vv),
                      color="0.85", lw=0.4)
    for i, Th in enumerate(np.atleast_1d(thetas)):
        eT, eW, u, v = axes_at(linkage, float(Th))
        c = COLORS[i % len(COLORS)]
        for p, q, lw in ((eT, eW, 3.0), (eT, u, 2.0), (u, v, 1.5), (eW, v, 2.0)):
            a = _arc(p, q)
            ax.plot(a[:, 0], a[:, 1], a[:, 2], color=c if lw < 3 else "k", lw=lw)
        for w in (eT, eW, u, v):
            ax.plot([0, w[0]], [0, w[1]], [0, w[2]], color=c, lw=0.6, ls=":")
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    return finish(fig, ax, name)
