"""Pictures of Sec. 2: vehicle steering geometry, the four-bar, error curves,
the octic and the design-error landscape. Geometry comes from kinsym's
kernels, never drawn by hand."""

from __future__ import annotations

import numpy as np

from kinsym.fourbar.kernels import kernels
from kinsym.fourbar.structural import output_angle, structural_error
from kinsym.plotting.style import COLORS, finish, new_axes

__all__ = ["plot_steering_geometry", "plot_fourbar", "plot_structural_errors",
           "plot_octic", "plot_design_error"]


def _wheel(ax, center, heading, length, width, color):
    c, s = np.sin(heading), np.cos(heading)  # heading measured from +Y, clockwise
    fwd, side = np.array([c, s]), np.array([s, -c])
    pts = [center + 0.5 * length * u * fwd + 0.5 * width * v * side
           for u, v in ((1, 1), (1, -1), (-1, -1), (-1, 1), (1, 1))]
    ax.plot(*np.array(pts).T, color=color, lw=2)


def plot_steering_geometry(rho: float, phi1_deg: float, b: float = 1.0,
                           ax=None, name: str | None = None):
    """Figs. 1-2: both front wheels on the steering condition (3a) and the
    common point I on the rear axle. Kingpins A (left) and D (right) are b
    apart; the wheelbase is a = b / rho; phi1 > 0 turns right (Sec. 4.1)."""
    fig, ax = new_axes(ax, equal=True, figsize=(6.4, 5.0))
    k = kernels("numpy")
    a = b / rho
    p1 = np.radians(phi1_deg)
    p2 = float(k.phi2(p1, rho))
    A, D = np.array([-b / 2, 0.0]), np.array([b / 2, 0.0])
    ax.plot([-b / 2, b / 2], [0, 0], color="0.3", lw=2)
    ax.plot([-b / 2, b / 2], [-a, -a], color="0.3", lw=2)
    ax.plot([0, 0], [0, -a], color="0.6", lw=1, ls=":")
    for K, phi, col, lab in ((A, p1, COLORS[0], "A"), (D, p2, COLORS[1], "D")):
        _wheel(ax, K, phi, 0.35 * b, 0.12 * b, col)
        ax.annotate(lab, K, textcoords="offset points", xytext=(-12, 6))
        _wheel(ax, np.array([K[0], -a]), 0.0, 0.35 * b, 0.12 * b, "0.4")
    if abs(p1) > 1e-9:
        xi = -b / 2 + a / np.tan(p1)  # where the wheel axis of A meets the rear axle
        I = np.array([xi, -a])
        for K, col in ((A, COLORS[0]), (D, COLORS[1])):
            ax.plot([K[0], I[0]], [K[1], I[1]], color=col, lw=1, ls="--")
        ax.plot(*I, "ko")
        ax.annotate("I", I, textcoords="offset points", xytext=(4, -12))
        ax.plot([-b / 2, xi], [-a, -a], color="0.6", lw=1)
    ax.set_title(f"steering condition: rho = {rho:g}, phi1 = {phi1_deg:.2f} deg, "
                 f"phi2 = {np.degrees(p2):.2f} deg")
    ax.set_xlabel("lateral position (unit of b)")
    ax.set_ylabel("longitudinal position")
    return finish(fig, ax, name)


def plot_fourbar(x: float, y: float, phi1_deg: float = 0.0, a1: float = 1.0,
                 ax=None, name: str | None = None, label: str = ""):
    """Fig. 3: the four-bar ABCD in the Freudenstein frame (A at the origin,
    D = (a1, 0)) at wheel angle phi1, its output phi2 from exact loop closure."""
    fig, ax = new_axes(ax, equal=True)
    k = kernels("numpy")
    k2, beta, a2n, _ = (float(v) for v in k.links(x, y))
    p1 = np.radians(phi1_deg)
    p2 = float(output_angle(np.array([p1]), x, y)[0][0])
    s1, s2 = np.pi / 2 - (beta + p1), np.pi / 2 + (beta - p2)  # eq. (7)
    A, D = np.array([0.0, 0.0]), np.array([a1, 0.0])
    B = A + a1 * a2n * np.array([np.cos(s1), np.sin(s1)])
    C = D + a1 * a2n * np.array([np.cos(s2), np.sin(s2)])
    pts = np.array([A, B, C, D])
    ax.plot(*pts.T, "-o", color=COLORS[0], label=label or None)
    ax.plot([A[0], D[0]], [0, 0], color="0.3", lw=3)
    for P, n in zip(pts, "ABCD", strict=True):
        ax.annotate(n, P, textcoords="offset points", xytext=(5, 5))
    ax.set_title(f"four-bar: beta = {np.degrees(beta):.2f} deg, a2 = a4 = "
                 f"{a1 * a2n:.4f}, phi1 = {phi1_deg:.1f} deg, phi2 = "
                 f"{np.degrees(p2):.2f} deg")
    return finish(fig, ax, name)


def plot_structural_errors(result, indices=None, ax=None, name: str | None = None):
    """Fig. 4/6: structural error phi2_linkage - phi2_steering against phi1."""
    fig, ax = new_axes(ax)
    p = result.problem
    cps = result.critical_points
    idx = indices if indices is not None else [i for i, c in enumerate(cps)
                                               if c.assemblable]
    for j, i in enumerate(idx):
        c = cps[i]
        se = structural_error(c.x, c.y, p.rho, p.lo_deg, p.hi_deg)
        ax.plot(np.degrees(se.phi1), np.degrees(se.error), color=COLORS[j % 8],
                label=f"#{i} {c.kind}, beta = {c.beta_deg:.2f} deg")
    ax.axhline(0, color="0.5", lw=0.8)
    ax.set_xlabel("phi1 (deg)")
    ax.set_ylabel("structural error (deg)")
    ax.legend()
    return finish(fig, ax, name)


def plot_octic(result, ax=None, name: str | None = None):
    """The octic (16) against y, its real roots marked."""
    fig, ax = new_axes(ax)
    r = np.array(result.octic)
    ys = np.array([c.y for c in result.critical_points])
    lo, hi = (min(ys.min(), 0) - 0.5, ys.max() + 0.5) if ys.size else (-3, 3)
    t = np.linspace(lo, hi, 800)
    ax.plot(t, np.polyval(r / np.max(np.abs(r)), t), color=COLORS[0])
    ax.plot(ys, np.zeros_like(ys), "o", color=COLORS[1], label="real roots")
    ax.axhline(0, color="0.5", lw=0.8)
    ax.set_ylim(-1, 1)
    ax.set_xlabel("y")
    ax.set_ylabel("octic / max |r_k|")
    ax.legend()
    return finish(fig, ax, name)


def plot_design_error(result, ax=None, name: str | None = None, span: float = 1.5):
    """Contours of log10 z over (x, y) with every critical point marked."""
    fig, ax = new_axes(ax)
    k = kernels("numpy")
    M = result.moments
    cps = result.critical_points
    xs, ys = [c.x for c in cps], [c.y for c in cps]
    X, Y = np.meshgrid(np.linspace(min(xs) - span, max(xs) + span, 240),
                       np.linspace(min(ys) - span, max(ys) + span, 240))
    Z = np.asarray(k.z(X, Y, M), dtype=float)
    cs = ax.contourf(X, Y, np.log10(Z + 1e-300), levels=30, cmap="viridis")
    fig.colorbar(cs, ax=ax, label="log10 z")
    marks = {"minimum": "o", "saddle": "x", "maximum": "^", "degenerate": "s"}
    for i, c in enumerate(cps):
        ax.plot(c.x, c.y, marks[c.kind], color="w", ms=8, mew=2)
        ax.annotate(f"#{i} {c.kind}", (c.x, c.y), color="w",
                    textcoords="offset points", xytext=(6, 6))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    return finish(fig, ax, name)
