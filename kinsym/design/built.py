"""What gets built, in an engineer's units: the recommended design as mm,
joint coordinates, transmission-angle extremes, the Ackermann error curve,
the turning circle and the warnings.

Frame (that of Sec. 3, Fig. 7): kingpin A at the origin, kingpin D on +x at
the kingpin track, +y forward; the left wheel turns about A by phi1, the right
about D by phi2, both positive clockwise seen from above (a right turn). The
four-bar ABCD is the theoretical equivalent of Sec. 2; the focal six-bar
APFSDQF (pivots A, S, D on the axle line) is what gets built.
"""

from __future__ import annotations

import math

import numpy as np

from kinsym.focal import fourbar_sigma2, gamma_from_phi1, joints, transmission_angles
from kinsym.fourbar import fourbar_kernels
from kinsym.spherical import spherical_kernels

__all__ = ["THRESHOLDS", "EXPLAIN", "explain_label", "sixbar_lengths_mm",
           "joint_states",
           "linkage_states",
           "transmission_extremes", "ackermann_curve", "turning_circle",
           "warnings", "built_dict", "JOINTS", "engineer_metrics",
           "TOE_REF_DEG", "MM"]

MM = 1000.0
JOINTS = ("A", "B", "C", "D", "S", "P", "Q", "F")  # B, C: four-bar (theoretical)
# Warnings below (or above) these stated values.
THRESHOLDS = {
    "transmission_quality_min": 0.5,  # eq. (30), six-bar loops and the drive
    "transmission_angle_min_deg": 30.0,  # any loop, anywhere in the range
    "balance_max": 5.0,  # longest / shortest link of the built six-bar
    "ackermann_error_max_deg": 0.5,  # built outer wheel against the ideal
    "drive_error_max_deg": 2.0,  # spherical drive against the six-bar's gamma
}
EXPLAIN = {
    "balance": "balance = longest link / shortest link of a mechanism (ground "
    "included); near 1 is compact and stiff, above 5 one link is very long or "
    "very short compared with the others",
    "rms": "rms = root-mean-square of the steering error over the range: the "
    "typical error",
    "minimax": "minimax = the linkage that makes the largest steering error "
    "over the range as small as possible; 'minimax from #i' starts from "
    "critical point i of the design error",
    "structural error": "structural error (Sec. 2.4) = the right wheel's "
    "angle phi2 the four-bar gives minus the one the target asks for, at the "
    "same left-wheel angle phi1; the design's one Ackermann error is defined "
    "separately (see the metrics)",
    "transmission quality": "transmission quality Q = mean of sin^2 of the "
    "transmission angle over the range (eq. 30): 1 is ideal, below 0.5 the "
    "linkage drives poorly",
    "transmission angle": "transmission angle = angle between the coupler and "
    "the driven link; 90 deg is ideal, near 0 or 180 deg the loop locks",
}


def explain_label(label: str) -> str:
    """A candidate's label in plain words."""
    i = label.split("#")[-1]
    if label.startswith("minimax"):
        return (f"the largest steering error made as small as possible, started "
                f"from critical point {i} of the design error")
    if label.startswith("rms optimum"):
        return (f"the least rms steering error, started from critical point {i} "
                "of the design error")
    return f"critical point {i} of the design error z, a minimum (eq. 10a)"


def sixbar_lengths_mm(sb) -> dict[str, float]:
    """Link lengths of the focal six-bar in mm, named by their joints."""
    return {"AP (m)": sb.m * MM, "DQ (n)": sb.n * MM, "PF (p)": sb.p * MM,
            "QF (q)": sb.q * MM, "SF (r)": sb.r * MM, "AS (s)": sb.s * MM,
            "SD (d - s)": (sb.d - sb.s) * MM, "AD (track)": sb.d * MM}


def linkage_states(sixbar, phi1_deg, rho: float | None = None, target=None,
                   target_vehicle: tuple[float, float] | None = None
                   ) -> dict[str, np.ndarray]:
    """Joint coordinates (mm, lengths taken in m) and angles (deg) of a focal
    six-bar and its four-bar at the given phi1 (deg).

    Keys: phi1_deg, phi2_deg (the four-bar's own output by exact loop
    closure, eq. 7: sigma2 = pi/2 + beta - phi2), gamma_deg (SF from straight
    ahead), ``<J>_x_mm`` and ``<J>_y_mm`` for every joint of JOINTS, and with
    ``rho`` phi2_ideal_deg (eq. 3a; with a ``target`` other than 100 %
    Ackermann and ``target_vehicle`` = (wheelbase, track), the target's).
    """
    p1 = np.radians(np.atleast_1d(np.asarray(phi1_deg, dtype=float)))
    g = np.atleast_1d(gamma_from_phi1(sixbar, p1))
    st = joints(sixbar, g)
    fb = sixbar.fourbar
    s1 = np.pi / 2 - (fb.beta + p1)  # eq. (7)
    s2 = np.asarray(fourbar_sigma2(fb, s1)[0], dtype=float)
    p2 = np.angle(np.exp(1j * (np.pi / 2 + fb.beta - s2)))  # eq. (7), wrapped
    z = {"A": st.A, "D": st.D, "S": st.S, "P": st.P, "Q": st.Q, "F": st.F,
         "B": fb.a * np.exp(1j * s1), "C": fb.d + fb.b * np.exp(1j * s2)}
    out = {"phi1_deg": np.degrees(p1), "phi2_deg": np.degrees(p2),
           "gamma_deg": np.degrees(g)}
    if target is not None and not target.is_paper:
        wb, tr = target_vehicle
        out["phi2_ideal_deg"] = np.degrees(target.phi2_rad(p1, wb, tr))
    elif rho is not None:
        ideal = np.asarray(fourbar_kernels("numpy").phi2(p1, rho), dtype=float)
        out["phi2_ideal_deg"] = np.degrees(ideal + 0 * p1)
    for k in JOINTS:
        out[f"{k}_x_mm"] = np.real(z[k]) * MM
        out[f"{k}_y_mm"] = np.imag(z[k]) * MM
    return out


def joint_states(design, phi1_deg) -> dict[str, np.ndarray]:
    """:func:`linkage_states` of the design's six-bar, with the target's
    phi2 (eq. 3a for 100 % Ackermann)."""
    t = _target(design)
    if t is None or t.is_paper:
        return linkage_states(design.sixbar, phi1_deg, design.rho)
    return linkage_states(design.sixbar, phi1_deg, design.rho, t,
                          (design.wheelbase, design.track))


def _angle(vertex, a, b):
    return np.degrees(np.abs(np.angle((b - vertex) / (a - vertex))))


def _drive_angles(design, n: int = 201) -> np.ndarray | None:
    sph = design.spherical
    if sph is None:
        return None
    L = sph.linkage
    th = sph.pairs.total_input(L.theta0)
    Th = np.linspace(float(th.min()), float(th.max()), n)
    cm = np.asarray(spherical_kernels().cos_mu(Th, tuple(L.alphas)),
                    dtype=float) + 0 * Th
    return np.degrees(np.arccos(np.clip(cm, -1.0, 1.0)))


def transmission_extremes(design, n: int = 201) -> dict[str, dict[str, float]]:
    """(min, max) transmission angle (deg) of every loop over the range.

    Loops: four-bar ABCD (theoretical; angle BCD between coupler and arm),
    six-bar left A-P-F-S (angle FPA) and right D-Q-F-S (angle FQD), and the
    spherical drive (coupler-output angle, Sec. 4).
    """
    js = joint_states(design, np.linspace(*design.phi1_deg, n))
    z = {k: js[f"{k}_x_mm"] + 1j * js[f"{k}_y_mm"] for k in JOINTS}
    out = {"four-bar ABCD (theoretical), at C": _angle(z["C"], z["B"], z["D"])}
    mu_l, mu_r = transmission_angles(design.sixbar, np.radians(js["gamma_deg"]))
    out["six-bar left loop A-P-F-S, at P"] = np.degrees(mu_l)
    out["six-bar right loop D-Q-F-S, at Q"] = np.degrees(mu_r)
    drive = _drive_angles(design, n)
    if drive is not None:
        out["spherical drive, coupler-output"] = drive
    return {k: {"min_deg": float(np.min(v)), "max_deg": float(np.max(v))}
            for k, v in out.items()}


def _target(design):
    return getattr(design, "target", None)


def ackermann_curve(design, n: int = 81) -> dict[str, list[float]]:
    """Inner and outer wheel angles (deg) of the built linkage against the
    target's outer angle (eq. 3a for 100 % Ackermann), over both turns;
    error = built - target."""
    js = joint_states(design, np.linspace(*design.phi1_deg, n))
    p1, p2, ideal = js["phi1_deg"], js["phi2_deg"], js["phi2_ideal_deg"]
    # a right turn (phi1 > 0): the inner wheel is 2; a left turn: wheel 1
    inner = np.where(p1 >= 0, p2, -p1)
    outer = np.where(p1 >= 0, p1, -p2)
    t = _target(design)
    if t is None or t.is_paper:
        # the ideal outer angle for the built inner angle (eq. 3a, mirrored)
        k = fourbar_kernels("numpy")
        phi2_at_inner = np.degrees(np.asarray(k.phi2(np.radians(-inner),
                                                     design.rho), dtype=float))
        outer_ideal = -phi2_at_inner
    else:
        outer_ideal = t.outer_deg(inner, design.wheelbase, design.track)
    return {"phi1_deg": p1.tolist(), "phi2_deg": p2.tolist(),
            "phi2_ideal_deg": ideal.tolist(),
            "structural_error_deg": (p2 - ideal).tolist(),
            "inner_deg": inner.tolist(), "outer_deg": outer.tolist(),
            "outer_ideal_deg": outer_ideal.tolist(),
            "outer_error_deg": (outer - outer_ideal).tolist()}


def turning_circle(design) -> dict[str, float]:
    """Turning-circle diameter (m) at each lock, at the outer kingpin.

    The outer wheel's axis passes through the turning centre on the rear
    axle, so the outer kingpin runs on a circle of radius wheelbase /
    sin(outer angle at lock). Kerb-to-kerb adds the scrub radius and half the
    tyre width, which the kinematics does not know.
    """
    lo, hi = design.phi1_deg
    js = joint_states(design, [lo, hi])
    outer_left = abs(float(js["phi2_deg"][0]))  # left lock: wheel 2 outer
    outer_right = abs(float(hi))  # right lock: wheel 1 outer
    d = {side: 2 * design.wheelbase / math.sin(math.radians(a))
         for side, a in (("left", outer_left), ("right", outer_right))}
    return {"left_lock_m": d["left"], "right_lock_m": d["right"],
            "diameter_m": max(d.values()),
            "outer_angle_left_lock_deg": outer_left,
            "outer_angle_right_lock_deg": outer_right}


def warnings(design, extremes=None, curve=None) -> list[str]:
    """Plain-words warnings where a quality crosses a THRESHOLDS value."""
    t, out = THRESHOLDS, []
    c = design.choice
    ext = extremes if extremes is not None else transmission_extremes(design)
    q = c.sixbar_quality
    opt = getattr(design, "optimize_offsets", False)
    other_root = ("another --root" if design.root_mode != "chain"
                  else "--root short or --root long")
    if q is not None and min(q) < t["transmission_quality_min"]:
        hint = other_root if design.root_mode == "quality" else \
            f"--root quality or {other_root}"
        out.append(f"six-bar transmission quality min(Q_l, Q_r) = {min(q):.3f} "
                   f"< {t['transmission_quality_min']}: the linkage drives "
                   f"poorly; try {hint}")
    sph = design.spherical
    if design.drive_note:
        out.append(f"no spherical drive: {design.drive_note}")
    if sph is not None and sph.quality < t["transmission_quality_min"]:
        hint = ("the default offsets (without --optimize-offsets) or "
                f"{other_root}") if opt else other_root
        out.append(f"drive transmission quality {sph.quality:.3f} < "
                   f"{t['transmission_quality_min']}: the spherical drive "
                   f"drives poorly; try {hint}")
    if sph is not None and sph.max_error_deg > t["drive_error_max_deg"]:
        hint = (f"{other_root} or a smaller --max-inner" if opt or
                sph.quality < t["transmission_quality_min"]
                else "--optimize-offsets")
        out.append(f"drive max error {sph.max_error_deg:.2f} deg > "
                   f"{t['drive_error_max_deg']:g} deg: the steering wheel and the "
                   f"six-bar disagree by that much; try {hint}")
    for loop, e in ext.items():
        if "theoretical" in loop:
            continue  # not built
        worst = min(e["min_deg"], 180.0 - e["max_deg"])
        if worst < t["transmission_angle_min_deg"]:
            out.append(f"{loop}: transmission angle reaches {worst:.1f} deg "
                       f"from a dead centre (< {t['transmission_angle_min_deg']:g} "
                       "deg): it may lock or need large forces there")
    if c.built_balance > t["balance_max"]:
        out.append(f"six-bar balance {c.built_balance:.2f} > {t['balance_max']:g}: "
                   "one link is very long or short compared with the others")
    cur = curve if curve is not None else ackermann_curve(design)
    emax = float(np.max(np.abs(cur["outer_error_deg"])))
    if emax > t["ackermann_error_max_deg"]:
        out.append(f"Ackermann error reaches {emax:.3f} deg > "
                   f"{t['ackermann_error_max_deg']} deg: tyres scrub at full "
                   "lock; try a smaller --max-inner")
    return out


def built_dict(design) -> dict:
    """The engineer's section of ``VehicleDesign.to_dict()``."""
    lo, hi = design.phi1_deg
    ext = transmission_extremes(design)
    curve = ackermann_curve(design)
    js = joint_states(design, [lo, 0.0, hi])
    at = {}
    for i, name in enumerate(("left_lock", "straight_ahead", "right_lock")):
        at[name] = {"phi1_deg": float(js["phi1_deg"][i]),
                    "phi2_deg": float(js["phi2_deg"][i]),
                    "gamma_deg": float(js["gamma_deg"][i]),
                    **{k: [float(js[f"{k}_x_mm"][i]), float(js[f"{k}_y_mm"][i])]
                       for k in JOINTS}}
    return {"built": {
        "mechanism": "focal six-bar APFSDQF (pivots A, S, D); the four-bar ABCD "
        "is its theoretical equivalent and is not built",
        "frame": "A at the origin, D on +x, +y forward; mm",
        "link_lengths_mm": sixbar_lengths_mm(design.sixbar),
        "joints_mm": at,
        "transmission_angle_extremes_deg": ext,
        "turning_circle": turning_circle(design),
        "ackermann_curve": curve,
        "metrics": engineer_metrics(design),
        "warnings": warnings(design, ext, curve),
        "thresholds": THRESHOLDS,
        "explain": EXPLAIN}}


TOE_REF_DEG = 20.0  # outer-wheel angle of the toe-out-on-turns check


def _toe_at(ref: float, outer: np.ndarray, inner: np.ndarray) -> float | None:
    """The inner angle where the outer one is ``ref`` along one turn (both
    rise together from straight ahead), or None beyond the lock."""
    order = np.argsort(outer)
    o, i = outer[order], inner[order]
    if not o[0] <= ref <= o[-1]:
        return None
    return float(np.interp(ref, o, i))


def _percentages(inner: float, outer: float, wb: float, tr: float) -> dict:
    """Every definition's percentage, or None for each where the built pair
    is not a toe-out pair (outer above inner: anti-Ackermann at the lock)."""
    from kinsym.design import metrics as M
    from kinsym.errors import InputError

    try:
        return M.ackermann_percentages(inner, outer, wb, tr)
    except InputError:
        return dict.fromkeys(M.PERCENT_DEFINITIONS)


def engineer_metrics(design, toe_ref_deg: float = TOE_REF_DEG,
                     n: int = 1001) -> dict:
    """The engineer's vocabulary for the built linkage, both turns
    (:mod:`kinsym.design.metrics`; every definition is in the result)."""
    from kinsym.design import metrics as M
    from kinsym.spherical import Vehicle, curvature

    wb, tr = design.wheelbase, design.track
    lo, hi = design.phi1_deg
    js = joint_states(design, np.linspace(lo, hi, n))
    p1, p2 = js["phi1_deg"], js["phi2_deg"]
    right = p1 >= 0
    inner = np.where(right, p2, -p1)
    outer = np.where(right, p1, -p2)
    t = _target(design)
    if t is None or t.is_paper:
        want = np.where(inner > 0, M.outer_ackermann_deg(np.where(
            inner > 0, inner, 1.0), wb, tr), 0.0)
        want_inner = float(M.inner_ackermann_deg(toe_ref_deg, wb, tr))
    else:
        want = t.outer_deg(inner, wb, tr)
        want_inner = float(t.inner_deg(toe_ref_deg, wb, tr))
    err = outer - want
    k = int(np.argmax(np.abs(err)))
    veh = Vehicle(rho=design.rho, b=tr)
    sph_k = getattr(design, "spherical_k", None)
    locks = {}
    for name, idx in (("left_lock", 0), ("right_lock", -1)):
        i_, o_ = float(inner[idx]), float(outer[idx])
        wheel = None
        if design.spherical is not None and sph_k:
            kap = float(np.asarray(curvature(np.radians(p1[idx]), veh)))
            wheel = float(np.degrees(kap / sph_k))
        locks[name] = {
            "phi1_deg": float(p1[idx]), "phi2_deg": float(p2[idx]),
            "iso8855_steer_deg": M.iso_steer_angles_deg(p1[idx], p2[idx]),
            "inner_deg": i_, "outer_deg": o_,
            "mean_steer_deg": float(M.mean_steer_deg(i_, o_)),
            "toe_out_deg": float(M.toe_out_deg(i_, o_)),
            "target_outer_deg": float(want[idx]),
            "ackermann_percent": _percentages(i_, o_, wb, tr),
            "turning_m": M.turning_diameters(o_, wb, tr, design.dims),
            "steering_wheel_deg": wheel}
    toe = {}
    for name, sel in (("right_turn", right), ("left_turn", ~right)):
        got = _toe_at(toe_ref_deg, outer[sel], inner[sel])
        toe[name] = {"inner_deg": got,
                     "toe_out_deg": None if got is None else got - toe_ref_deg}
    worst = max(locks.values(), key=lambda v: v["turning_m"]["wall-to-wall"])
    return {
        "definitions": {"steer angle": M.STEER_DEFINITION,
                        "Ackermann percentage": M.PERCENT_DEFINITIONS,
                        "Ackermann error": M.ACKERMANN_ERROR_DEFINITION,
                        "toe-out on turns": M.TOE_DEFINITION,
                        "turning": M.TURNING_DEFINITIONS,
                        "steering-wheel angle": "the drive's input rotation "
                        "from straight ahead, theta = kappa(phi1) / k (eqs. "
                        "32-33); negative: to the left"},
        "target": None if t is None else t.to_dict(),
        "vehicle_dims_m": design.dims.to_dict() if hasattr(design, "dims")
        else None,
        "ackermann_error": {"deg": float(abs(err[k])),
                            "at_inner_deg": float(inner[k]),
                            "turn": "right" if right[k] else "left"},
        "locks": locks,
        "toe_out_on_turns": {"reference_outer_deg": toe_ref_deg,
                             "target_inner_deg": want_inner, **toe},
        "turning_m": {k2: max(v["turning_m"][k2] for v in locks.values())
                      for k2 in worst["turning_m"]},
    }
