"""The trapezoid and the rack-and-pinion for a vehicle, beside the focal
six-bar, in one set of conventions (beyond the paper).

Ground plane in metres: x lateral (positive to the right), y forward,
kingpins K_L = (-t/2, 0) and K_R = (t/2, 0), t the kingpin track; a steer
angle is positive for a left turn, where the left wheel is the inner one.
Hardpoints are given straight ahead.

* steering error: the outer wheel's angle minus the target's outer angle for
  the same inner angle (100 % Ackermann: cot d_o - cot d_i = t / wheelbase),
  inner angles 0..max, both turns; the maximum error is the largest |error|;
* transmission angle: between tie rod and steering arm at the arm's ball
  joint A, folded to min(mu, 180 deg - mu), over the whole travel;
* packaging box (units of t): arm length, rack-axis offset h from the
  kingpin line, rack-joint lateral position |R_x| (:class:`kinsym.rack.Box`).

The trapezoid is the Sec. 2 four-bar built with short arms: the design
(beta, a2 with a1 = t) that minimises the maximum structural error over the
design's phi1 range inside the box (beta in ``TRAPEZOID_BETA_DEG``, a2 in the
arm limits) with the transmission limit, found by
:func:`kinsym.minimax.certify_minimax`'s incumbent search, its maximum bounded
rigorously over the continuous range (:func:`kinsym.minimax.range_bound`).
For a symmetric linkage a right turn mirrors a left one, so its steering
error over both turns is the structural error over phi1 in [lo, 0] (the left
wheel inner, Sec. 2's frame). The rack-and-pinion is
:func:`kinsym.rack.rack_and_pinion`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import SimpleNamespace
from typing import Any

import numpy as np

from kinsym.errors import InputError, NumericalError

__all__ = ["MECHANISMS", "TRAPEZOID_BETA_DEG", "ERROR_DEFINITION",
           "TRANSMISSION_DEFINITION", "HardpointDesign", "design_trapezoid",
           "design_rack", "parse_box", "rack_box", "joint_positions",
           "comparison_rows", "MECHANISM_NAMES", "error_curve",
           "tolerance_study", "MU_TOL_DEG"]

MECHANISMS = ("focal-sixbar", "trapezoid", "rack-and-pinion")
MECHANISM_NAMES = {"focal-sixbar": "focal six-bar (Sec. 3)",
                   "trapezoid": "trapezoid (Sec. 2 four-bar, short arms)",
                   "rack-and-pinion": "rack and pinion (central take-off)"}
#: the trapezoid's beta range (deg; eq. 6): the uncrossed linkages of
#: :data:`kinsym.minimax.DEFAULT_BOX`
TRAPEZOID_BETA_DEG = (-60.0, -5.0)
ERROR_DEFINITION = ("outer wheel angle minus the target's outer angle for the "
                    "same inner angle, inner 0..max, both turns; the maximum "
                    "is the largest |error|")
TRANSMISSION_DEFINITION = ("angle between tie rod and steering arm at the "
                           "arm's ball joint, folded to min(mu, 180 - mu), "
                           "over the whole travel")
_REFINE_GRID = 4001
_WIDEN = 4  # widenings of the trapezoid's range to its travel, at most
#: the optimisers hold the transmission limit on a grid of the travel; between
#: its points the angle may dip below it by this much (deg) and still pass
MU_TOL_DEG = 0.01


def rack_box(arm=None, offset=None, joint=None):
    """A :class:`kinsym.rack.Box` (units of t) from the given limits, each
    (lo, hi) or None for the default."""
    from kinsym.rack import DEFAULT_BOX, Box

    return Box(arm=tuple(arm) if arm is not None else DEFAULT_BOX.arm,
               offset=tuple(offset) if offset is not None else DEFAULT_BOX.offset,
               joint=tuple(joint) if joint is not None else DEFAULT_BOX.joint)


def parse_box(arm=None, offset=None, joint=None):
    """:func:`rack_box` with each limit checked: finite, lo <= hi, the arm
    in (0, 1], |R_x| in (0, 0.5), the offset in [-1, 1] (units of t). Raises
    InputError naming the flag, its value and the allowed range."""
    for flag, v, lo, hi in (("--arm-length", arm, 0.0, 1.0),
                            ("--rack-offset", offset, -1.0, 1.0),
                            ("--rack-joint", joint, 0.0, 0.5)):
        if v is None:
            continue
        a, b = (float(x) for x in v)
        open_lo = flag != "--rack-offset"
        bad = not (math.isfinite(a) and math.isfinite(b)) or a > b or \
            (a <= lo if open_lo else a < lo) or \
            (b >= hi if flag == "--rack-joint" else b > hi)
        if bad:
            rng = {"--arm-length": "0 < LO <= HI <= 1",
                   "--rack-offset": "-1 <= LO <= HI <= 1",
                   "--rack-joint": "0 < LO <= HI < 0.5"}[flag]
            raise InputError(f"{flag}={a!r} {b!r} is out of range; allowed: "
                             f"{rng}, in units of the kingpin track")
    return rack_box(arm, offset, joint)


@dataclass
class HardpointDesign:
    """A trapezoid or a rack-and-pinion for a vehicle, in the module's
    conventions: ``hardpoints_m`` ([x, y] in m, straight ahead),
    ``max_error_deg`` and ``min_transmission_angle_deg`` (definitions
    above), ``lengths_m`` (tie rod, arm and for the rack its stroke),
    ``box`` (units of t), the result behind it in ``source``."""

    mechanism: str
    wheelbase_m: float
    track_m: float
    max_inner_deg: float
    mu_min_limit_deg: float
    hardpoints_m: dict[str, list[float]]
    max_error_deg: float
    min_transmission_angle_deg: float
    lengths_m: dict[str, float]
    box: dict[str, list[float]]
    extra: dict[str, Any] = field(default_factory=dict)
    source: Any = field(default=None, repr=False)
    notes: list[str] = field(default_factory=list)
    target_fn: Any = field(default=None, repr=False)  # outer(inner), rad
    certificate: Any = field(default=None, repr=False)  # MinimaxCertificate

    @property
    def buildable(self) -> bool:
        return self.min_transmission_angle_deg >= \
            self.mu_min_limit_deg - MU_TOL_DEG

    def buildability(self) -> dict:
        ok = self.buildable
        mu = self.min_transmission_angle_deg
        checks = [{"check": "transmission angle", "ok": ok,
                   "value": f"{mu:.2f} deg from dead centre (limit "
                   f"{self.mu_min_limit_deg:g} deg, to {MU_TOL_DEG:g} deg)"},
                  {"check": "packaging box", "ok": True,
                   "value": "inside the box (a constraint of the optimum)"}]
        return {"buildable": ok,
                "mu_min_deg": self.mu_min_limit_deg,
                "reason": "" if ok else f"transmission angle {mu:.2f} deg < "
                f"--mu-min {self.mu_min_limit_deg:g} deg; to change: a smaller "
                "--mu-min, a wider box or a smaller --max-inner",
                "checks": checks,
                "rules": ["every transmission angle stays at least mu_min from "
                          "dead centre over the whole travel",
                          "every hardpoint inside the packaging box",
                          "tyre clearance is checked for the focal six-bar "
                          "only (the drawing shows the tyres)"]}

    def to_dict(self) -> dict:
        """The JSON block (``trapezoid`` or ``rack_and_pinion``)."""
        return {"mechanism": MECHANISM_NAMES[self.mechanism],
                "frame": "x lateral (positive right), y forward, kingpins at "
                "(-t/2, 0) and (t/2, 0); m; straight ahead",
                "hardpoints_m": self.hardpoints_m,
                "max_error_deg": self.max_error_deg,
                "min_transmission_angle_deg": self.min_transmission_angle_deg,
                **{f"{k}_m": v for k, v in self.lengths_m.items()},
                "mu_min_limit_deg": self.mu_min_limit_deg,
                "box_t": self.box,
                "error_definition": ERROR_DEFINITION,
                "transmission_definition": TRANSMISSION_DEFINITION,
                **self.extra,
                "buildability": self.buildability(),
                "buildable": self.buildable,
                "notes": list(self.notes)}


def _target_fn(target, wheelbase: float, track: float):
    """outer(inner) in rad for the target (None: 100 % Ackermann)."""
    if target is None or target.is_paper:
        from kinsym.rack import ackermann

        return None, ackermann(track / wheelbase)

    def f(inner):
        return np.radians(target.outer_deg(np.degrees(inner), wheelbase, track))

    return f, f


def _peak(fun, lo: float, hi: float, n: int = _REFINE_GRID) -> float:
    """max of |fun| over [lo, hi] (fun vectorised): a dense grid, the peak
    polished by a bounded scalar search between its neighbours."""
    from scipy.optimize import minimize_scalar

    x = np.linspace(lo, hi, n)
    y = np.abs(fun(x))
    j = int(np.argmax(y))
    a, b = x[max(j - 1, 0)], x[min(j + 1, n - 1)]
    r = minimize_scalar(lambda t: -float(np.abs(fun(np.array([t])))[0]),
                        bounds=(a, b), method="bounded", options={"xatol": 1e-12})
    return max(float(-r.fun), float(y[j]))


def _trapezoid_links(beta_deg: float, a2: float) -> tuple[float, float]:
    """(beta deg, a3) of the Sec. 2 design with a1 = 1 (eq. 6 links)."""
    from kinsym.fourbar import fourbar_kernels

    b = math.radians(beta_deg)
    _k2, beta, _a2n, a3n = (float(v) for v in fourbar_kernels("numpy").links(
        a2 * math.sin(b), a2 * math.cos(b)))
    return math.degrees(beta), a3n


def design_trapezoid(wheelbase: float, track: float, max_inner_deg: float, *,
                     mu_min_deg: float = 30.0, box=None, target=None,
                     certify: bool = False) -> HardpointDesign:
    """The minimax trapezoid for the vehicle inside the box's arm limits
    (units of t) with beta in TRAPEZOID_BETA_DEG and the transmission limit.
    With ``certify`` the full certificate (:class:`kinsym.minimax.
    MinimaxCertificate`) is kept in ``certificate`` (its design is the one
    built); otherwise only its incumbent is computed. Only 100 %
    Ackermann: the certificate is defined on the steering condition (3a)."""
    from kinsym.design.steering_range import phi1_range_deg
    from kinsym.minimax import certify_minimax, range_bound
    from kinsym.minimax.search import errors
    from kinsym.tolerance import trapezoid_hardpoints

    if target is not None and not target.is_paper:
        raise InputError(f"--target={target.spec!r} with --mechanism trapezoid "
                         "is not supported; allowed: --target ackermann:100 (the "
                         "trapezoid's minimax is defined on the steering "
                         "condition 3a)")
    box = rack_box() if box is None else box
    rho = track / wheelbase
    lo, hi = phi1_range_deg(rho, max_inner_deg)
    kw = {"beta_deg": TRAPEZOID_BETA_DEG, "a2": tuple(box.arm),
          "mu_min_deg": mu_min_deg}
    # the travel is inner 0..max on both turns: on the right turn the left
    # wheel goes to where the linkage's own inner angle reaches the maximum,
    # past hi when the linkage lags. The range is widened to the built
    # design's reach (each widening moves the design a little, so again until
    # it holds), so that the transmission limit holds over the whole travel
    for full in (False, True) if certify else (False,):
        for _ in range(_WIDEN):
            try:
                cert = certify_minimax(rho, (lo, hi), **kw,
                                       **({} if full else {"max_boxes": 1}))
            except NumericalError:
                raise NumericalError(
                    f"no trapezoid with beta in [{TRAPEZOID_BETA_DEG[0]:g}, "
                    f"{TRAPEZOID_BETA_DEG[1]:g}] deg and an arm of "
                    f"{box.arm[0]:g}..{box.arm[1]:g} t assembles over the "
                    f"travel with a transmission angle of at least "
                    f"{mu_min_deg:g} deg; to change: a smaller --max-inner, a "
                    "smaller --mu-min or a wider --arm-length") from None
            reach = _right_lock_phi1(cert.beta_deg, cert.a2, rho,
                                     max_inner_deg, hi)
            covered = reach <= hi
            if covered:
                break
            searched, hi = hi, reach + 0.05
    hd_note = "" if covered else (
        f"the design's right-turn travel reaches phi1 = {reach:.4f} deg, past "
        f"the range searched ({searched:.4f} deg): the transmission limit is "
        "proven up to there")
    beta_deg, a2 = cert.beta_deg, cert.a2
    _b, a3 = _trapezoid_links(beta_deg, a2)
    cp = SimpleNamespace(a1=1.0, a2=a2, a3=a3, a4=a2, beta_deg=beta_deg)
    hp = trapezoid_hardpoints(cp, track)
    # the steering error over both turns: the left wheel inner, phi1 in [lo, 0]
    rb = range_bound(beta_deg, a2, rho, (lo, 0.0))
    if rb.upper_deg is None:
        raise InputError(f"the trapezoid beta={beta_deg:g} deg, a2={a2:g} does "
                         f"not assemble over the range ({rb.status})")
    br = math.radians(beta_deg)
    t = track
    arm = a2 * t
    tie = math.dist(hp["A_L"], hp["A_R"])
    hd = HardpointDesign("trapezoid", wheelbase, track, max_inner_deg,
                         mu_min_deg, hp, float(rb.upper_deg), 0.0,
                         {"tie_rod": tie, "arm": arm},
                         {"arm": list(box.arm),
                          "beta_deg": list(TRAPEZOID_BETA_DEG)},
                         {"beta_deg": beta_deg, "a2_t": a2}, cert,
                         target_fn=_target_fn(None, wheelbase, track)[1],
                         notes=[hd_note] if hd_note else [])
    # the left turn at both arms; the right turn is its mirror image
    mx = math.radians(max_inner_deg)
    hd.min_transmission_angle_deg = 90.0 - _peak(
        lambda d: 90.0 - _trapezoid_mu(hd, np.degrees(d)), 0.0, mx)
    _e, _ok, phi2 = errors(np.array([br]), np.array([a2]), rho,
                           np.radians(np.array([lo])))
    lo, hi = cert.phi1_deg  # the range the design was searched over
    hd.extra.update({
        "a3_t": a3, "phi1_range_deg": [lo, hi],
        "structural_max_deg": cert.upper_deg,
        "left_lock_outer_deg": float(-math.degrees(phi2[0, 0])),
        "design_rule": "minimax of the Sec. 2 structural error over phi1 in "
        f"[{lo:.4f}, {hi:.4f}] deg (the whole travel) inside beta in "
        "[{:g}, {:g}] deg and the arm limits, with the transmission limit".format(
            *TRAPEZOID_BETA_DEG)})
    if certify:
        hd.certificate = cert
    return hd


def _right_lock_phi1(beta_deg: float, a2: float, rho: float,
                     max_inner_deg: float, hi: float) -> float:
    """phi1 (deg, Sec. 2's frame) where the linkage's right wheel reaches
    ``max_inner_deg`` on a right turn (its structural error makes it differ
    from the steering condition's ``hi``); ``hi`` where it does not assemble
    that far."""
    from kinsym.minimax.search import errors

    ph = np.radians(np.linspace(0.0, hi + 10.0, 2001))
    _e, ok, phi2 = errors(np.array([math.radians(beta_deg)]), np.array([a2]),
                          rho, ph)
    p2 = np.degrees(phi2[0])
    good = np.isfinite(p2)
    if not good.all():
        ph, p2 = ph[: int(np.argmin(good))], p2[: int(np.argmin(good))]
    if len(p2) < 2 or p2[-1] < max_inner_deg:
        return hi
    return float(np.degrees(np.interp(max_inner_deg, p2, ph)))


def _trapezoid_mu(hd: HardpointDesign, inner_deg) -> np.ndarray:
    """Folded transmission angle (deg) at the worse arm on a left turn."""
    js = joint_positions(hd, inner_deg, "left")
    zl = js["A_L"] @ [1, 1j]
    zr = js["A_R"] @ [1, 1j]
    kl, kr = complex(*hd.hardpoints_m["K_L"]), complex(*hd.hardpoints_m["K_R"])
    out = []
    for a, k, other in ((zl, kl, zr), (zr, kr, zl)):
        m = np.degrees(np.abs(np.angle((other - a) / (k - a))))
        out.append(np.minimum(m, 180.0 - m))
    return np.minimum(*out)


def design_rack(wheelbase: float, track: float, max_inner_deg: float, *,
                mu_min_deg: float = 35.0, box=None, target=None
                ) -> HardpointDesign:
    """:func:`kinsym.rack.rack_and_pinion` for the vehicle, in the module's
    conventions (its hardpoints, maximum error, transmission angle and rack
    stroke as it states them)."""
    from kinsym.rack import rack_and_pinion

    box = rack_box() if box is None else box
    fn, full = _target_fn(target, wheelbase, track)
    r = rack_and_pinion(track, wheelbase, max_inner_deg=max_inner_deg,
                        mu_min_deg=mu_min_deg, box=box, target=fn)
    hp = {k: [float(v) for v in p] for k, p in r.hardpoints_m.items()}
    arm = math.dist(hp["A_L"], hp["K_L"])
    # kinsym.rack's own JSON where it gives one (the family's members, how
    # the critical points' completeness is proven)
    d = r.to_json() if hasattr(r, "to_json") else r.as_dict()
    extra = {"design_t": list(r.design), "local_optima": d["local_optima"],
             "cognate_family_p": None if r.family_p is None else list(r.family_p),
             "critical_points": len(r.critical_points.points)}
    if "family" in d:
        extra["cognate_family"] = d["family"]
    if "critical_points" in d:
        extra["critical_points_proof"] = {
            k: d["critical_points"][k] for k in ("complete", "proof")
            if k in d["critical_points"]}
    return HardpointDesign(
        "rack-and-pinion", wheelbase, track, max_inner_deg, mu_min_deg, hp,
        float(r.max_error_deg), float(r.min_transmission_angle_deg),
        {"rack_stroke": float(r.rack_stroke_m), "tie_rod": float(r.tie_rod_m),
         "arm": arm},
        {"arm": list(box.arm), "offset": list(box.offset),
         "joint": list(box.joint)}, extra, r, target_fn=full)


def _rot(p, k, ang):
    c, s = np.cos(ang), np.sin(ang)
    dx, dy = p[0] - k[0], p[1] - k[1]
    return np.stack([k[0] + c * dx - s * dy, k[1] + s * dx + c * dy], axis=-1)


def joint_positions(hd: HardpointDesign, inner_deg, turn: str = "left"
                    ) -> dict[str, np.ndarray]:
    """Positions (m, (N, 2)) of every hardpoint at inner angles ``inner_deg``
    (>= 0) of a ``turn`` ("left" or "right"), from the kinsym kernels that
    stated the design (the rack's :func:`kinsym.rack.simulate`, the
    trapezoid's Sec. 2 loop); keys as ``hardpoints_m``, plus ``delta_L`` and
    ``delta_R`` (deg, positive left)."""
    di = np.radians(np.atleast_1d(np.asarray(inner_deg, float)))
    hp = {k: np.asarray(v, float) for k, v in hd.hardpoints_m.items()}
    t = hd.track_m
    if hd.mechanism == "rack-and-pinion":
        from kinsym.rack import simulate

        m = simulate(hd.source.design, di, np.zeros_like(di))
        # the rack's travel along +x (units of t) and the outer wheel's
        # angle as a magnitude (a right turn's angles are negative)
        s = m.s_left if turn == "left" else m.s_right
        outer = m.outer_left if turn == "left" else -m.outer_right
    else:
        from kinsym.minimax.search import errors

        ex = hd.extra
        _e, _ok, phi2 = errors(np.array([math.radians(ex["beta_deg"])]),
                               np.array([ex["a2_t"]]), t / hd.wheelbase_m, -di)
        # Sec. 2's frame: phi1 = -delta_L; the left turn's right wheel -phi2
        outer, s = -phi2[0], None
    if turn == "left":
        dL, dR = di, outer
    else:  # the mirror: the right wheel inner at -di
        dL, dR = -outer, -di
    out = {"K_L": np.tile(hp["K_L"], (len(di), 1)),
           "K_R": np.tile(hp["K_R"], (len(di), 1)),
           "A_L": _rot(hp["A_L"], hp["K_L"], dL),
           "A_R": _rot(hp["A_R"], hp["K_R"], dR)}
    if s is not None:
        shift = t * np.asarray(s, float)
        for k in ("R_L", "R_R"):
            out[k] = hp[k] + np.stack([shift, np.zeros_like(shift)], axis=-1)
    out["delta_L"], out["delta_R"] = np.degrees(dL), np.degrees(dR)
    return out


def error_curve(hd: HardpointDesign, n: int = 181) -> dict[str, np.ndarray]:
    """The steering error (deg) over inner angles 0..max (deg) of the left
    turn and of the right turn, from the kernels that stated the design."""
    di = np.radians(np.linspace(0.0, hd.max_inner_deg, n))
    want = hd.target_fn(di)
    if hd.mechanism == "rack-and-pinion":
        from kinsym.rack import simulate

        m = simulate(hd.source.design, di, want)
        # a right turn's angles are negative: its outer magnitude minus the
        # target's is -(outer_right + target)
        left, right = m.error_left, -m.error_right
    else:
        js = joint_positions(hd, np.degrees(di), "left")
        left = np.radians(js["delta_R"]) - want
        right = left  # the mirror image of the left turn
    return {"inner_deg": np.degrees(di), "left_turn_deg": np.degrees(left),
            "right_turn_deg": np.degrees(right)}


def tolerance_study(hd: HardpointDesign, tolerance: str, *,
                    toe_set: bool = False, samples: int = 20_000, seed: int = 0):
    """The Monte Carlo of :mod:`kinsym.tolerance` for a trapezoid or a rack
    and pinion, as a :class:`kinsym.tolerance.ToleranceStudy`. Raises
    InputError naming a mechanism kinsym.tolerance does not model."""
    from kinsym.tolerance import (
        monte_carlo,
        rack_mechanism,
        spec_for,
        trapezoid_from_point,
    )

    if hd.mechanism == "rack-and-pinion":
        mech = rack_mechanism(hd.source, label="rack and pinion")
        return monte_carlo(mech, spec_for(mech, tolerance), toe_set=toe_set,
                           samples=samples, seed=seed)
    if hd.mechanism != "trapezoid":
        raise InputError(f"--tolerance with --mechanism {hd.mechanism} is not "
                         "supported (kinsym.tolerance does not model it); "
                         "allowed: --mechanism focal-sixbar or trapezoid")
    ex = hd.extra
    cp = SimpleNamespace(a1=1.0, a2=ex["a2_t"], a3=ex["a3_t"], a4=ex["a2_t"],
                         beta_deg=ex["beta_deg"])
    lo = -hd.max_inner_deg
    mech = trapezoid_from_point(cp, hd.track_m, hd.wheelbase_m,
                                (lo, ex["phi1_range_deg"][1]), "trapezoid")
    return monte_carlo(mech, spec_for(mech, tolerance), toe_set=toe_set,
                       samples=samples, seed=seed)


def comparison_rows(design=None, trapezoid: HardpointDesign | None = None,
                    rack: HardpointDesign | None = None) -> list[dict]:
    """One row per mechanism designed: max error (deg, :data:`ERROR_
    DEFINITION`), min transmission angle (deg), buildable, and what sets its
    size (stroke, links)."""
    rows = []
    if design is not None:
        from kinsym.design.buildability import buildability
        from kinsym.design.built import (
            engineer_metrics,
            sixbar_lengths_mm,
            transmission_extremes,
        )

        ext = transmission_extremes(design)
        mu = min(min(v["min_deg"], 180.0 - v["max_deg"]) for k, v in ext.items()
                 if "six-bar" in k)
        lengths = sixbar_lengths_mm(design.sixbar)
        moving = {k: v for k, v in lengths.items() if k[:2] in
                  ("AP", "DQ", "PF", "QF", "SF")}
        verdict = buildability(design, design.mu_min_deg)
        rows.append({"mechanism": "focal-sixbar",
                     "max_error_deg": engineer_metrics(design)[
                         "ackermann_error"]["deg"],
                     "min_transmission_angle_deg": mu,
                     "buildable": verdict.buildable,
                     "size": "5 moving links, longest "
                     f"{max(moving.values()):.1f} mm, shortest "
                     f"{min(moving.values()):.1f} mm"})
    for hd in (trapezoid, rack):
        if hd is None:
            continue
        L = hd.lengths_m
        size = f"tie rod {L['tie_rod'] * 1000:.1f} mm, arm {L['arm'] * 1000:.1f} mm"
        if "rack_stroke" in L:
            size = f"rack stroke {L['rack_stroke'] * 1000:.1f} mm, " + size
        rows.append({"mechanism": hd.mechanism, "max_error_deg": hd.max_error_deg,
                     "min_transmission_angle_deg": hd.min_transmission_angle_deg,
                     "buildable": hd.buildable, "size": size})
    return rows
