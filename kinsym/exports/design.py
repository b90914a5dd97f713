"""Write a vehicle design: design.md (one-page summary), design.json (the dict
of ``to_dict()``), joints.csv (joint coordinates over the steering range),
design.png (overview), design.svg (dimensioned drawing) and design.gif (the
four-bar and six-bar moving with the wheels)."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from kinsym.design.built import EXPLAIN, JOINTS, explain_label, joint_states
from kinsym.design.vehicle import VehicleDesign, rules
from kinsym.export import atomic_folder, check_out_dir
from kinsym.fmt import fixed
from kinsym.markdown_table import table

__all__ = ["write_design", "markdown", "text_summary", "write_joints_csv",
           "write_dxf", "FILES", "CSV_STEPS", "HARDPOINT_FILES",
           "hardpoint_markdown", "hardpoint_text", "comparison_lines",
           "write_hardpoint_dxf", "write_hardpoint_files",
           "write_hardpoint_design", "tolerance_lines", "certificate_lines",
           "tolerance_text"]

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
    L += ["", f"Turning-circle diameter at the outer kingpin: "
          f"{tc['diameter_m']:.2f} m (left lock {tc['left_lock_m']:.2f} m, right "
          f"lock {tc['right_lock_m']:.2f} m).", ""]
    L += _metrics_section(b["metrics"])
    L += ["## Warnings", ""]
    L += [f"- {w}" for w in b["warnings"]] or ["- none (thresholds: "
                                               + ", ".join(f"{k} {v:g}" for k, v in
                                                           b["thresholds"].items())
                                               + ")"]
    return L


def _num(v, places: int = 2) -> str:
    return "-" if v is None else fixed(v, places)


def _metrics_section(m: dict) -> list[str]:
    """The engineer's vocabulary, both turns, with every definition."""
    e, dfn = m["ackermann_error"], m["definitions"]
    L = ["## The engineer's numbers", "",
         f"Target: {m['target']['definition']}." if m["target"] else "", "",
         f"**Ackermann error: {fixed(e['deg'], 4)} deg** (at an inner angle of "
         f"{fixed(e['at_inner_deg'], 2)} deg, {e['turn']} turn). "
         f"{dfn['Ackermann error']}.", ""]
    locks = m["locks"]
    rows = []
    for key, unit, get in (
            ("steer angle, left wheel (ISO 8855)", "deg",
             lambda v: v["iso8855_steer_deg"]["left_deg"]),
            ("steer angle, right wheel (ISO 8855)", "deg",
             lambda v: v["iso8855_steer_deg"]["right_deg"]),
            ("inner wheel", "deg", lambda v: v["inner_deg"]),
            ("outer wheel", "deg", lambda v: v["outer_deg"]),
            ("outer wheel the target asks for", "deg",
             lambda v: v["target_outer_deg"]),
            ("mean steer angle", "deg", lambda v: v["mean_steer_deg"]),
            ("toe-out (inner - outer)", "deg", lambda v: v["toe_out_deg"]),
            ("steering-wheel angle", "deg", lambda v: v["steering_wheel_deg"])):
        rows.append((key, *(_num(get(locks[k])) for k in locks), unit))
    for name in dfn["turning"]:
        rows.append((f"{name} (SAE J695)", *(_num(locks[k]["turning_m"][name], 3)
                                              for k in locks), "m"))
    for name in dfn["Ackermann percentage"]:
        rows.append((f"Ackermann percentage: {name}",
                     *(_num(locks[k]["ackermann_percent"][name], 1) for k in locks),
                     "%"))
    L += table(("quantity", "left lock", "right lock", "unit"), rows)
    toe = m["toe_out_on_turns"]
    ref = toe["reference_outer_deg"]
    L += ["", f"Toe-out on turns with the outer wheel at {fixed(ref, 1)} deg: inner "
          f"{_num(toe['right_turn']['inner_deg'])} deg on a right turn, "
          f"{_num(toe['left_turn']['inner_deg'])} deg on a left turn (the target "
          f"asks for {_num(toe['target_inner_deg'])} deg).", ""]
    dims = m.get("vehicle_dims_m") or {}
    if dims:
        L += ["Sizes the kinematics does not know (assumed unless given): "
              + ", ".join(f"{k.removesuffix('_m').replace('_', ' ')} "
                          f"{'-' if v is None else v} m" for k, v in dims.items()
                          if k != "assumed") + ".", ""]
    L += ["Definitions:", ""]
    L += [f"- steer angle: {dfn['steer angle']}",
          f"- toe-out on turns: {dfn['toe-out on turns']}",
          f"- steering-wheel angle: {dfn['steering-wheel angle']}"]
    L += [f"- {k}: {v}" for k, v in dfn["turning"].items()]
    L += [f"- Ackermann percentage, {k}: {v}"
          for k, v in dfn["Ackermann percentage"].items()]
    return L + [""]


def _buildability_section(v: dict) -> list[str]:
    head = ("**Buildable.**" if v["buildable"] else
            f"**NOT BUILDABLE** (written with --allow-unbuildable): {v['reason']}")
    L = ["## Buildability", "", head, ""]
    L += table(("check", "verdict", "value"),
               [(c["check"], "ok" if c["ok"] else "FAILS", c["value"])
                for c in v["checks"]])
    L += ["", f"Rules (mu_min = {fixed(v['mu_min_deg'], 1)} deg):", ""]
    return L + [f"- {r}" for r in v["rules"]] + [""]


def markdown(d: VehicleDesign) -> str:
    """The one-page summary: inputs, what gets built, the theoretical
    four-bar, six-bar, drive, candidates, rules and the words explained."""
    c, out = d.choice, d.to_dict()
    L = [f"# Steering design: wheelbase {d.wheelbase:g} m, track {d.track:g} m, "
         f"max inner {d.max_inner_deg:g} deg", "", "![design](design.png)", "",
         "![drawing](design.svg)", "", "![animation](design.gif)", ""]
    L += _buildability_section(out["buildability"])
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
            _row("four-bar structural error rms (Sec. 2.4, phi2 at equal phi1)",
                 c.rms_deg, "deg", ".5f"),
            _row("four-bar structural error max (Sec. 2.4, phi2 at equal phi1)",
                 c.max_deg, "deg", ".5f"),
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
    from kinsym.design.buildability import buildability
    from kinsym.design.built import (
        engineer_metrics,
        explain_label,
        sixbar_lengths_mm,
        transmission_extremes,
        turning_circle,
        warnings,
    )

    c, sb = d.choice, d.sixbar
    ext = transmission_extremes(d)
    verdict = buildability(d, d.mu_min_deg)
    m = engineer_metrics(d)
    e = m["ackermann_error"]
    L = ["buildable: yes" if verdict.buildable else
         f"buildable: NO (written anyway): {verdict.first_failure.message}",
         f"target: {d.target.definition()}",
         f"Ackermann error {fixed(e['deg'], 4)} deg (largest |outer - target "
         "outer| at the same inner angle, both turns)",
         f"rho = {d.rho:.4f}, phi1 in [{d.phi1_deg[0]:.4f}, {d.phi1_deg[1]:.4f}] deg",
         f"built: focal six-bar ({d.root} lambda root = {sb.lambda_:.4f}), link "
         "lengths in mm:",
         "  " + ", ".join(f"{k} {v:.1f}" for k, v in sixbar_lengths_mm(sb).items()),
         f"  balance {sb.balance():.2f} (longest / shortest link); transmission "
         f"quality Q_l {c.sixbar_quality[0]:.3f}, Q_r {c.sixbar_quality[1]:.3f}",
         "transmission angle min..max (deg): "
         + "; ".join(f"{k} {v['min_deg']:.1f}..{v['max_deg']:.1f}"
                     for k, v in ext.items()),
         f"turning-circle diameter {turning_circle(d)['diameter_m']:.2f} m (outer "
         "kingpin); SAE J695 turning diameter "
         f"{fixed(m['turning_m']['turning diameter'], 2)} m, kerb-to-kerb "
         f"{fixed(m['turning_m']['kerb-to-kerb'], 2)} m, wall-to-wall "
         f"{fixed(m['turning_m']['wall-to-wall'], 2)} m",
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


def write_dxf(d: VehicleDesign, path: str | Path) -> Path:
    """The built six-bar as a DXF drawing in mm (ezdxf, kinsym[cad]): layer
    LINKS holds one LINE per link straight ahead (AP, PF, SF, QF, DQ) and
    GROUND the line A-D; JOINTS a circle of 5 mm radius at each joint;
    LEFT_LOCK and RIGHT_LOCK the links at the locks; TYRES the tyre
    envelopes straight ahead; TEXT each link's name and length."""
    import ezdxf

    from kinsym.design.buildability import LINKS

    doc = ezdxf.new("R2010", setup=True)
    doc.units = ezdxf.units.MM
    msp = doc.modelspace()
    for name, colour in (("LINKS", 5), ("GROUND", 7), ("JOINTS", 1),
                         ("LEFT_LOCK", 3), ("RIGHT_LOCK", 6), ("TYRES", 8),
                         ("TEXT", 7)):
        doc.layers.add(name, color=colour)
    lo, hi = d.phi1_deg
    js = joint_states(d, [0.0, lo, hi])

    def at(k, i):
        return (float(js[f"{k}_x_mm"][i]), float(js[f"{k}_y_mm"][i]))

    for u, v in LINKS:
        msp.add_line(at(u, 0), at(v, 0), dxfattribs={"layer": "LINKS"})
        for i, layer in ((1, "LEFT_LOCK"), (2, "RIGHT_LOCK")):
            msp.add_line(at(u, i), at(v, i), dxfattribs={"layer": layer})
        (x0, y0), (x1, y1) = at(u, 0), at(v, 0)
        length = float(np.hypot(x1 - x0, y1 - y0))
        msp.add_text(f"{u}{v} = {length:.2f} mm", height=12.0,
                     dxfattribs={"layer": "TEXT"}).set_placement(
            ((x0 + x1) / 2, (y0 + y1) / 2))
    msp.add_line(at("A", 0), at("D", 0), dxfattribs={"layer": "GROUND"})
    for k in ("A", "S", "D", "P", "Q", "F"):
        msp.add_circle(at(k, 0), radius=5.0, dxfattribs={"layer": "JOINTS"})
    dims = d.dims
    half_l, half_w = dims.tyre_diameter_m * 500.0, dims.tyre_width_m * 500.0
    for K, sign in (("A", -1.0), ("D", 1.0)):
        cx, cy = at(K, 0)
        cx += sign * dims.scrub_m * 1000.0
        msp.add_lwpolyline([(cx - half_w, cy - half_l), (cx + half_w, cy - half_l),
                            (cx + half_w, cy + half_l), (cx - half_w, cy + half_l)],
                           close=True, dxfattribs={"layer": "TYRES"})
    path = Path(path)
    doc.saveas(path)
    return path


def write_design(d: VehicleDesign, out_dir: str | Path, progress=None,
                 dxf: bool = False, *, extra_md: list[str] | None = None,
                 extra_json: dict | None = None, more=None) -> list[Path]:
    """Write FILES into ``out_dir`` all or nothing (:mod:`kinsym.export`:
    a temporary folder beside it, renamed into place once every file is
    complete); return their final paths.

    ``extra_md`` lines are appended to design.md, ``extra_json`` merged into
    design.json, and ``more(folder)`` writes further files into the same
    temporary folder and returns their names.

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
        md = markdown(d)
        if extra_md:
            md += "\n" + "\n".join(extra_md).rstrip("\n") + "\n"
        paths[0].write_text(md)
        paths[1].write_text(json.dumps({**d.to_dict(), **(extra_json or {})},
                                       indent=2))
        write_joints_csv(d, paths[2])
        step("drawing design.png and design.svg")
        fig, _axes = plot_design(d, name=None)
        try:
            fig.savefig(paths[3], dpi=100)
        finally:
            plt.close(fig)
        fig, _ax = plot_drawing(d, name=None)
        try:
            with plt.rc_context({"svg.fonttype": "none"}):  # text stays text
                fig.savefig(paths[4])
        finally:
            plt.close(fig)
        step("animating design.gif")
        animate_design(d, paths[5])
        names = list(FILES)
        if dxf:
            write_dxf(d, tmp / "design.dxf")
            names.append("design.dxf")
        if more is not None:
            names += more(tmp)
    return [out / f for f in names]


# -- the trapezoid and the rack-and-pinion ------------------------------------

HARDPOINT_FILES = ("design.md", "design.json", "design.png")


def _mm(p) -> str:
    return f"{p[0] * 1000:.1f}, {p[1] * 1000:.1f}"


def hardpoint_markdown(hd, extra: list[str] | None = None,
                       title: bool = True) -> str:
    """The one-page summary of a trapezoid or rack-and-pinion
    (:class:`kinsym.design.mechanisms.HardpointDesign`)."""
    from kinsym.design.mechanisms import (
        ERROR_DEFINITION,
        MECHANISM_NAMES,
        TRANSMISSION_DEFINITION,
    )

    d = hd.to_dict()
    stem = hd.mechanism if not title else "design"
    L = ([f"# Steering design: {MECHANISM_NAMES[hd.mechanism]}, wheelbase "
          f"{hd.wheelbase_m:g} m, track {hd.track_m:g} m, max inner "
          f"{hd.max_inner_deg:g} deg", ""] if title else
         [f"## {MECHANISM_NAMES[hd.mechanism]}", ""])
    L += [f"![{hd.mechanism}]({stem}.png)", ""]
    v = d["buildability"]
    head = ("**Buildable.**" if v["buildable"] else
            f"**NOT BUILDABLE**: {v['reason']}")
    L += [head, ""]
    L += table(("check", "verdict", "value"),
               [(c["check"], "ok" if c["ok"] else "FAILS", c["value"])
                for c in v["checks"]])
    L += ["", f"**Maximum steering error: {fixed(hd.max_error_deg, 4)} deg** "
          f"({ERROR_DEFINITION}).", "",
          f"Least transmission angle: {fixed(hd.min_transmission_angle_deg, 2)} "
          f"deg ({TRANSMISSION_DEFINITION}; limit "
          f"{fixed(hd.mu_min_limit_deg, 1)} deg).", "",
          "Hardpoints straight ahead (mm; x lateral, positive right; y "
          "forward; kingpins at (-t/2, 0) and (t/2, 0)):", ""]
    L += table(("point", "x, y (mm)"), [(k, _mm(p))
                                        for k, p in hd.hardpoints_m.items()])
    L += ["", *table(("length", "mm"), [(k.replace("_", " "), f"{v * 1000:.1f}")
                                        for k, v in hd.lengths_m.items()]), ""]
    L += ["Packaging box (units of the kingpin track t): "
          + "; ".join(f"{k} [{lo:g}, {hi:g}]" for k, (lo, hi) in hd.box.items())
          + ".", ""]
    ex = d
    if hd.mechanism == "trapezoid":
        L += [f"Design: beta = {fixed(ex['beta_deg'], 4)} deg, a2 = "
              f"{fixed(ex['a2_t'], 5)} t, a3 = {fixed(ex['a3_t'], 5)} t (Sec. 2, "
              f"a1 = t); {ex['design_rule']}. Sec. 2 structural error over that "
              f"range at most {fixed(ex['structural_max_deg'], 4)} deg.", ""]
    else:
        L += ["Every local optimum found in the box (best first):", ""]
        L += table(("#", "max error (deg)", "mu_min (deg)", "seed"),
                   [(i, _num(o["max_error_deg"], 4),
                     _num(o["min_transmission_angle_deg"], 2), o["seed"])
                    for i, o in enumerate(ex["local_optima"])])
        fam = ex["cognate_family_p"]
        proof = ex.get("critical_points_proof") or {}
        state = "complete" if proof.get("complete") else "completeness not proven"
        L += ["", f"Least-squares critical points: {ex['critical_points']}"
              + (f" ({state}: {proof['proof']})" if proof.get("proof") else "")
              + ". "
              + ("Cognate family in the box (steers identically): p in "
                 f"[{fixed(fam[0], 4)}, {fixed(fam[1], 4)}] t." if fam else
                 "No cognate family member other than the optimum fits the box."),
              ""]
    L += ["Rules:", ""] + [f"- {r}" for r in v["rules"]]
    L += [f"- note: {n}" for n in hd.notes]
    L += ["", *(extra or [])]
    return "\n".join(L).rstrip("\n") + "\n"


def hardpoint_text(hd) -> str:
    """A few lines for the terminal."""
    from kinsym.design.mechanisms import MECHANISM_NAMES

    v = hd.buildability()
    L = [f"mechanism: {MECHANISM_NAMES[hd.mechanism]}",
         "buildable: yes" if v["buildable"] else
         f"buildable: NO (written anyway): {v['reason']}",
         f"max steering error {fixed(hd.max_error_deg, 4)} deg (outer - target "
         f"outer at the same inner angle, inner 0..{hd.max_inner_deg:g} deg, "
         "both turns)",
         f"least transmission angle {fixed(hd.min_transmission_angle_deg, 2)} deg "
         f"(limit {fixed(hd.mu_min_limit_deg, 1)} deg)",
         ", ".join(f"{k.replace('_', ' ')} {v * 1000:.1f} mm"
                   for k, v in hd.lengths_m.items()),
         "hardpoints straight ahead (mm; x right, y forward): "
         + "; ".join(f"{k} {_mm(p)}" for k, p in hd.hardpoints_m.items())]
    if hd.mechanism == "rack-and-pinion":
        L.append(f"local optima in the box: {len(hd.extra['local_optima'])}")
    else:
        L.append(f"design beta = {fixed(hd.extra['beta_deg'], 4)} deg, a2 = "
                 f"{fixed(hd.extra['a2_t'], 5)} t (Sec. 2, a1 = t)")
    L += [f"note: {n}" for n in hd.notes]
    return "\n".join(L)


def comparison_lines(rows: list[dict]) -> list[str]:
    """The mechanisms side by side, as Markdown table lines."""
    from kinsym.design.mechanisms import ERROR_DEFINITION

    out = table(("mechanism", "max error (deg)", "mu_min (deg)", "buildable",
                 "stroke / links"),
                [(r["mechanism"], _num(r.get("max_error_deg"), 4),
                  _num(r.get("min_transmission_angle_deg"), 2),
                  "-" if "error" in r else ("yes" if r["buildable"] else "no"),
                  r.get("error") or r["size"]) for r in rows])
    return out + ["", f"max error: {ERROR_DEFINITION}; mu_min: the least "
                  "transmission angle from dead centre over the built loops.", ""]


def write_hardpoint_dxf(hd, path: str | Path) -> Path:
    """A trapezoid or rack-and-pinion as a DXF drawing in mm (ezdxf,
    kinsym[cad]): LINKS the arms and tie rods straight ahead, GROUND the
    kingpin line, RACK the rack between its joints, JOINTS a 5 mm circle at
    every hardpoint, LEFT_LOCK and RIGHT_LOCK the links at the locks, TEXT
    each link's name and length."""
    import ezdxf

    from kinsym.design.mechanisms import joint_positions

    doc = ezdxf.new("R2010", setup=True)
    doc.units = ezdxf.units.MM
    msp = doc.modelspace()
    for name, colour in (("LINKS", 5), ("GROUND", 7), ("RACK", 2), ("JOINTS", 1),
                         ("LEFT_LOCK", 3), ("RIGHT_LOCK", 6), ("TEXT", 7)):
        doc.layers.add(name, color=colour)
    rack = "R_L" in hd.hardpoints_m
    links = [("K_L", "A_L"), ("K_R", "A_R")] + (
        [("A_L", "R_L"), ("A_R", "R_R")] if rack else [("A_L", "A_R")])
    mx = hd.max_inner_deg
    poses = {"LINKS": (joint_positions(hd, [0.0], "left"), 0),
             "LEFT_LOCK": (joint_positions(hd, [mx], "left"), 0),
             "RIGHT_LOCK": (joint_positions(hd, [mx], "right"), 0)}
    for layer, (js, i) in poses.items():
        def at(k, js=js, i=i):
            return (float(js[k][i][0]) * 1000.0, float(js[k][i][1]) * 1000.0)

        for u, v in links:
            msp.add_line(at(u), at(v), dxfattribs={"layer": layer})
            if layer == "LINKS":
                (x0, y0), (x1, y1) = at(u), at(v)
                msp.add_text(f"{u}-{v} = {math.hypot(x1 - x0, y1 - y0):.2f} mm",
                             height=8.0, dxfattribs={"layer": "TEXT"}
                             ).set_placement(((x0 + x1) / 2, (y0 + y1) / 2))
        if rack:
            msp.add_line(at("R_L"), at("R_R"), dxfattribs={
                "layer": "RACK" if layer == "LINKS" else layer})
    js = poses["LINKS"][0]
    msp.add_line(tuple(js["K_L"][0] * 1000.0), tuple(js["K_R"][0] * 1000.0),
                 dxfattribs={"layer": "GROUND"})
    for k in hd.hardpoints_m:
        msp.add_circle(tuple(js[k][0] * 1000.0), radius=5.0,
                       dxfattribs={"layer": "JOINTS"})
    path = Path(path)
    doc.saveas(path)
    return path


def write_hardpoint_files(hd, folder: Path, stem: str, *, dxf: bool = False,
                          extra_md: list[str] | None = None,
                          extra_json: dict | None = None, title: bool = True
                          ) -> list[str]:
    """``stem``.md, .json, .png (and .dxf) of one trapezoid or rack into
    ``folder``; return the names written."""
    import matplotlib.pyplot as plt

    from kinsym.plotting.design import plot_hardpoint_design

    names = [f"{stem}.md", f"{stem}.json", f"{stem}.png"]
    md = hardpoint_markdown(hd, extra_md, title=title)
    if stem != "design":
        md = md.replace("(design.png)", f"({stem}.png)")
    (folder / names[0]).write_text(md)
    (folder / names[1]).write_text(json.dumps(
        {**hd.to_dict(), **(extra_json or {})}, indent=2, allow_nan=False))
    fig, _axes = plot_hardpoint_design(hd, name=None)
    try:
        fig.savefig(folder / names[2], dpi=100)
    finally:
        plt.close(fig)
    if dxf:
        write_hardpoint_dxf(hd, folder / f"{stem}.dxf")
        names.append(f"{stem}.dxf")
    return names


def write_hardpoint_design(hd, out_dir: str | Path, *, dxf: bool = False,
                           extra_md: list[str] | None = None,
                           extra_json: dict | None = None) -> list[Path]:
    """HARDPOINT_FILES (and design.dxf) of a trapezoid or rack into
    ``out_dir``, all or nothing (:func:`kinsym.export.atomic_folder`)."""
    out = check_out_dir("out", out_dir)
    with atomic_folder(out) as tmp:
        names = write_hardpoint_files(hd, tmp, "design", dxf=dxf,
                                      extra_md=extra_md, extra_json=extra_json)
    return [out / f for f in names]


def tolerance_lines(block: dict, rows: list[dict]) -> list[str]:
    """The ``tolerance`` block and the ranked sensitivity table
    (:func:`kinsym.tolerance.sensitivity_table`) as Markdown lines."""
    m = block["max_error_deg"]
    L = ["## Tolerances", "",
         f"{block['mechanism']}: {block['class']}, {block['mode']}, "
         f"{block['samples']} seeded Monte Carlo samples. Maximum steering "
         f"error p50 {fixed(m['p50'], 3)}, p95 {fixed(m['p95'], 3)}, p99 "
         f"{fixed(m['p99'], 3)}, max {fixed(m['max'], 3)} deg; sd at the widest "
         f"angle: first order {fixed(block['first_order_sd_deg'], 4)}, Monte "
         f"Carlo {fixed(block['monte_carlo_sd_deg'], 4)} deg.", "",
         "Which dimension matters (first-order share of the variance at the "
         "widest angle):", ""]
    L += table(("dimension", "partial", "unit", "+- tolerance", "|partial x T| "
                "(deg)", "share (%)"),
               [(r["dimension"], fixed(r["partial"], 4), r["unit"],
                 fixed(r["tolerance"], 3) + (" deg" if r["unit"] == "deg/deg"
                                             else " mm"),
                 fixed(r["contribution_deg"], 4),
                 fixed(r["variance_share_percent"], 1)) for r in rows])
    return L + [""]


def certificate_lines(cert: dict, least_squares: dict | None) -> list[str]:
    """The certified minimax [L, U] beside the least-squares optimum, as
    lines (Markdown-safe text)."""
    box = cert["box"]
    mu = "" if cert["mu_min_deg"] is None else \
        f", mu >= {fixed(cert['mu_min_deg'], 1)} deg"
    L = [f"Certified minimax of the trapezoid (Sec. 2 structural error over "
         f"phi1 in [{fixed(cert['phi1_range_deg'][0], 4)}, "
         f"{fixed(cert['phi1_range_deg'][1], 4)}] deg) over beta in "
         f"[{box['beta_deg'][0]:g}, {box['beta_deg'][1]:g}] deg, a2 in "
         f"[{box['a2'][0]:g}, {box['a2'][1]:g}] (a1 = 1){mu}: max error in "
         f"[{cert['lower_deg']:.6f}, {cert['upper_deg']:.6f}] deg "
         f"({'closed' if cert['closed'] else 'not closed'}; proven), attained "
         f"by beta = {cert['design']['beta_deg']:.6f} deg, a2 = "
         f"{cert['design']['a2']:.6f}."]
    if least_squares is not None and least_squares["max_error_deg"] is not None:
        ls = least_squares
        inside = (box["beta_deg"][0] <= ls["beta_deg"] <= box["beta_deg"][1]
                  and box["a2"][0] <= ls["a2"] <= box["a2"][1])
        L.append(f"Least-squares optimum (Sec. 2 global minimum of z, beta = "
                 f"{ls['beta_deg']:.4f} deg, a2 = {ls['a2']:.4f}"
                 + ("" if inside else "; outside the box: the theoretical "
                    "four-bar, whose arms the six-bar shortens")
                 + f"): max error {ls['max_error_deg']:.6f} deg over the same "
                 "range.")
    if isinstance(cert.get("proof_log"), str):
        L.append(f"Proof log: {cert['proof_log']} (kinsym verify-minimax "
                 f"{cert['proof_log']}).")
    return L


def tolerance_text(block: dict) -> str:
    """The tolerance block in one line for the terminal (the six-bar's line
    names no mechanism, as it always has)."""
    m = block["max_error_deg"]
    mech = block.get("mechanism", "")
    of = "" if mech.startswith("focal six-bar") else f" of the {mech}"
    return (f"tolerance {block['class']}{of} ({block['mode']}, {block['samples']} "
            "samples): max steering error p50 " + ", p95 ".join(
                fixed(m[k], 3) for k in ("p50", "p95"))
            + f", p99 {fixed(m['p99'], 3)}, max {fixed(m['max'], 3)} deg; sd at "
            f"left wheel {fixed(block['sd_at_left_wheel_deg'], 1)} deg: first "
            f"order {fixed(block['first_order_sd_deg'], 3)}, Monte Carlo "
            f"{fixed(block['monte_carlo_sd_deg'], 3)} deg")
