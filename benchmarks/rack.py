"""Rack-and-pinion timings: the certified least-squares solve and the
constrained optimum on Dudita's specification (t / wheelbase = 0.46, inner
40 deg, mu >= 35 deg, default box), and the optimum against 8 seeds of
differential evolution in the same box. Warm kernels; only the public API.

    .venv/bin/python benchmarks/rack.py [--out DIR] [--seeds N]

Writes DIR/rack-benchmarks.json (default build/) and prints the goals table:
wall-clock medians and, beside them, the process CPU time (a loaded machine
inflates the first, not the second).
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from _timing import fmt_time, machine_info

from kinsym.markdown_table import table
from kinsym.rack import DEFAULT_BOX, ackermann, lsq, rack_and_pinion
from kinsym.rack.api import GRID
from kinsym.rack.kernels import kernels
from kinsym.rack.optimum import de_baseline, objective

ROOT = Path(__file__).resolve().parent.parent
GOALS = {"certified_lsq_s": 1.0, "constrained_optimum_s": 10.0}
RATIO, TRACK, MU = 0.46, 1.6, 35.0


def _time(func, repeats: int) -> tuple[float, float]:
    """(median wall s, median CPU s) over ``repeats`` calls."""
    wall, cpu = [], []
    for _ in range(repeats):
        w, c = time.perf_counter(), time.process_time()
        func()
        wall.append(time.perf_counter() - w)
        cpu.append(time.process_time() - c)
    return statistics.median(wall), statistics.median(cpu)


def de_runs(seeds: int) -> list[float]:
    """Best penalised max error (rad) of each seed of differential evolution
    in the default box on the optimum's grid (kinsym.rack.optimum.de_baseline)."""
    inner = math.radians(40.0) * np.arange(GRID) / (GRID - 1)
    return de_baseline(inner, ackermann(RATIO)(inner), math.radians(MU),
                       DEFAULT_BOX, seeds)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "build"))
    ap.add_argument("--seeds", type=int, default=8)
    args = ap.parse_args(argv)
    kernels()
    P = lsq.problem(ackermann(RATIO), 40.0)
    crit = lsq.critical_points(P)
    res = rack_and_pinion(TRACK, TRACK / RATIO, mu_min_deg=MU)
    figures = {
        "certified_lsq_s": _time(lambda: lsq.critical_points(P), 5),
        "constrained_optimum_s": _time(
            lambda: rack_and_pinion(TRACK, TRACK / RATIO, mu_min_deg=MU), 3),
    }
    rows = [[k, fmt_time(w), fmt_time(c), fmt_time(GOALS[k]),
             "met" if w <= GOALS[k] else "missed"]
            for k, (w, c) in figures.items()]
    print("\n".join(table(["case", "median wall", "median CPU", "goal", ""], rows)))
    inner = math.radians(40.0) * np.arange(GRID) / (GRID - 1)
    ours = objective(res.design, inner, ackermann(RATIO)(inner), math.radians(MU))[0]
    t0 = time.process_time()
    runs = de_runs(args.seeds)
    de_cpu = time.process_time() - t0
    print(f"\nconstrained optimum on the grid: {math.degrees(ours):.6f} deg; "
          f"differential evolution, {args.seeds} seeds: best "
          f"{math.degrees(min(runs)):.6f} deg, worst {math.degrees(max(runs)):.6f}"
          f" deg ({de_cpu:.1f} s CPU); local optima listed: "
          f"{len(res.local_optima)}")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "rack-benchmarks.json").write_text(json.dumps({
        "figures_s": {k: {"wall": w, "cpu": c} for k, (w, c) in figures.items()},
        "goals_s": GOALS, "machine": machine_info(),
        "critical_points": len(crit.points),
        "critical_points_complete": crit.complete,
        "max_error_deg": res.max_error_deg,
        "min_transmission_angle_deg": res.min_transmission_angle_deg,
        "optimum_grid_max_error_deg": math.degrees(ours),
        "differential_evolution_deg": [math.degrees(v) for v in runs],
        "local_optima": len(res.local_optima),
    }, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
