"""One call: the rack-and-pinion for a vehicle, with every local optimum.

Hardpoints in metres in the ground frame (x lateral, right positive; y
forward; kingpins K_L = (-t/2, 0), K_R = (t/2, 0)), straight ahead.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from kinsym.errors import check_int, check_interval, check_positive, collect
from kinsym.rack import lsq
from kinsym.rack.optimum import (
    DEFAULT_BOX,
    Box,
    LocalOptimum,
    family_scales,
    local_optima,
)
from kinsym.rack.simulate import simulate

__all__ = ["RackAndPinion", "rack_and_pinion", "hardpoints", "family",
           "GRID"]

#: a coarse grid of inner angles per turn (the one differential evolution
#: is compared on; the optimum's first constraint subset is about as fine)
GRID = 81
#: inner angles per turn on which the optimum's constraints hold
DENSE = 1601


def hardpoints(x, track_m: float) -> dict[str, list[float]]:
    """The six hardpoints [x, y] (m) of design x = (a_x, a_y, p, h) (units
    of t): kingpins, arm ball joints, rack joints."""
    t = track_m
    ax, ay, p, h = x
    return {"K_L": [-t / 2, 0.0], "K_R": [t / 2, 0.0],
            "A_L": [t * (-0.5 + ax), t * ay], "A_R": [t * (0.5 - ax), t * ay],
            "R_L": [t * (-0.5 + p), t * h], "R_R": [t * (0.5 - p), t * h]}


@dataclass(frozen=True)
class RackAndPinion:
    """The constrained optimum and what led to it.

    ``hardpoints_m`` (six points, m), ``max_error_deg`` (largest |outer -
    target outer| over both turns, refined between grid points),
    ``min_transmission_angle_deg`` (min of min(mu, 180 - mu)),
    ``rack_stroke_m`` (rack travel lock to lock), ``tie_rod_m``;
    ``local_optima`` every distinct local optimum in the box (design in
    units of t, max error and mu_min in deg); ``critical_points`` the
    least-squares set; ``family`` the cognate members in the box (scale
    range of the optimum's p)."""

    track_m: float
    wheelbase_m: float
    max_inner_deg: float
    mu_min_limit_deg: float
    box: Box
    design: tuple[float, float, float, float]
    hardpoints_m: dict[str, list[float]]
    max_error_deg: float
    min_transmission_angle_deg: float
    rack_stroke_m: float
    tie_rod_m: float
    local_optima: tuple[LocalOptimum, ...]
    critical_points: lsq.CriticalSet
    family_p: tuple[float, float] | None
    #: per local optimum, (max error deg, min transmission angle deg, rack
    #: stroke m), refined like the optimum's own figures
    local_optima_refined: tuple[tuple[float, float, float], ...] = ()

    def family_members(self, n: int = 5) -> list[dict]:
        """``n`` members of the optimum's cognate family inside the box,
        evenly over the admissible p (:func:`family`): each steers exactly as
        the optimum (same errors and transmission angles); its lengths scale
        with k = p / p_optimum."""
        n = check_int("n", n, 1, 1000)
        out = []
        for m in family(self.design, self.box, n):
            k = m[2] / self.design[2]
            out.append(_design_dict(m, self.track_m)
                       | {"scale": k, "rack_stroke_m": k * self.rack_stroke_m})
        return out

    def to_json(self, members: int = 5) -> dict:
        """The result as plain JSON data (no NaN or infinity: a non-finite
        number is null); ``members`` family members.  Shape:
        ``mechanism``; ``inputs`` (track_m, wheelbase_m, max_inner_deg,
        mu_min_deg, box_t); ``hardpoints_m`` (K_L, K_R, A_L, A_R, R_L, R_R as
        [x, y]); ``max_error_deg``; ``min_transmission_angle_deg``;
        ``rack_stroke_m``; ``tie_rod_m``; ``steering_arm_m``;
        ``rack_offset_m``; ``design_t``; ``local_optima`` (each: design_t,
        hardpoints_m, max_error_deg, min_transmission_angle_deg,
        rack_stroke_m, seed); ``family`` (p_range_t, members: design_t,
        hardpoints_m, steering_arm_m, rack_offset_m, rack_joint_m,
        tie_rod_m, rack_stroke_m, scale); ``critical_points`` (complete,
        proof, points: kind, kind_proven, alpha_deg, lam, h, phi)."""
        refined = self.local_optima_refined or tuple(
            (math.degrees(o.max_error), math.degrees(o.mu_min), math.nan)
            for o in self.local_optima)
        doc = {
            "mechanism": "rack-and-pinion",
            "inputs": {"track_m": self.track_m, "wheelbase_m": self.wheelbase_m,
                       "max_inner_deg": self.max_inner_deg,
                       "mu_min_deg": self.mu_min_limit_deg,
                       "box_t": {"arm": list(self.box.arm),
                                 "offset": list(self.box.offset),
                                 "joint": list(self.box.joint)}},
            "hardpoints_m": self.hardpoints_m,
            "max_error_deg": self.max_error_deg,
            "min_transmission_angle_deg": self.min_transmission_angle_deg,
            "rack_stroke_m": self.rack_stroke_m,
            **{k: v for k, v in _design_dict(self.design, self.track_m).items()
               if k not in ("hardpoints_m",)},
            "local_optima": [
                {"design_t": list(o.x),
                 "hardpoints_m": hardpoints(o.x, self.track_m),
                 "max_error_deg": e, "min_transmission_angle_deg": mu,
                 "rack_stroke_m": st, "seed": o.seed}
                for o, (e, mu, st) in zip(self.local_optima, refined,
                                          strict=True)],
            "family": {"p_range_t": (list(self.family_p) if self.family_p
                                     else None),
                       "members": self.family_members(members)},
            "critical_points": {
                "complete": self.critical_points.complete,
                "proof": self.critical_points.proof,
                "points": [{"kind": c.kind, "kind_proven": c.kind_proven,
                            "alpha_deg": math.degrees(c.alpha), "lam": c.lam,
                            "h": c.h, "phi": c.phi}
                           for c in self.critical_points.points]},
        }
        return _finite(doc)

    def as_dict(self) -> dict:
        return {"hardpoints_m": self.hardpoints_m,
                "max_error_deg": self.max_error_deg,
                "min_transmission_angle_deg": self.min_transmission_angle_deg,
                "rack_stroke_m": self.rack_stroke_m,
                "tie_rod_m": self.tie_rod_m,
                "local_optima": [{"design_t": list(o.x),
                                  "max_error_deg": math.degrees(o.max_error),
                                  "min_transmission_angle_deg":
                                      math.degrees(o.mu_min), "seed": o.seed}
                                 for o in self.local_optima]}


def _middle_member(x, box: Box) -> tuple[float, float, float, float]:
    """The member of x's cognate family at the middle of the box's admissible
    scales (:func:`~kinsym.rack.optimum.family_scales`); x if none."""
    g = np.asarray(x, float) / x[2]
    ks = family_scales(g, box)
    if ks is None:
        return tuple(float(v) for v in x)
    return tuple(float(v) for v in 0.5 * (ks[0] + ks[1]) * g)


def _design_dict(x, track_m: float) -> dict:
    """Hardpoints and lengths (m) of design x (units of t)."""
    t = track_m
    return {"design_t": [float(v) for v in x],
            "hardpoints_m": hardpoints(x, t),
            "steering_arm_m": t * math.hypot(x[0], x[1]),
            "rack_offset_m": t * x[3], "rack_joint_m": t * (0.5 - x[2]),
            "tie_rod_m": t * math.hypot(x[0] - x[2], x[1] - x[3])}


def _finite(v):
    """v with every non-finite float replaced by None (JSON has no NaN)."""
    if isinstance(v, dict):
        return {k: _finite(u) for k, u in v.items()}
    if isinstance(v, list | tuple):
        return [_finite(u) for u in v]
    if isinstance(v, float | np.floating):
        return float(v) if math.isfinite(v) else None
    if isinstance(v, np.bool_):
        return bool(v)
    return v


def _refined_max(x, target, mx: float) -> tuple[float, float, float]:
    """(max |error| rad, min mu rad, rack travel at full lock) on a dense
    grid, each extremum polished by a bounded scalar search."""
    from scipy.optimize import minimize_scalar

    di = np.linspace(0, mx, 4001)
    m = simulate(x, di, target(di))
    out = []
    for err in (m.error_left, m.error_right):
        j = int(np.argmax(np.abs(err)))
        lo, hi = di[max(j - 1, 0)], di[min(j + 1, len(di) - 1)]

        def f(d, left=err is m.error_left):
            mm = simulate(x, np.array([d]), target(np.array([d])))
            return -abs((mm.error_left if left else mm.error_right)[0])

        r = minimize_scalar(f, bounds=(lo, hi), method="bounded",
                            options={"xatol": 1e-12})
        out.append(max(-r.fun, abs(err[j])))
    stroke = abs(m.s_left[-1]) + abs(m.s_right[-1])
    return max(out), float(m.mu.min()), float(stroke)


def family(x, box: Box = DEFAULT_BOX, n: int = 5) -> list[tuple[float, ...]]:
    """``n`` cognate members of design x (units of t) inside the box, evenly
    over the admissible p (each steers exactly as x)."""
    g = np.asarray(x, float) / x[2]
    ks = family_scales(g, box)
    if ks is None:
        return []
    return [tuple(float(v) for v in k * g) for k in np.linspace(*ks, n)]


def rack_and_pinion(track_m: float, wheelbase_m: float, *,
                    max_inner_deg: float = 40.0, mu_min_deg: float = 35.0,
                    box: Box = DEFAULT_BOX,
                    target: Callable[[np.ndarray], np.ndarray] | None = None,
                    ) -> RackAndPinion:
    """The minimax rack-and-pinion for kingpin track ``track_m`` and
    ``wheelbase_m``: 100 % Ackermann by default (cot d_o - cot d_i =
    t / wheelbase) or ``target`` (outer of inner, rad), inner angles
    0..``max_inner_deg`` both turns, transmission angle >= ``mu_min_deg``,
    packaging ``box`` (units of t)."""
    t, wb, mx, mu = collect([
        (check_positive, "track_m", track_m, ),
        (check_positive, "wheelbase_m", wheelbase_m),
        (check_interval, "max_inner_deg", max_inner_deg, 0, 80),
        (check_interval, "mu_min_deg", mu_min_deg, 0, 90, )])
    if not isinstance(box, Box):
        raise TypeError("box must be a kinsym.rack.Box")
    tgt = target if target is not None else lsq.ackermann(t / wb)
    P = lsq.problem(tgt, mx)
    crit = lsq.critical_points(P)
    seeds = []
    for i, c in enumerate(crit.points):
        if c.trivial:
            continue
        g = c.natural(1.0)
        ks = family_scales(g, box)
        k = float(np.mean(ks)) if ks else float(np.mean(box.p))
        seeds.append((f"critical point {i} ({c.kind})",
                      tuple(k * v for v in g)))
    mxr = math.radians(mx)
    inner = mxr * np.arange(DENSE) / (DENSE - 1)
    opts = local_optima(seeds, inner, tgt(inner), math.radians(mu), box)
    if not opts:
        from kinsym.errors import NumericalError
        raise NumericalError("no design in the box meets mu_min_deg="
                             f"{mu:g}; allowed: a looser limit or box")
    # the optimiser may stop anywhere along a design's cognate family: each
    # is reported as its family's middle member in the box (a fixed gauge)
    opts = [LocalOptimum(_middle_member(o.x, box), o.max_error, o.mu_min, o.seed)
            for o in opts]
    refined = [_refined_max(o.x, tgt, mxr) for o in opts]
    # the best by the refined maximum (grid maxima can tie or swap)
    order = sorted(range(len(opts)), key=lambda i: refined[i][0])
    opts, refined = [opts[i] for i in order], [refined[i] for i in order]
    best = opts[0]
    err, mumin, stroke = refined[0]
    a = np.asarray(best.x)
    tie = t * math.hypot(a[0] - a[2], a[1] - a[3])
    return RackAndPinion(t, wb, mx, mu, box, best.x, hardpoints(best.x, t),
                         math.degrees(err), math.degrees(mumin), t * stroke,
                         tie, tuple(opts), crit,
                         family_scales(a / a[2], box),
                         tuple((math.degrees(e), math.degrees(m_), t * s_)
                               for e, m_, s_ in refined))
