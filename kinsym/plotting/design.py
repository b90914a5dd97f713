"""Pictures of a vehicle design: the one-page figure, the dimensioned drawing
of what gets built, the Ackermann error curve and the steering animation.

Geometry comes from :mod:`kinsym.design.built` (joint coordinates in mm in
the frame of Fig. 7: A at the origin, D on +x, +y forward)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from kinsym.design.built import (
    JOINTS,
    ackermann_curve,
    joint_states,
    linkage_states,
)
from kinsym.design.target_fit import target_structural_error
from kinsym.fmt import fixed
from kinsym.fourbar.structural import structural_error
from kinsym.plotting.animation import Animation
from kinsym.plotting.manifest import figure_manifest
from kinsym.plotting.style import COLORS, finish, house_style, label, new_axes

__all__ = ["plot_design", "plot_candidate_errors", "plot_ackermann",
           "plot_drawing", "animate_design", "animate_linkage",
           "linkage_animation", "design_animation", "design_animation_manifest",
           "text_boxes", "overlapping_texts", "plot_hardpoint_design"]

_SIX = (("A", "P"), ("P", "F"), ("S", "F"), ("D", "Q"), ("Q", "F"))
_FOUR = (("A", "B"), ("B", "C"), ("D", "C"))


def plot_candidate_errors(design, ax=None, name: str | None = None):
    """Structural error phi2_linkage - phi2_steering (deg) of every candidate,
    the recommended one bold."""
    fig, ax = new_axes(ax)
    lo, hi = design.phi1_deg
    target = getattr(design, "target", None)
    # the recommended curve is drawn last, on top: a candidate that converged
    # to the same linkage cannot hide it
    order = [i for i in range(len(design.candidates)) if i != design.recommended]
    for i in [*order, design.recommended]:
        c = design.candidates[i]
        if target is None or target.is_paper:
            se = structural_error(c.x, c.y, design.rho, lo, hi)
        else:
            se = target_structural_error(c.x, c.y, target, design.wheelbase,
                                         design.track, lo, hi)
        rec = i == design.recommended
        ax.plot(np.degrees(se.phi1), np.degrees(se.error), color=COLORS[i % 8],
                lw=2.4 if rec else 1.2, ls="-" if rec else "--",
                zorder=5 if rec else 2,
                label=f"{c.label}{' (recommended)' if rec else ''}: max "
                f"{c.max_deg:.4f} deg")
    ax.axhline(0, color="0.5", lw=0.8)
    ax.set_xlabel(label("phi1", "deg") + ", left wheel")
    ax.set_ylabel(label("structural error", "deg"))
    ax.set_title("candidates: steering error over the range", fontsize=9)
    ax.legend(fontsize=7)
    return finish(fig, ax, name)


def plot_ackermann(design, ax=None, name: str | None = None):
    """Outer wheel angle against inner wheel angle (deg): the built linkage
    and the ideal of the steering condition (3a), with the error (deg) on a
    second axis."""
    fig, ax = new_axes(ax)
    cur = ackermann_curve(design)
    inner, outer = np.array(cur["inner_deg"]), np.array(cur["outer_deg"])
    ideal, err = np.array(cur["outer_ideal_deg"]), np.array(cur["outer_error_deg"])
    right = np.array(cur["phi1_deg"]) >= 0
    for sel, side, ls in ((right, "right turn", "-"), (~right, "left turn", "--")):
        ax.plot(inner[sel], outer[sel], ls, color=COLORS[0],
                label=f"built, {side}")
    ax.plot(inner, ideal, ":", color="k", lw=1.2, label="ideal (eq. 3a)")
    ax.set_xlabel(label("inner wheel angle", "deg"))
    ax.set_ylabel(label("outer wheel angle", "deg"))
    ax2 = ax.twinx()
    for sel, ls in ((right, "-"), (~right, "--")):
        ax2.plot(inner[sel], err[sel], ls, color=COLORS[1], lw=1.0)
    ax2.set_ylabel(label("outer angle error, built - ideal", "deg"), color=COLORS[1])
    ax.set_title("Ackermann error curve", fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    return finish(fig, ax, name)


def _z(js, i):
    return {k: complex(js[f"{k}_x_mm"][i], js[f"{k}_y_mm"][i]) for k in JOINTS}


def _wheel(ax, centre: complex, heading_deg: float, length: float, width: float,
           **kw):
    """A wheel outline at ``centre``, heading measured from +y clockwise."""
    h = np.radians(heading_deg)
    fwd = complex(np.sin(h), np.cos(h))
    side = complex(np.cos(h), -np.sin(h))
    pts = [centre + 0.5 * length * u * fwd + 0.5 * width * v * side
           for u, v in ((1, 1), (1, -1), (-1, -1), (-1, 1), (1, 1))]
    return ax.plot([p.real for p in pts], [p.imag for p in pts], **kw)[0]


def _links(ax, z, pairs, **kw):
    return [ax.plot([z[a].real, z[b].real], [z[a].imag, z[b].imag], **kw)[0]
            for a, b in pairs]


def plot_design(design, name: str | None = "design"):
    """Four panels: the four-bar (theoretical equivalent) and the focal
    six-bar that is built, straight ahead (mm); the Ackermann error curve;
    the candidates' structural errors. Returns (fig, axes)."""
    house_style()
    fig, axes = plt.subplots(2, 2, figsize=(12, 8.4))
    axes = axes.ravel()
    c = design.choice
    js = joint_states(design, [0.0])
    z = _z(js, 0)
    _links(axes[0], z, _FOUR, color=COLORS[1], marker="o", ms=3)
    axes[0].plot([0, z["D"].real], [0, 0], color="k", lw=2)
    for k in "ABCD":
        axes[0].annotate(k, (z[k].real, z[k].imag), xytext=(4, 4),
                         textcoords="offset points")
    axes[0].set_title(f"four-bar: theoretical equivalent (not built)\na2 = a4 = "
                      f"{c.a2 * 1e3:.0f} mm, a3 = {c.a3 * 1e3:.0f} mm, beta = "
                      f"{c.beta_deg:.2f} deg", fontsize=9)
    if design.sixbar is not None:
        _links(axes[1], z, _SIX, color=COLORS[0], marker="o", ms=4, lw=2)
        axes[1].plot([0, z["D"].real], [0, 0], color="k", lw=2)
        for k in "ASDPQF":
            axes[1].annotate(k, (z[k].real, z[k].imag), xytext=(4, 4),
                             textcoords="offset points")
        sb = design.sixbar
        axes[1].set_title(f"focal six-bar: what gets built ({design.root} root)\n"
                          f"s = {sb.s * 1e3:.0f} mm, lambda = {sb.lambda_:.3f}, "
                          f"balance {sb.balance():.2f}", fontsize=9)
    for ax in axes[:2]:
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel(label("x", "mm"))
        ax.set_ylabel(label("y, forward", "mm"))
    plot_ackermann(design, ax=axes[2])
    plot_candidate_errors(design, ax=axes[3])
    fig.suptitle(f"steering design: wheelbase {design.wheelbase:g} m, track "
                 f"{design.track:g} m, max inner {design.max_inner_deg:g} deg "
                 f"(rho = {design.rho:.4f})")
    fig.tight_layout()
    return finish(fig, axes, name)


def _dim(ax, p: complex, q: complex, text: str, offset: float, **kw):
    """A dimension line parallel to p-q, ``offset`` (mm) to its left."""
    u = (q - p) / abs(q - p)
    n = 1j * u * offset
    a, b = p + n, q + n
    ax.annotate("", (b.real, b.imag), (a.real, a.imag),
                arrowprops=dict(arrowstyle="<->", lw=0.7, color="0.25",
                                shrinkA=0, shrinkB=0))
    for e, f in ((p, a), (q, b)):
        ax.plot([e.real, f.real + 0.15 * n.real], [e.imag, f.imag + 0.15 * n.imag],
                color="0.5", lw=0.5)
    m = 0.5 * (a + b) + 0.12 * n
    ang = np.degrees(np.angle(u))
    if ang > 90 or ang < -90:
        ang -= 180 * np.sign(ang)
    return ax.text(m.real, m.imag, text, rotation=ang, ha="center",
                   va="center", fontsize=8, color="0.1", **kw)


def _tyre(ax, z, K: str, phi_deg: float, dims, **kw):
    """The tyre envelope (diameter x width, mm) around the wheel centre: the
    kingpin offset at the ground outboard of kingpin K (A left, D right)."""
    ang = np.radians(phi_deg)
    out = (-1.0 if K == "A" else 1.0) * complex(np.cos(ang), -np.sin(ang))
    centre = z[K] + out * dims.scrub_m * 1e3
    return _wheel(ax, centre, phi_deg, dims.tyre_diameter_m * 1e3,
                  dims.tyre_width_m * 1e3, **kw)


def text_boxes(fig) -> list:
    """Window extents (display units) of every visible text drawn in the
    axes of ``fig``: titles, labels of joints, dimensions and angles."""
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    boxes = []
    for ax in fig.axes:
        texts = [t for t in ax.texts if t.get_visible() and t.get_text()]
        texts += [t for t in (ax.title,) if t.get_text()]
        boxes += [(t.get_text(), t.get_window_extent(r)) for t in texts]
    return boxes


def overlapping_texts(fig) -> list[tuple[str, str]]:
    """Pairs of texts of ``fig`` whose boxes overlap (:func:`text_boxes`)."""
    b = text_boxes(fig)
    return [(b[i][0], b[j][0]) for i in range(len(b)) for j in range(i + 1, len(b))
            if b[i][1].overlaps(b[j][1])]


def _declutter(fig, ax, movable, steps: int = 60) -> None:
    """Push the movable texts of ``ax`` apart until no box overlaps another
    text's: each overlapping one moves away from the other, a few points at a
    time, deterministically."""
    r = fig.canvas.get_renderer()
    for _ in range(steps):
        fig.canvas.draw()
        others = [t for t in ax.texts if t.get_text()] + [ax.title]
        moved = False
        for t in movable:
            bt = t.get_window_extent(r)
            for o in others:
                if o is t:
                    continue
                bo = o.get_window_extent(r)
                if not bt.overlaps(bo):
                    continue
                dx = (bt.x0 + bt.x1 - bo.x0 - bo.x1) / 2
                dy = (bt.y0 + bt.y1 - bo.y0 - bo.y1) / 2
                norm = max(np.hypot(dx, dy), 1e-9)
                if norm < 1e-6:
                    dx, dy, norm = 0.0, 1.0, 1.0
                inv = ax.transData.inverted()
                x, y = ax.transData.transform(t.get_position())
                t.set_position(inv.transform((x + 4 * dx / norm, y + 4 * dy / norm)))
                moved = True
                break
        if not moved:
            return


def _pose_panel(ax, design, js, i: int, pose: str, dims) -> None:
    z = _z(js, i)
    track = abs(z["D"] - z["A"])
    _links(ax, z, _SIX, color=COLORS[0], marker="o", ms=3, lw=1.6)
    ax.plot([0, track], [0, 0], color="k", lw=2)
    for K, ph in (("A", js["phi1_deg"][i]), ("D", js["phi2_deg"][i])):
        _tyre(ax, z, K, float(ph), dims, color="0.35", lw=1.5)
    p1, p2, g = (float(js[k][i]) for k in ("phi1_deg", "phi2_deg", "gamma_deg"))
    ax.set_title(f"{pose}\nphi1 (left) = {fixed(p1, 2, 1)} deg, "
                 f"phi2 (right) = {fixed(p2, 2, 1)} deg\ngamma (SF) = "
                 f"{fixed(g, 2, 1)} deg", fontsize=8)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xticks([])
    ax.set_yticks([])
    for side in ax.spines.values():
        side.set_visible(False)


def plot_drawing(design, ax=None, name: str | None = None):
    """Dimensioned drawing of the built six-bar straight ahead (every link
    length and the pivot spacing in mm, the tyre envelopes at the wheel
    centres) beside the linkage at both locks with the wheel angles phi1,
    phi2 and the driving link's gamma. Texts never overlap (they are pushed
    apart); in an SVG they stay text. ``ax`` is ignored: the drawing has
    its own three panels."""
    from kinsym.design.metrics import VehicleDims

    house_style()
    dims = getattr(design, "dims", None) or VehicleDims()
    fig = plt.figure(figsize=(11.0, 7.0))
    ax = fig.add_axes([0.07, 0.08, 0.58, 0.80])
    side = [fig.add_axes([0.70, 0.52, 0.28, 0.36]),
            fig.add_axes([0.70, 0.06, 0.28, 0.36])]
    sb = design.sixbar
    lo, hi = design.phi1_deg
    js = joint_states(design, [0.0, lo, hi])
    z = _z(js, 0)
    track = abs(z["D"] - z["A"])
    off = 0.06 * track
    _links(ax, z, _SIX, color=COLORS[0], marker="o", ms=5, lw=2.2)
    ax.plot([0, track], [0, 0], color="k", lw=2.5)
    for k in "ASD":
        ax.plot([z[k].real], [z[k].imag], marker="^", ms=10, color="k")
    labels = [ax.annotate(k, (z[k].real, z[k].imag), xytext=(6, 6),
                          textcoords="offset points", fontsize=10, weight="bold")
              for k in "ASDPQF"]
    for K in ("A", "D"):
        _tyre(ax, z, K, 0.0, dims, color="0.35", lw=2)
    lengths = {("A", "P"): sb.m, ("D", "Q"): sb.n, ("P", "F"): sb.p,
               ("Q", "F"): sb.q, ("S", "F"): sb.r}
    centre = np.mean([z[k] for k in "ASDPQF"])
    dims_txt = []
    for (a, b), L in lengths.items():
        u = (z[b] - z[a]) / abs(z[b] - z[a])
        mid = 0.5 * (z[a] + z[b])
        out = abs(mid + 1j * u - centre) >= abs(mid - 1j * u - centre)
        dims_txt.append(_dim(ax, z[a], z[b], f"{a}{b} = {L * 1e3:.1f}",
                             off if out else -off))
    dims_txt.append(_dim(ax, z["A"], z["S"], f"AS = {sb.s * 1e3:.1f}", -2.5 * off))
    dims_txt.append(_dim(ax, z["S"], z["D"], f"SD = {(sb.d - sb.s) * 1e3:.1f}",
                         -2.5 * off))
    dims_txt.append(_dim(ax, z["A"], z["D"], f"AD = track = {sb.d * 1e3:.1f}",
                         -4.0 * off))
    ax.set_xlabel(label("x", "mm"))
    ax.set_ylabel(label("y, forward", "mm"))
    ax.set_title("focal six-bar straight ahead (phi1 = phi2 = gamma = 0 deg), "
                 f"dimensions in mm\nwheelbase {design.wheelbase * 1e3:.0f} mm, "
                 f"lambda = {sb.lambda_:.4f}; tyres "
                 f"{dims.tyre_diameter_m * 1e3:.0f} x {dims.tyre_width_m * 1e3:.0f}"
                 " mm", fontsize=9)
    ax.grid(False)
    ax.set_aspect("equal", adjustable="datalim")
    _pose_panel(side[0], design, js, 1, "left lock", dims)
    _pose_panel(side[1], design, js, 2, "right lock", dims)
    _declutter(fig, ax, [*dims_txt, *labels])
    return finish(fig, [ax, *side], name)


def _cycle(lo: float, hi: float, frames: int) -> np.ndarray:
    """phi1 (deg) through one steering cycle: 0 -> hi -> lo -> 0."""
    t = np.linspace(0.0, 1.0, frames, endpoint=False)
    return np.where(t < 0.25, 4 * t * hi,
                    np.where(t < 0.75, hi + (t - 0.25) * 2 * (lo - hi),
                             lo + (t - 0.75) * 4 * (-lo)))


def _animation(sixbar, phi1_deg, frames: int, title: str):
    """The animation's figure and its frame-drawing function ``draw(i)``."""
    house_style()
    js = linkage_states(sixbar, _cycle(*phi1_deg, frames))
    track = sixbar.d * 1e3
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.4))
    arts = []
    for ax, pairs, name, col in ((axes[0], _FOUR, "four-bar: theoretical "
                                  "equivalent", COLORS[1]),
                                 (axes[1], _SIX, "focal six-bar: built",
                                  COLORS[0])):
        keys = sorted({k for pr in pairs for k in pr})
        xs = np.concatenate([js[f"{k}_x_mm"] for k in keys])
        ys = np.concatenate([js[f"{k}_y_mm"] for k in keys])
        pad = 0.3 * track
        ax.set_xlim(min(xs.min(), -pad), max(xs.max(), track + pad))
        ax.set_ylim(min(ys.min(), -pad), max(ys.max(), pad))
        ax.set_aspect("equal", adjustable="box")
        ax.plot([0, track], [0, 0], color="k", lw=2)
        ax.set_title(name, fontsize=9)
        ax.locator_params(nbins=4)
        ax.set_xlabel(label("x", "mm"))
        ax.set_ylabel(label("y, forward", "mm"))
        z = _z(js, 0)
        lines = _links(ax, z, pairs, color=col, marker="o", ms=3, lw=1.8)
        wheels = [_wheel(ax, z[K], 0.0, 0.45 * track, 0.15 * track,
                         color="0.3", lw=2) for K in ("A", "D")]
        arts.append((ax, pairs, lines, wheels))
    sup = fig.suptitle("")

    def draw(i):
        z = _z(js, i)
        out = []
        for ax, pairs, lines, wheels in arts:
            for ln, (a, b) in zip(lines, pairs, strict=True):
                ln.set_data([z[a].real, z[b].real], [z[a].imag, z[b].imag])
            for j, (K, ang) in enumerate((("A", js["phi1_deg"][i]),
                                          ("D", js["phi2_deg"][i]))):
                wheels[j].remove()
                wheels[j] = _wheel(ax, z[K], ang, 0.45 * track, 0.15 * track,
                                   color="0.3", lw=2)
            out += lines + wheels
        sup.set_text(f"{title}{'; ' if title else ''}left wheel phi1 = "
                     f"{fixed(js['phi1_deg'][i], 2, 6)} deg, right wheel phi2 = "
                     f"{fixed(js['phi2_deg'][i], 2, 6)} deg")
        return out

    return fig, draw


def linkage_animation(sixbar, phi1_deg, path, *, frames: int = 24, fps: int = 8,
                      dpi: int = 60, title: str = "") -> Animation:
    """Write a GIF (matplotlib's Pillow writer) of a four-bar (theoretical)
    and its focal six-bar (built) moving through the steering range
    ``phi1_deg`` = (lo, hi) in deg, with the wheels at A and D (the folder of
    ``path`` is created if missing). Returns an
    :class:`~kinsym.plotting.animation.Animation`: in a notebook it shows as
    an inline ``<img>``, and it carries the manifest of the first frame."""
    from pathlib import Path

    from matplotlib.animation import FuncAnimation, PillowWriter

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, draw = _animation(sixbar, phi1_deg, frames, title)
    draw(0)
    manifest = figure_manifest(fig)
    anim = FuncAnimation(fig, draw, frames=frames, blit=False)
    anim.save(str(path), writer=PillowWriter(fps=fps), dpi=dpi)
    plt.close(fig)
    return Animation(path, manifest, frames=frames)


def animate_linkage(sixbar, phi1_deg, path, *, frames: int = 24, fps: int = 8,
                    dpi: int = 60, title: str = ""):
    """:func:`linkage_animation`, returning the GIF's path."""
    return linkage_animation(sixbar, phi1_deg, path, frames=frames, fps=fps,
                             dpi=dpi, title=title).path


def design_animation(design, path, *, frames: int = 24, fps: int = 8,
                     dpi: int = 60) -> Animation:
    """:func:`linkage_animation` of a vehicle design's six-bar over its
    steering range."""
    return linkage_animation(design.sixbar, design.phi1_deg, path, frames=frames,
                             fps=fps, dpi=dpi, title=_design_title(design))


def design_animation_manifest(design) -> dict:
    """The manifest of :func:`design_animation`'s first frame, without writing
    the GIF."""
    fig, draw = _animation(design.sixbar, design.phi1_deg, 2,
                           _design_title(design))
    draw(0)
    try:
        return figure_manifest(fig)
    finally:
        plt.close(fig)


def _design_title(design) -> str:
    return f"wheelbase {design.wheelbase:g} m, track {design.track:g} m"


def animate_design(design, path, *, frames: int = 24, fps: int = 8,
                   dpi: int = 60):
    """:func:`animate_linkage` of a vehicle design's six-bar over its
    steering range. Returns the path."""
    return design_animation(design, path, frames=frames, fps=fps, dpi=dpi).path


def plot_hardpoint_design(hd, name: str | None = None):
    """Two panels of a trapezoid or rack-and-pinion
    (:class:`kinsym.design.mechanisms.HardpointDesign`): the linkage straight
    ahead and at both locks with the tyres (mm; x lateral, y forward), and
    its steering error over the inner angle on both turns. Returns
    (fig, axes)."""
    from kinsym.design.mechanisms import MECHANISM_NAMES, error_curve, joint_positions

    house_style()
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    ax = axes[0]
    rack = "R_L" in hd.hardpoints_m
    links = [("K_L", "A_L"), ("K_R", "A_R")] + (
        [("A_L", "R_L"), ("R_L", "R_R"), ("R_R", "A_R")] if rack
        else [("A_L", "A_R")])
    mx = hd.max_inner_deg
    for (turn, inner), colour, lw, text in (
            (("left", 0.0), COLORS[0], 2.2, "straight ahead"),
            (("left", mx), COLORS[1], 1.0, f"left lock ({mx:g} deg inner)"),
            (("right", mx), COLORS[2], 1.0, f"right lock ({mx:g} deg inner)")):
        js = joint_positions(hd, [inner], turn)
        z = {k: complex(*(js[k][0] * 1000.0)) for k in hd.hardpoints_m}
        drawn = _links(ax, z, links, color=colour, lw=lw, marker="o", ms=3)
        drawn[0].set_label(text)
        for K, key in (("K_L", "delta_L"), ("K_R", "delta_R")):
            _wheel(ax, z[K], -float(js[key][0]), 632.0, 205.0, color=colour,
                   lw=0.6, ls=":")
    z0 = {k: complex(*(np.asarray(p) * 1000.0)) for k, p in hd.hardpoints_m.items()}
    for k, p in z0.items():
        ax.annotate(k.replace("_", ""), (p.real, p.imag), xytext=(4, 4),
                    textcoords="offset points", fontsize=8)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(label("x, lateral", "mm"))
    ax.set_ylabel(label("y, forward", "mm"))
    ax.set_title(f"{MECHANISM_NAMES[hd.mechanism]}\nleast transmission angle "
                 f"{fixed(hd.min_transmission_angle_deg, 1)} deg", fontsize=9)
    ax.legend(fontsize=7, loc="lower center")
    cur = error_curve(hd)
    ax = axes[1]
    ax.plot(cur["inner_deg"], cur["left_turn_deg"], color=COLORS[0],
            label="left turn")
    ax.plot(cur["inner_deg"], cur["right_turn_deg"], color=COLORS[3], ls="--",
            label="right turn")
    ax.axhline(0, color="0.5", lw=0.8)
    ax.set_xlabel(label("inner wheel angle", "deg"))
    ax.set_ylabel(label("steering error", "deg"))
    ax.set_title(f"outer - target outer at the same inner angle: max "
                 f"{fixed(hd.max_error_deg, 4)} deg", fontsize=9)
    ax.legend(fontsize=7)
    fig.suptitle(f"wheelbase {hd.wheelbase_m:g} m, track {hd.track_m:g} m, max "
                 f"inner {mx:g} deg")
    fig.tight_layout()
    return finish(fig, axes, name)
