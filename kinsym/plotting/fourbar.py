"""Pictures of Sec. 2: vehicle steering geometry, the four-bar, error curves,
the octic and the design-error landscape. Geometry comes from kinsym's
kernels, never drawn by hand."""

from __future__ import annotations

import matplotlib as mpl
import numpy as np

from kinsym.fmt import fixed
from kinsym.fourbar.kernels import kernels
from kinsym.fourbar.structural import output_angle, structural_error
from kinsym.plotting.style import COLORS, cp_color, finish, fit_title, new_axes
from kinsym.plotting.style import label as _L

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
    fit_title(ax, rf"steering condition (3a): $\rho$ = {rho:g}, "
              rf"$\varphi_1$ = {fixed(phi1_deg, 2)}°, $\varphi_2$ = "
              rf"{fixed(np.degrees(p2), 2)}°")
    ax.set_xlabel(_L("lateral position", "b"))
    ax.set_ylabel(_L("longitudinal position", "b"))
    return finish(fig, ax, name)


def plot_fourbar(x: float, y: float, phi1_deg: float = 0.0, a1: float = 1.0,
                 ax=None, name: str | None = None, label: str = "",
                 length_unit: str | None = None):
    """Fig. 3: the four-bar ABCD in the Freudenstein frame (A at the origin,
    D = (a1, 0)) at wheel angle phi1, its output phi2 from exact loop closure.

    ``length_unit`` names the unit of the axes: by default "m" when ``a1`` is
    given, else lengths are in units of a1."""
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
    fit_title(ax, rf"four-bar at $\varphi_1$ = {fixed(phi1_deg, 1)}°, $\varphi_2$ = "
              rf"{fixed(np.degrees(p2), 2)}°, $\beta$ = {np.degrees(beta):.2f}°, "
              rf"$a_2 = a_4$ = {a1 * a2n:.4f}")
    ax.margins(0.12)  # room for the joint letters inside the axes
    unit = length_unit or ("a1" if a1 == 1.0 else "m")
    ax.set_xlabel(_L("$X$", "$a_1$" if unit == "a1" else unit))
    ax.set_ylabel(_L("$Y$", "$a_1$" if unit == "a1" else unit))
    return finish(fig, ax, name)


def plot_structural_errors(result, indices=None, ax=None, name: str | None = None):
    """Fig. 4/6: structural error phi2_linkage - phi2_steering against phi1,
    one curve per critical point in its fixed colour (:func:`cp_color`)."""
    fig, ax = new_axes(ax)
    p = result.problem
    cps = result.critical_points
    idx = indices if indices is not None else [i for i, c in enumerate(cps)
                                               if c.usable]
    for i in idx:
        c = cps[i]
        se = structural_error(c.x, c.y, p.rho, p.lo_deg, p.hi_deg)
        ax.plot(np.degrees(se.phi1), np.degrees(se.error), color=cp_color(i),
                label=rf"#{i} {c.kind}, $\beta$ = {c.beta_deg:.2f}°")
    ax.axhline(0, color="0.5", lw=0.8)
    ax.set_xlabel(_L("phi1", "deg"))
    ax.set_ylabel(_L("structural error", "deg"))
    fit_title(ax, rf"structural error over $\varphi_1$ in [{p.lo_deg:g}°, "
              rf"{p.hi_deg:g}°], $\rho$ = {p.rho:g}")
    ax.legend()
    return finish(fig, ax, name)


def _octic_linthresh(coeffs, roots, t) -> float:
    """Linear range of the signed-log axis: a tenth of the smallest bump of the
    normalised octic between adjacent real roots (so each bump spans decades)."""
    v = np.abs(np.polyval(coeffs, t))
    bumps = [v[(t > a) & (t < b)].max() for a, b in zip(roots[:-1], roots[1:],
                                                          strict=True)
             if ((t > a) & (t < b)).any()]
    peak = float(v.max()) or 1.0
    small = min([b for b in bumps if b > 0] or [1e-3 * peak])
    return max(0.1 * small, 1e-12 * peak)


def plot_octic(result, ax=None, name: str | None = None):
    """The octic (16) against y on a signed-log axis, so that the bumps between
    its real roots (orders of magnitude below its ends) stay visible; each
    root in its critical point's colour."""
    fig, ax = new_axes(ax)
    r = np.array(result.octic, dtype=float)
    cps = result.critical_points
    ys = np.array([c.y for c in cps])
    lo, hi = (min(ys.min(), 0) - 0.5, ys.max() + 0.5) if ys.size else (-3, 3)
    t = np.linspace(lo, hi, 2000)
    v = np.polyval(r, t)
    scale = float(np.max(np.abs(v))) or 1.0
    coeffs = r / scale
    ax.plot(t, v / scale, color="0.25", lw=1.4, label="octic (16)")
    lin = _octic_linthresh(coeffs, np.sort(ys), t)
    ax.set_yscale("symlog", linthresh=lin, linscale=0.6)
    k0 = int(np.floor(np.log10(lin))) + 1  # first decade clear of the linear part
    step = max(1, -k0 // 4)
    dec = [10.0**k for k in range(0, k0 - 1, -step)][::-1]
    ax.set_yticks([-d for d in dec[::-1]] + [0.0] + dec)
    ax.yaxis.set_minor_locator(mpl.ticker.NullLocator())
    ax.axhline(0, color="0.5", lw=0.8)
    for i, c in enumerate(cps):
        ax.plot([c.y], [0.0], "o", color=cp_color(i), ms=7, zorder=3,
                label=f"#{i} {c.kind}, y = {c.y:.4f}")
    ax.set_xlabel(_L("y", "-"))
    ax.set_ylabel(_L("octic / max |octic|", "-"))
    fit_title(ax, f"octic (16): {len(cps)} real roots (signed-log axis, "
              f"linear within ±{lin:.0e})")
    ax.legend(loc="upper left", fontsize=8)
    return finish(fig, ax, name)


def plot_design_error(result, ax=None, name: str | None = None, span: float = 1.5):
    """Contours of log10 z over (x, y) with every critical point marked in its
    colour; labels point into the axes so none is cut off."""
    fig, ax = new_axes(ax)
    k = kernels("numpy")
    M = result.moments
    cps = result.critical_points
    xs, ys = [c.x for c in cps], [c.y for c in cps]
    x0, x1 = min(xs) - span, max(xs) + span
    y0, y1 = min(ys) - span, max(ys) + span
    X, Y = np.meshgrid(np.linspace(x0, x1, 240), np.linspace(y0, y1, 240))
    Z = np.asarray(k.z(X, Y, M), dtype=float)
    cs = ax.contourf(X, Y, np.log10(Z + 1e-300), levels=30, cmap="viridis")
    fig.colorbar(cs, ax=ax, label=_L(r"$\log_{10} z$", "-"))
    marks = {"minimum": "o", "saddle": "X", "maximum": "^", "degenerate": "s"}
    for i, c in enumerate(cps):
        ax.plot(c.x, c.y, marks.get(c.kind, "o"), color=cp_color(i), ms=9,
                mec="w", mew=1.5, label=f"#{i} {c.kind}")
        right = c.x > 0.5 * (x0 + x1)
        ax.annotate(f"#{i} {c.kind}", (c.x, c.y), color="w", fontsize=9,
                    textcoords="offset points", xytext=(-7 if right else 7, 7),
                    ha="right" if right else "left")
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_xlabel(_L("x", "-"))
    ax.set_ylabel(_L("y", "-"))
    ax.grid(False)
    fit_title(ax, f"design error z, eq. (10a), with its {len(cps)} critical "
              "points")
    return finish(fig, ax, name)
