"""The tolerance Monte Carlo's speed goal: 10^5 samples <= 5 s per design.

Times :func:`kinsym.tolerance.monte_carlo` (derivations and kernels warmed
first) on Dudita's trapezoid optimum, on the focal six-bar of the paper and
on the rack and pinion of :func:`kinsym.rack.rack_and_pinion` for Dudita's
specification (1.2 m track), both assembly modes, ISO 2768-m, and prints
one JSON line: wall seconds and CPU seconds (on a shared machine the wall
time includes other work), the p99 max error of each (deg) and the goal.

    .venv/bin/python benchmarks/tolerance.py [--samples N]
"""

from __future__ import annotations

import argparse
import json
import time

from _timing import machine_info

from kinsym.focal import paper_example
from kinsym.fourbar.paper import DUDITA
from kinsym.rack import rack_and_pinion
from kinsym.refine.study import dudita_synthesis
from kinsym.tolerance import (
    monte_carlo,
    rack_mechanism,
    sixbar_mechanism,
    spec_for,
    trapezoid_from_point,
)

GOAL_S = 5.0  # per design, 10^5 samples


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=100_000)
    args = ap.parse_args()
    track = 0.6
    mechs = {"trapezoid": trapezoid_from_point(
        dudita_synthesis().global_minimum, track, track / DUDITA["rho"],
        DUDITA["phi1_deg"]),
        "sixbar": sixbar_mechanism(paper_example(), 1 / DUDITA["rho"],
                                   DUDITA["phi1_deg"]),
        "rack": rack_mechanism(rack_and_pinion(1.2, 1.2 / DUDITA["rho"]))}
    out = {"machine": machine_info(), "samples": args.samples, "goal_s": GOAL_S}
    for name, m in mechs.items():
        spec = spec_for(m, "ISO2768-m")
        for toe in (False, True):
            monte_carlo(m, spec, toe_set=toe, samples=100)  # warm
            t0, c0 = time.perf_counter(), time.process_time()
            st = monte_carlo(m, spec, toe_set=toe, samples=args.samples)
            key = f"{name}_{'toe_set' if toe else 'as_made'}"
            out[f"{key}_p99_deg"] = st.percentiles()["p99"]
            out[f"{key}_s"] = time.perf_counter() - t0
            # CPU seconds: the wall time of an unloaded core (one thread)
            out[f"{key}_cpu_s"] = time.process_time() - c0
    out["met"] = all(v <= GOAL_S for k, v in out.items() if k.endswith("_s")
                     and k != "goal_s")
    out["met_in_cpu_time"] = all(v <= GOAL_S for k, v in out.items()
                                 if k.endswith("_cpu_s"))
    print(json.dumps(out))


if __name__ == "__main__":
    main()
