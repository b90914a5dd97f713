"""The certified minimax against its speed goals (every target of the table).

Writes build/BENCHMARKS-minimax.md and build/benchmarks-minimax.json and
prints the goals table; every figure is measured in the run (warm: kernels
built and derivations loaded before timing), as wall time and as this
process's CPU time (the machine may be shared). Duditia's specification (rho
0.46, phi1 in [-40, 31.1918]; the rack-and-pinion at t / wheelbase 0.46,
inner 0..40 deg, mu >= 35 deg, kinsym.rack's default packaging box).

    .venv/bin/python benchmarks/minimax.py [--quick] [--out DIR]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from _timing import fmt_time, machine_info

from kinsym.fourbar.paper import DUDITA
from kinsym.markdown_table import table
from kinsym.minimax import (
    DEFAULT_BOX,
    certify_minimax,
    certify_rack_minimax,
    range_bound,
    verify_log,
)
from kinsym.minimax.rack_bounds import rack_arb_kernels

ROOT = Path(__file__).resolve().parent.parent
SPEC = (DUDITA["rho"], DUDITA["phi1_deg"])
GOALS = {"two_unknowns_s": 1.0, "two_unknowns_gap_deg": 1e-4,
         "beta_alone_s": 0.1, "rack_s": 60.0, "range_bound_s": 10e-3}


def _timed(fn, repeats: int):
    """(best wall s, best CPU s, last result) over ``repeats`` runs."""
    best_w = best_c = float("inf")
    out = None
    for _ in range(repeats):
        w, c = time.perf_counter(), time.process_time()
        out = fn()
        best_w = min(best_w, time.perf_counter() - w)
        best_c = min(best_c, time.process_time() - c)
    return best_w, best_c, out


def _met(v: float, goal: float) -> str:
    return "yes" if v <= goal else "no"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true",
                    help="one repeat each, the rack stopped at 20 s")
    ap.add_argument("--out", default=str(ROOT / "build"))
    args = ap.parse_args(argv)
    reps = 1 if args.quick else 3
    one_d = {"beta_deg": DEFAULT_BOX["beta_deg"], "a2": (0.3, 0.3)}
    certify_minimax(*SPEC, **one_d)  # warm
    rack_arb_kernels()
    rows, out = [], {"machine": machine_info(), "goals": GOALS}

    w, c, rb = _timed(lambda: range_bound(-24.5, 0.3, *SPEC), max(reps, 5))
    out["range_bound"] = {"wall_s": w, "cpu_s": c, "cells": len(rb.cuts) - 1}
    rows.append(["continuous-range upper bound, one design "
                 f"({len(rb.cuts) - 1} cells)", "at most 10 ms", fmt_time(w),
                 fmt_time(c), _met(c, GOALS["range_bound_s"])])

    w, c, c1 = _timed(lambda: certify_minimax(*SPEC, **one_d), reps)
    gap1 = c1.upper_deg - c1.lower_deg
    out["beta_alone"] = {"wall_s": w, "cpu_s": c, "gap_deg": gap1,
                         "boxes": c1.n_processed, "closed": c1.closed}
    rows.append([f"trapezoid, beta alone (a2 = 0.3): gap {gap1:.1e} deg, "
                 f"{c1.n_processed} boxes", "at most 0.1 s", fmt_time(w),
                 fmt_time(c), _met(c, GOALS["beta_alone_s"])])

    w, c, c2 = _timed(lambda: certify_minimax(*SPEC, **DEFAULT_BOX), 1)
    gap2 = c2.upper_deg - c2.lower_deg
    out["two_unknowns"] = {"wall_s": w, "cpu_s": c, "gap_deg": gap2,
                           "boxes": c2.n_processed, "closed": c2.closed,
                           "lower_deg": c2.lower_deg, "upper_deg": c2.upper_deg}
    rows.append([f"trapezoid, 2 unknowns over {DEFAULT_BOX}: [{c2.lower_deg:.6f},"
                 f" {c2.upper_deg:.6f}] deg, gap {gap2:.1e} deg, "
                 f"{c2.n_processed} boxes", "at most 1 s, gap at most 1e-4 deg",
                 fmt_time(w), fmt_time(c),
                 "yes" if c <= GOALS["two_unknowns_s"] and c2.closed else "no"])
    wv, cv, _v = _timed(lambda: verify_log(c2.log()), 1)
    out["verify_two_unknowns"] = {"wall_s": wv, "cpu_s": cv}
    rows.append(["re-check of that proof log", "-", fmt_time(wv), fmt_time(cv),
                 "-"])

    limit = 20.0 if args.quick else GOALS["rack_s"]
    w, c, c3 = _timed(lambda: certify_rack_minimax(
        1.6, 1.6 / 0.46, time_limit_s=limit), 1)
    gap3 = c3.upper_deg - c3.lower_deg
    out["rack"] = {"wall_s": w, "cpu_s": c, "gap_deg": gap3,
                   "boxes": c3.n_processed, "closed": c3.closed,
                   "stopped": c3.stopped, "lower_deg": c3.lower_deg,
                   "upper_deg": c3.upper_deg}
    state = "closed" if c3.closed else f"not closed ({c3.stopped})"
    rows.append([f"rack and pinion, 3 unknowns, mu at least 35 deg and the box: "
                 f"[{c3.lower_deg:.6f}, {c3.upper_deg:.6f}] deg, {state}, "
                 f"{c3.n_processed} boxes", "at most 60 s", fmt_time(w), fmt_time(c),
                 "yes" if w <= GOALS["rack_s"] and c3.closed else "no"])

    text = ("# Certified minimax benchmarks\n\n"
            + "\n".join(table(["case", "goal", "wall", "CPU", "met"], rows))
            + "\n")
    dest = Path(args.out)
    dest.mkdir(parents=True, exist_ok=True)
    (dest / "BENCHMARKS-minimax.md").write_text(text)
    (dest / "benchmarks-minimax.json").write_text(json.dumps(out, indent=2))
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
