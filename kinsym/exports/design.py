"""Write a vehicle design: design.md (one-page summary), design.json (the dict
of ``to_dict()``), joints.csv (joint coordinates over the steering range),
design.png (overview), design.svg (dimensioned drawing) and design.gif (the
four-bar and six-bar moving with the wheels)."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from kinsym.design.built import EXPLAIN, JOINTS, explain_label, joint_states
from kinsym.design.vehicle import VehicleDesign, rules
from kinsym.export import atomic_folder, check_out_dir
from kinsym.markdown_table import table

__all__ = ["write_design", "markdown", "text_summary", "write_joints_csv",
           "FILES", "CSV_STEPS"]

FILES = ("design.md", "design.json", "joints.csv", "design.png", "design.svg",
         "design.gif")
CSV_STEPS = 81  # rows of joints.csv, uniform in phi1 over the range


def _row(name, value, unit="", fmt=".4f"):
    v = f"{value:{fmt}}" if isinstance(value, float) else str(value)
    return (name, v, unit)


def _built_section(b: dict) -> list[str]:
    L = ["## What gets built", "", b["mechanism"] + ".", "",
         f"Frame: {b['frame']}.", ""]
    L += table(("link", "length (mm)"),
               [(k, f"{v:.1f}") for k, v in b["link_lengths_mm"].items()])
    L += ["", "Joint coordinates (mm; B and C belong to the theoretical "
          "four-bar):", ""]
    L += table(("position", "phi1 (deg)", "phi2 (deg)", *JOINTS),
               [(pos.replace("_", " "), f"{j['phi1_deg']:.2f}", f"{j['phi2_deg']:.2f}",
                 *(f"{j[k][0]:.1f}, {j[k][1]:.1f}" for k in JOINTS))
                for pos, j in b["joints_mm"].items()])
    L += [""]
    L += table(("loop", "min transmission angle (deg)", "max (deg)"),
               [(k, f"{v['min_deg']:.1f}", f"{v['max_deg']:.1f}")
                for k, v in b["transmission_angle_extremes_deg"].items()])
    tc = b["turning_circle"]
    err = np.abs(b["ackermann_curve"]["outer_error_deg"])
    L += ["", f"Turning-circle diameter at the outer kingpin: "
          f"{tc['diameter_m']:.2f} m (left lock {tc['left_lock_m']:.2f} m, right "
          f"lock {tc['right_lock_m']:.2f} m).", "",
          f"Ackermann error (outer wheel, built minus ideal): max "
          f"{float(err.max()):.4f} deg over both turns; the curve is in "
          "design.json (`built.ackermann_curve`) and design.png.", ""]
    L += ["## Warnings", ""]
    L += [f"- {w}" for w in b["warnings"]] or ["- none (thresholds: "
                                               + ", ".join(f"{k} {v:g}" for k, v in
                                                           b["thresholds"].items())
                                               + ")"]
    return L


def markdown(d: VehicleDesign) -> str:
    """The one-page summary: inputs, what gets built, the theoretical
    four-bar, six-bar, drive, candidates, rules and the words explained."""
    c, out = d.choice, d.to_dict()
    L = [f"# Steering design: wheelbase {d.wheelbase:g} m, track {d.track:g} m, "
         f"max inner {d.max_inner_deg:g} deg", "", "![design](design.png)", "",
         "![drawing](design.svg)", "", "![animation](design.gif)", ""]
    L += _built_section(out["built"])
    rows = [_row("rho = track / wheelbase (eq. 3b)", d.rho),
            _row("phi1 range", f"[{d.phi1_deg[0]:.4f}, {d.phi1_deg[1]:.4f}]", "deg"),
            _row("phi2 range", f"[{-d.phi1_deg[1]:.4f}, {-d.phi1_deg[0]:.4f}]",
                 "deg"),
            _row("data points n", d.n),
            _row("critical points of z", len(d.synthesis.critical_points)),
            _row("recommended", c.label),
            _row("theoretical four-bar (not built): a1 (kingpin track)", c.a1, "m"),
            _row("theoretical four-bar: a2 = a4", c.a2, "m"),
            _row("theoretical four-bar: a3 (negative: crossed)", c.a3, "m"),
            _row("theoretical four-bar: beta", c.beta_deg, "deg"),
            _row("structural error rms", c.rms_deg, "deg", ".5f"),
            _row("structural error max", c.max_deg, "deg", ".5f"),
            _row("four-bar balance (incl. a1)", c.fourbar_balance)]
    sb = out["sixbar"]
    if sb:
        rows += [_row("six-bar lambda root", d.root),
                 _row("six-bar s", sb["s"], "m"), _row("six-bar lambda", sb["lambda"]),
                 *(_row(k, sb[k], "m") for k in "mnpqr"),
                 _row("six-bar balance (incl. ground)", sb["balance"]),
                 _row("transmission quality Q_l, Q_r (eq. 30)",
                      f"{sb['Q_l']:.4f}, {sb['Q_r']:.4f}"),
                 _row("six-bar vs four-bar IO deviation", d.io_deviation_deg, "deg",
                      ".2e")]
    sp = out["spherical"]
    if sp:
        rows += [_row("drive k (eq. 33)", sp["k"], "1/(m rad)"),
                 _row("drive alpha1..alpha4", ", ".join(f"{sp[f'alpha{i}']:.3f}"
                                                        for i in range(1, 5)), "deg"),
                 _row("drive theta0, gamma0", f"{sp['theta0']:.3f}, {sp['gamma0']:.3f}",
                      "deg"),
                 _row("drive max / rms error", f"{sp['max_error_deg']:.4f} / "
                      f"{sp['rms_error_deg']:.4f}", "deg"),
                 _row("drive transmission quality", sp["transmission_quality"])]
    alt = out.get("other_root")
    if alt and "error" not in alt:
        rows += [_row("other lambda root: lambda, balance, min Q",
                      f"{alt['lambda']:.4f}, {alt['balance']:.3f}, "
                      f"{min(alt['Q_l'], alt['Q_r']):.4f}"),
                 _row("other root: drive max error", alt["drive_max_error_deg"], "deg")]
    L += ["", "## Numbers", ""] + table(("quantity", "value", "unit"), rows)
    L += ["", "## Candidates", ""]
    L += table(("#", "candidate", "beta (deg)", "a2 (m)", "a3 (m)", "rms (deg)",
                "max (deg)", "built balance"),
               [(i, k.label, f"{k.beta_deg:.4f}", f"{k.a2:.4f}", f"{k.a3:.4f}",
                 f"{k.rms_deg:.5f}", f"{k.max_deg:.5f}", f"{k.built_balance:.3f}")
                for i, k in enumerate(d.candidates)])
    L += ["", "## The words", ""] + [f"- {v}" for v in EXPLAIN.values()]
    L += [f"- '{k.label}': {explain_label(k.label)}" for k in d.candidates]
    L += ["", "## Rules and assumptions", ""] + [f"- {r}" for r in rules(d.root_mode)]
    L += [f"- note: {n}" for n in d.notes]
    return "\n".join(L) + "\n"


def text_summary(d: VehicleDesign, paths: list[Path] | None = None) -> str:
    """A few lines for the terminal: what gets built first."""
    from kinsym.design.built import (
        explain_label,
        sixbar_lengths_mm,
        transmission_extremes,
        turning_circle,
        warnings,
    )

    c, sb = d.choice, d.sixbar
    ext = transmission_extremes(d)
    L = [f"rho = {d.rho:.4f}, phi1 in [{d.phi1_deg[0]:.4f}, {d.phi1_deg[1]:.4f}] deg",
         f"built: focal six-bar ({d.root} lambda root = {sb.lambda_:.4f}), link "
         "lengths in mm:",
         "  " + ", ".join(f"{k} {v:.1f}" for k, v in sixbar_lengths_mm(sb).items()),
         f"  balance {sb.balance():.2f} (longest / shortest link); transmission "
         f"quality Q_l {c.sixbar_quality[0]:.3f}, Q_r {c.sixbar_quality[1]:.3f}",
         "transmission angle min..max (deg): "
         + "; ".join(f"{k} {v['min_deg']:.1f}..{v['max_deg']:.1f}"
                     for k, v in ext.items()),
         f"turning-circle diameter {turning_circle(d)['diameter_m']:.2f} m (outer "
         "kingpin)",
         f"steering error of '{c.label}' ({explain_label(c.label)}): rms "
         f"{c.rms_deg:.5f} deg, max {c.max_deg:.5f} deg",
         f"theoretical four-bar equivalent (not built): a2 = a4 = {c.a2:.4f} m, "
         f"a3 = {c.a3:.4f} m, beta = {c.beta_deg:.4f} deg"]
    if d.spherical is not None:
        L.append(f"spherical drive: max error {d.spherical.max_error_deg:.4f} deg, "
                 f"transmission quality {d.spherical.quality:.4f}")
    L += [f"warning: {w}" for w in warnings(d, ext)]
    L += [f"note: {n}" for n in d.notes]
    L += [f"wrote {p}" for p in paths or []]
    return "\n".join(L)


def write_joints_csv(d: VehicleDesign, path: str | Path,
                     steps: int = CSV_STEPS) -> Path:
    """Joint coordinates (mm) and wheel angles (deg) over the steering range,
    one row per phi1, uniform from lo to hi."""
    js = joint_states(d, np.linspace(*d.phi1_deg, steps))
    cols = ["phi1_deg", "phi2_deg", "phi2_ideal_deg", "gamma_deg"] + [
        f"{k}_{a}_mm" for k in JOINTS for a in "xy"]
    path = Path(path)
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for i in range(steps):
            w.writerow([f"{float(js[c][i]):.6f}" for c in cols])
    return path


def write_design(d: VehicleDesign, out_dir: str | Path, progress=None) -> list[Path]:
    """Write FILES into ``out_dir`` all or nothing (:mod:`kinsym.export`:
    a temporary folder beside it, renamed into place once every file is
    complete); return their final paths.

    Raises InputError for an ``out_dir`` that cannot be a folder and
    OutputWriteError (``out_dir`` left as it was) when a write fails.
    """
    import matplotlib.pyplot as plt

    from kinsym.plotting.design import animate_design, plot_design, plot_drawing

    step = progress.step if progress is not None else (lambda _label: None)
    out = check_out_dir("out", out_dir)
    with atomic_folder(out) as tmp:
        paths = [tmp / f for f in FILES]
        step("writing design.md, design.json, joints.csv")
        paths[0].write_text(markdown(d))
        paths[1].write_text(json.dumps(d.to_dict(), indent=2))
        write_joints_csv(d, paths[2])
        step("drawing design.png and design.svg")
        fig, _axes = plot_design(d, name=None)
        try:
            fig.savefig(paths[3], dpi=100)
        finally:
            plt.close(fig)
        fig, _ax = plot_drawing(d, name=None)
        try:
            fig.savefig(paths[4])
        finally:
            plt.close(fig)
        step("animating design.gif")
        animate_design(d, paths[5])
    return [out / f for f in FILES]
