"""Benchmark tasks that need a fresh process; prints one JSON object.

Usage: python benchmarks/_worker.py TASK [ARGS]
  fresh              import kinsym.fourbar + first synthesis (digits=None)
  batch N WORKERS    synthesize_batch on N vehicle-like cases: time, rate,
                     peak resident memory
"""

from __future__ import annotations

import time

T_START = time.perf_counter()

import json  # noqa: E402
import resource  # noqa: E402
import sys  # noqa: E402

DUDITA = (0.46, (-40.0, 31.1918), 40)


def _rss_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # KiB on Linux


def fresh() -> dict:
    t0 = time.perf_counter()
    from kinsym.fourbar import synthesize

    t1 = time.perf_counter()
    res = synthesize(*DUDITA, digits=None)
    t2 = time.perf_counter()
    return {"import_s": t1 - t0, "first_synthesis_s": t2 - t1,
            "import_plus_first_s": t2 - t0,
            "n_critical_points": len(res.critical_points)}


def batch_cases(n_cases: int, seed: int = 0):
    import numpy as np

    rng = np.random.default_rng(seed)
    rho = rng.uniform(0.3, 1.0, n_cases)
    lo = rng.uniform(-60.0, -25.0, n_cases)
    hi = rng.uniform(0.5, 0.95, n_cases) * np.degrees(np.arctan2(1.0, rho))
    return rho, lo, hi


def batch(n_cases: int, workers: int) -> dict:
    import numpy as np

    from kinsym.fourbar import synthesize_batch

    rho, lo, hi = batch_cases(n_cases)
    synthesize_batch(rho[:64], lo[:64], hi[:64], 40)  # kernels built
    rss_before = _rss_mib()
    t0 = time.perf_counter()
    res = synthesize_batch(rho, lo, hi, 40, workers=workers)
    t = time.perf_counter() - t0
    return {"cases": n_cases, "workers": workers, "seconds": t,
            "profile": _profile(rho[:4000], lo[:4000], hi[:4000]),
            "syntheses_per_s": n_cases / t, "valid": int(res.valid.sum()),
            "proven": int(res.certified.sum()),
            "escalated": int(np.count_nonzero(res.escalated)),
            "rss_after_warmup_mib": rss_before, "peak_rss_mib": _rss_mib()}


#: the batch's parts, by the functions that own them (shares of the total)
PARTS = {"front": "compiled front", "back": "compiled back",
         "float_roots": "discs' Python tiers", "structural": "structural error",
         "solve_mp": "30-digit reruns", "_optimum": "shaping the optimum"}


def _profile(rho, lo, hi) -> list[tuple[str, float]]:
    """Shares of the batch's time per part, one thread under cProfile."""
    import cProfile
    import pstats

    from kinsym.fourbar import synthesize_batch

    prof = cProfile.Profile()
    prof.enable()
    synthesize_batch(rho, lo, hi, 40, workers=1)
    prof.disable()
    stats = pstats.Stats(prof).stats
    total = max(row[3] for row in stats.values())
    out = {}
    for (_f, _l, name), row in stats.items():
        key = name.rsplit(".", 1)[-1].rstrip(">}")
        if key in PARTS:
            out[PARTS[key]] = out.get(PARTS[key], 0.0) + row[3] / total
    return sorted(out.items(), key=lambda t: -t[1])


def main(argv: list[str]) -> None:
    task = argv[0]
    if task == "fresh":
        out = fresh()
    elif task == "batch":
        out = batch(int(argv[1]), int(argv[2]))
    else:
        raise SystemExit(f"unknown task {task!r}")
    print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv[1:])
