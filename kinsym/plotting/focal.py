"""Figures of Sec. 3: the focal six-bar (Figs. 7-11) and a configuration strip."""

from __future__ import annotations

import numpy as np

from kinsym.plotting.style import COLORS, finish, new_axes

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


def _pivot(ax, z, label=None):
    ax.plot([z.real], [z.imag], marker="^", ms=8, color="k", ls="none")
    if label:
        ax.annotate(label, (z.real, z.imag), xytext=(4, -12),
                    textcoords="offset points")


def _draw_sixbar(ax, st, i=0, color=COLORS[0], labels=True, alpha=1.0):
    z = {k: complex(np.atleast_1d(getattr(st, k))[i]) for k in "ADSPQF"}
    kw = dict(color=color, lw=2, alpha=alpha, marker="o", ms=4)
    for a, b in (("A", "P"), ("P", "F"), ("S", "F"), ("D", "Q"), ("Q", "F")):
        _seg(ax, z[a], z[b], **kw)
    if labels:
        for k in "PQF":
            ax.annotate(k, (z[k].real, z[k].imag), xytext=(4, 4),
                        textcoords="offset points")
    return z


def plot_focal_linkage(sixbar, gamma: float = 0.0, *, show_fourbar: bool = True,
                       ax=None, name: str | None = "focal_linkage"):
    """Figs. 7/8: the four-bar ABCD (dashed) and its focal six-bar APFSDQF."""
    from kinsym.focal.position import fourbar_sigma2, joints

    fig, ax = new_axes(ax, equal=True)
    st = joints(sixbar, gamma)
    z = _draw_sixbar(ax, st)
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
        for k, w in (("B", B), ("C", C)):
            ax.annotate(k, (w.real, w.imag), xytext=(4, 4), textcoords="offset points")
    _seg(ax, 0j, fb.d + 0j, color="k", lw=1)
    for k in "ADS":
        _pivot(ax, z[k], k)
    ax.set_title(f"focal six-bar, s = {sixbar.s:g}, "
                 f"gamma = {np.degrees(gamma):.1f} deg")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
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
    ax.set_title(f"extreme positions: gamma1 = {np.degrees(g1):.2f}, "
                 f"gamma2 = {np.degrees(g2):.2f} deg")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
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
    ax.set_title(f"general form: mu = {gf.mu_g:.4f}, varphi1 = "
                 f"{np.degrees(gf.varphi1):.0f}, "
                 f"varphi2 = {np.degrees(gf.varphi2):.0f} deg")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return finish(fig, ax, name)


def plot_focal_strip(sixbar, phi1_values_deg=(-40, -20, 0, 15, 31.1918), *,
                     name: str | None = "focal_strip"):
    """A strip of configurations across the steering range (four-bar dashed)."""
    import matplotlib.pyplot as plt

    from kinsym.focal.position import gamma_from_phi1

    fig, axes = plt.subplots(1, len(phi1_values_deg),
                             figsize=(2.6 * len(phi1_values_deg), 3.2))
    for ax, ph in zip(axes, phi1_values_deg, strict=True):
        g = gamma_from_phi1(sixbar, np.radians(ph))
        plot_focal_linkage(sixbar, g, ax=ax, name=None)
        ax.set_title(f"phi1 = {ph:g} deg", fontsize=9)
        ax.set_xlabel("")
        ax.set_ylabel("")
    fig.tight_layout()
    return finish(fig, axes, name)


def plot_quality_curve(curve, *, paper_max: float | None = 0.83, ax=None,
                       name: str | None = "focal_quality"):
    """Fig. 11: transmission quality Q_l, Q_r against s."""
    fig, ax = new_axes(ax)
    ok = curve.ok
    ax.plot(curve.s[ok], curve.Q_l[ok], label="Q_l")
    ax.plot(curve.s[ok], curve.Q_r[ok], ls="--", label="Q_r")
    i = curve.argmax()
    ax.plot([curve.s[i]], [curve.Q_l[i]], "o", color=COLORS[2],
            label=f"max {curve.Q_l[i]:.4f} at s = {curve.s[i]:.3f}")
    if paper_max is not None:
        ax.axhline(paper_max, color="0.5", lw=0.8, ls=":", label=f"paper {paper_max}")
    ax.set_xlabel("s (m)")
    ax.set_ylabel("transmission quality")
    ax.legend()
    return finish(fig, ax, name)


def plot_io_deviation(check, *, ax=None, name: str | None = "focal_io_deviation"):
    """Simulated six-bar DQ angle minus the four-bar's DC angle vs gamma."""
    fig, ax = new_axes(ax)
    dev = np.degrees(np.angle(np.exp(1j * (check.theta2 - check.sigma2))))
    ax.plot(np.degrees(check.gamma), dev)
    ax.set_xlabel("gamma (deg)")
    ax.set_ylabel("theta2 - sigma2 (deg)")
    ax.set_title(f"max |deviation| = {check.max_io_deviation_deg:.2e} deg")
    return finish(fig, ax, name)
