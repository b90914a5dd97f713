"""Figures of Sec. 3: the focal six-bar (Figs. 7-11) and a configuration strip."""

from __future__ import annotations

import numpy as np

from kinsym.fourbar.paper import DUDITA
from kinsym.plotting.style import COLORS, finish, fit_title, new_axes
from kinsym.plotting.style import label as _L

__all__ = [
    "plot_focal_linkage",
    "plot_focal_extremes",
    "plot_general_focal",
    "plot_focal_strip",
    "plot_quality_curve",
    "plot_io_deviation",
]


def _seg(ax, z1, z2, **kw):
    ax.plot([z1.real, z2.real], [z1.imag, z2.imag], **kw)


_PIVOT_TEXT = {"S": dict(xytext=(5, 4), ha="left", va="bottom"),
               "S'": dict(xytext=(7, 0), ha="left", va="center"),
               "A": dict(xytext=(-3, -6), ha="right", va="top"),
               "D": dict(xytext=(3, -6), ha="left", va="top")}


def _pivot(ax, z, label=None, ms=8):
    ax.plot([z.real], [z.imag], marker="^", ms=ms, color="k", ls="none")
    if label:
        kw = _PIVOT_TEXT.get(label, dict(xytext=(0, -6), ha="center", va="top"))
        ax.annotate(label, (z.real, z.imag), textcoords="offset points", **kw)


def _xy_labels(ax):
    ax.set_xlabel(_L("x", "m"))
    ax.set_ylabel(_L("y", "m"))


def _draw_sixbar(ax, st, i=0, color=COLORS[0], labels=True, alpha=1.0):
    z = {k: complex(np.atleast_1d(getattr(st, k))[i]) for k in "ADSPQF"}
    kw = dict(color=color, lw=2, alpha=alpha, marker="o", ms=4)
    for a, b in (("A", "P"), ("P", "F"), ("S", "F"), ("D", "Q"), ("Q", "F")):
        _seg(ax, z[a], z[b], **kw)
    if labels:
        for k in "PQF":
            side = k == "F"  # F hangs under S: its letter goes to the right
            ax.annotate(k, (z[k].real, z[k].imag), xytext=(6, 0) if side else (4, 4),
                        va="center" if side else "bottom",
                        textcoords="offset points")
    ax.margins(0.1)  # keep the joint letters inside the axes
    return z


def plot_focal_linkage(sixbar, gamma: float = 0.0, *, show_fourbar: bool = True,
                       ax=None, name: str | None = "focal_linkage",
                       labels: bool = True):
    """Figs. 7/8: the four-bar ABCD (dashed) and its focal six-bar APFSDQF.
    ``labels=False`` leaves the joint letters off (small panels)."""
    from kinsym.focal.position import fourbar_sigma2, joints

    fig, ax = new_axes(ax, equal=True)
    st = joints(sixbar, gamma)
    z = _draw_sixbar(ax, st, labels=labels)
    fb = sixbar.fourbar
    if show_fourbar:
        s1 = float(st.theta1[0])
        s2 = float(fourbar_sigma2(fb, s1)[0])
        B = fb.a * np.exp(1j * s1)
        C = fb.d + fb.b * np.exp(1j * s2)
        kw = dict(color=COLORS[1], lw=1.2, ls="--", marker="o", ms=3)
        _seg(ax, 0j, B, **kw)
        _seg(ax, B, C, **kw)
        _seg(ax, fb.d + 0j, C, **kw)
        if labels:
            for k, w in (("B", B), ("C", C)):
                ax.annotate(k, (w.real, w.imag), xytext=(4, 4),
                            textcoords="offset points")
    _seg(ax, 0j, fb.d + 0j, color="k", lw=1)
    for k in "ADS":
        _pivot(ax, z[k], k if labels else None, ms=8 if labels else 6)
    fit_title(ax, rf"focal six-bar, $s$ = {sixbar.s:g} m, "
              rf"$\gamma$ = {np.degrees(gamma):.1f}°")
    _xy_labels(ax)
    return finish(fig, ax, name)


def plot_focal_extremes(sixbar, phi1_deg=None, *, ax=None,
                        name: str | None = "focal_extremes"):
    """Fig. 10: SF, AP and DQ in the two extreme positions of the steering range."""
    from kinsym.focal.position import joints
    from kinsym.focal.transmission import gamma_range

    fig, ax = new_axes(ax, equal=True)
    g1, g2 = gamma_range(sixbar, phi1_deg)
    for g, col, tag in ((g1, COLORS[0], "1"), (g2, COLORS[2], "2")):
        st = joints(sixbar, g)
        z = _draw_sixbar(ax, st, color=col, labels=False)
        for k in "PQF":
            ax.annotate(f"{k}{tag}", (z[k].real, z[k].imag), xytext=(4, 4),
                        textcoords="offset points", color=col)
    st0 = joints(sixbar, 0.0)
    _draw_sixbar(ax, st0, color="0.6", labels=False, alpha=0.5)
    for k, w in (("A", 0j), ("S", sixbar.s + 0j), ("D", sixbar.d + 0j)):
        _pivot(ax, w, k)
    fit_title(ax, rf"extreme positions: $\gamma_1$ = {np.degrees(g1):.2f}°, "
              rf"$\gamma_2$ = {np.degrees(g2):.2f}°")
    _xy_labels(ax)
    return finish(fig, ax, name)


def plot_general_focal(gf, gamma: float = 0.0, *, ax=None,
                       name: str | None = "focal_general"):
    """Fig. 9: the general focal six-bar with ternary link S'F'F'' over the base."""
    from kinsym.focal.general import general_joints
    from kinsym.focal.position import joints

    fig, ax = new_axes(ax, equal=True)
    _draw_sixbar(ax, joints(gf.base, gamma), color="0.6", labels=False, alpha=0.6)
    J = {k: complex(v[0]) for k, v in general_joints(gf, gamma).items()}
    kw = dict(color=COLORS[3], lw=2, marker="o", ms=4)
    for a, b in (("A", "P'"), ("P'", "F'"), ("D", "Q'"), ("Q'", "F''")):
        _seg(ax, J[a], J[b], **kw)
    tri = np.array([J["S'"], J["F'"], J["F''"], J["S'"]])
    ax.fill(tri.real, tri.imag, color=COLORS[3], alpha=0.25)
    ax.plot(tri.real, tri.imag, color=COLORS[3], lw=2)
    for k in ("P'", "F'", "F''", "Q'"):
        ax.annotate(k, (J[k].real, J[k].imag), xytext=(4, 4),
                    textcoords="offset points")
    for k in ("A", "D", "S'"):
        _pivot(ax, J[k], k)
    fit_title(ax, rf"general form: $\mu$ = {gf.mu_g:.4f}, "
              rf"$\varphi_1'$ = {np.degrees(gf.varphi1):.0f}°, "
              rf"$\varphi_2'$ = {np.degrees(gf.varphi2):.0f}°")
    _xy_labels(ax)
    return finish(fig, ax, name)


def plot_focal_strip(sixbar, phi1_values_deg=(DUDITA["phi1_deg"][0], -20, 0, 15,
                                              DUDITA["phi1_deg"][1]), *,
                     name: str | None = "focal_strip"):
    """A strip of configurations across the steering range: the six-bar solid,
    its four-bar dashed; joint letters on the first panel only, one legend."""
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    from kinsym.focal.position import gamma_from_phi1
    from kinsym.plotting.style import house_style

    house_style()
    k = len(phi1_values_deg)
    cols = min(k, 3)
    rows = -(-k // cols)
    fig, grid = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.1 * rows + 0.4),
                             squeeze=False)
    axes = list(grid.ravel()[:k])
    for ax in grid.ravel()[k:]:
        ax.set_axis_off()
    for j, (ax, ph) in enumerate(zip(axes, phi1_values_deg, strict=True)):
        g = gamma_from_phi1(sixbar, np.radians(ph))
        plot_focal_linkage(sixbar, g, ax=ax, name=None, labels=j == 0)
        fit_title(ax, rf"$\varphi_1$ = {ph:g}°, $\gamma$ = {np.degrees(g):.1f}°",
                  fontsize=10)
        ax.xaxis.set_major_locator(plt.MaxNLocator(3))
        ax.yaxis.set_major_locator(plt.MaxNLocator(4))
        _xy_labels(ax)
    lims = np.array([ax.dataLim.extents for ax in axes])  # one scale for all
    pad = 0.1 * max(np.ptp(lims[:, [0, 2]]), np.ptp(lims[:, [1, 3]]))
    for ax in axes:
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlim(lims[:, 0].min() - pad, lims[:, 2].max() + pad)
        ax.set_ylim(lims[:, 1].min() - pad, lims[:, 3].max() + pad)
    handles = [Line2D([], [], color=COLORS[0], lw=2, label="focal six-bar"),
               Line2D([], [], color=COLORS[1], lw=1.2, ls="--",
                      label="four-bar ABCD"),
               Line2D([], [], color="k", marker="^", ls="none",
                      label="ground pivots A, S, D")]
    if k < rows * cols:  # the legend takes the first free cell
        grid.ravel()[k].legend(handles=handles, loc="center")
        fig.tight_layout()
    else:
        fig.legend(handles=handles, loc="lower center", ncol=3)
        fig.tight_layout(rect=(0, 0.08, 1, 1))
    return finish(fig, axes, name)


def plot_quality_curve(curve, *, paper_max: float | None = 0.83, ax=None,
                       name: str | None = "focal_quality"):
    """Fig. 11: transmission quality Q_l, Q_r against s."""
    fig, ax = new_axes(ax)
    ok = curve.ok
    ax.plot(curve.s[ok], curve.Q_l[ok], label=r"$Q_l$ (left)")
    ax.plot(curve.s[ok], curve.Q_r[ok], ls="--", label=r"$Q_r$ (right)")
    i = curve.argmax()
    ax.plot([curve.s[i]], [curve.Q_l[i]], "o", color=COLORS[2],
            label=f"max {curve.Q_l[i]:.4f} at s = {curve.s[i]:.3f} m")
    if paper_max is not None:
        ax.axhline(paper_max, color="0.5", lw=0.8, ls=":", label=f"paper {paper_max}")
    ax.set_xlabel(_L("s", "m"))
    ax.set_ylabel(_L("transmission quality Q", "-"))
    fit_title(ax, "transmission quality against the position s of S")
    ax.legend(loc="lower center")
    return finish(fig, ax, name)


def plot_io_deviation(check, *, ax=None, name: str | None = "focal_io_deviation"):
    """|six-bar DQ angle - four-bar DC angle| against gamma on a log axis, with
    the float64 round-off floor (machine epsilon times the largest angle)
    marked; exact zeros are drawn at the bottom edge."""
    fig, ax = new_axes(ax)
    dev = np.abs(np.degrees(np.angle(np.exp(1j * (check.theta2 - check.sigma2)))))
    g = np.degrees(check.gamma)
    eps = np.finfo(float).eps
    floor = eps * float(np.max(np.abs(np.degrees(check.theta2)))) or eps
    bottom = 0.1 * min(floor, float(dev[dev > 0].min()) if (dev > 0).any() else floor)
    zero = dev == 0
    ax.semilogy(g[~zero], dev[~zero], ".", ms=2.5, color=COLORS[0],
                label=r"$|\theta_2 - \sigma_2|$")
    if zero.any():
        ax.plot(g[zero], np.full(zero.sum(), bottom), "|", ms=5, color=COLORS[2],
                label=f"exactly 0 ({zero.sum()} of {dev.size})")
    ax.axhline(floor, color=COLORS[1], ls="--", lw=1.2,
               label=f"float64 floor: eps × max angle = {floor:.1e}°")
    top = max(float(dev.max()), floor) * 1e3
    ax.set_ylim(bottom * 0.5, top)
    ax.set_xlabel(_L("gamma", "deg"))
    ax.set_ylabel(_L(r"$|\theta_2 - \sigma_2|$", "deg"))
    fit_title(ax, "six-bar DQ vs four-bar DC angle: max "
              f"{check.max_io_deviation_deg:.1e}°")
    ax.legend(loc="upper right", fontsize=8)
    return finish(fig, ax, name)
