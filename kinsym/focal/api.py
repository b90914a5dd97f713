"""One-call Python API behind ``kinsym focal`` (same dict as ``--json``)."""

from __future__ import annotations

import math
from collections.abc import Mapping

from kinsym.errors import InputError, check_int
from kinsym.focal.position import io_check, joints, mobility_range
from kinsym.focal.synthesis import (
    STEERING_RANGE_DEG,
    FocalSixBar,
    FourBar,
    fourbar_from_lengths,
    synthesize,
)
from kinsym.focal.transmission import quality

__all__ = ["summarize", "focal", "fourbar_from_json"]


def _sixbar_dict(sb: FocalSixBar) -> dict:
    return {"lambda": sb.lambda_, **sb.lengths(),
            "balance": sb.balance(),
            "balance_moving_links": sb.balance(with_ground=False)}


def summarize(sb: FocalSixBar, phi1_deg: tuple[float, float] | None = None) -> dict:
    """Everything ``kinsym focal --json`` prints for an already built six-bar."""
    rng = tuple(phi1_deg) if phi1_deg is not None else STEERING_RANGE_DEG
    chk = io_check(sb, rng)
    Ql, Qr = quality(sb, rng)
    fb = sb.fourbar
    out = {
        "fourbar": {"a": fb.a, "b": fb.b, "c": fb.c, "d": fb.d, "a3": fb.a3,
                    "beta_deg": math.degrees(fb.beta), "crossed": fb.crossed,
                    "balance": fb.balance()},
        "s": sb.s,
        "lambda": list(sb.lambdas),
        "lambda_chosen": sb.lambda_,
        **sb.lengths(),
        "mu": sb.mu,
        "transmission_quality": {"Q_l": Ql, "Q_r": Qr},
        "joints": joints(sb, 0.0).as_xy(0),
        "max_io_deviation_deg": chk.max_io_deviation_deg,
        "phi1_range_deg": list(rng),
        "gamma_range_deg": list(chk.gamma_range_deg),
        "mobility_gamma_deg": [math.degrees(x) for x in mobility_range(sb)["both"]],
        "balance": {"fourbar": fb.balance(), "sixbar": sb.balance(),
                    "sixbar_moving_links": sb.balance(with_ground=False)},
    }
    other = [i for i, lam in enumerate(sb.lambdas) if lam != sb.lambda_]
    if other:
        try:
            ob = synthesize(fb, sb.s, root=other[0])
            oq = quality(ob, rng)
            out["other_root"] = {**_sixbar_dict(ob), "transmission_quality":
                                 {"Q_l": oq[0], "Q_r": oq[1]},
                                 "max_io_deviation_deg":
                                     io_check(ob, rng).max_io_deviation_deg}
        except InputError as exc:
            out["other_root"] = {"lambda": sb.lambdas[other[0]], "error": str(exc)}
    out["assumptions"] = [
        "beta from eq. (6) with signed a3 = -c (crossed) unless given",
        "four-bar and six-bar branches through the straight-ahead configuration",
        "gamma = CCW rotation of SF from straight ahead (frame of Fig. 7)",
        "chosen lambda: the larger root (shorter links), as in the paper",
    ]
    return out


def focal(a: float, b: float, c: float, d: float, s: float, *,
          beta_deg: float | None = None, crossed: bool = True, root="short",
          phi1_deg: tuple[float, float] | None = None) -> dict:
    """Synthesize the focal six-bar of four-bar (a, b, c, d) and summarize it."""
    fb = fourbar_from_lengths(a, b, c, d, beta_deg=beta_deg, crossed=crossed)
    return summarize(synthesize(fb, s, root=root), phi1_deg)


def fourbar_from_json(obj: Mapping, index: int | None = None) -> FourBar:
    """The four-bar of critical point ``index`` (default ``global_minimum``) of
    the JSON printed by ``kinsym fourbar --json``; reads keys only:
    critical_points[K].{a1, a2, a3, a4, beta_deg}."""
    try:
        pts = obj["critical_points"]
        k = obj.get("global_minimum") if index is None else index
        k = check_int("index", k, 0, len(pts) - 1)
        cp = pts[k]
        a1, a2, a3, a4 = (float(cp[key]) for key in ("a1", "a2", "a3", "a4"))
        beta = float(cp["beta_deg"])
    except (KeyError, TypeError) as exc:
        raise InputError(f"fourbar JSON lacks key {exc}; allowed: output of "
                         "'kinsym fourbar --json'") from None
    return fourbar_from_lengths(a2, a4, abs(a3), a1, beta_deg=beta, crossed=a3 < 0)
