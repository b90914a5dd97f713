"""Benchmark tasks that need a fresh process; prints one JSON object.

Usage: python benchmarks/_worker.py TASK [ARGS]
  fresh            import kinsym + first synthesis (digits=None), warm cache
  cold             derivation from scratch (run with KINSYM_NO_CACHE=1)
  sympy MODE       sympy's direct solve of (11a)-(11b), see _baselines
  batch N REPEATS  synthesize_batch on N cases; time, rate, peak memory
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
    import kinsym.fourbar  # noqa: F401

    t1 = time.perf_counter()
    from kinsym.fourbar import synthesize

    res = synthesize(*DUDITA, digits=None)
    t2 = time.perf_counter()
    return {"import_s": t1 - t0, "first_synthesis_s": t2 - t1,
            "import_plus_first_s": t2 - t0, "since_interpreter_main_s": t2 - T_START,
            "n_critical_points": len(res.critical_points)}


def cold() -> dict:
    import os

    from kinsym import cache

    assert not cache.enabled(), "run with KINSYM_NO_CACHE=1"
    t0 = time.perf_counter()
    from kinsym.fourbar import derivation, kernels

    t1 = time.perf_counter()
    derivation.bundle()  # derive_all() from the definitions (cache off)
    t2 = time.perf_counter()
    kernels.octic_cse()  # common subexpressions of r8..r0
    t3 = time.perf_counter()
    kernels.kernels("numpy")  # lambdify every kernel
    t4 = time.perf_counter()
    return {"import_s": t1 - t0, "derive_all_s": t2 - t1, "octic_cse_s": t3 - t2,
            "lambdify_s": t4 - t3, "derivation_plus_kernels_s": t4 - t1,
            "KINSYM_NO_CACHE": os.environ.get("KINSYM_NO_CACHE")}


def sympy_task(mode: str) -> dict:
    from _baselines import sympy_direct

    from kinsym.fourbar.data import make_problem, moments

    p = make_problem(*DUDITA)
    return sympy_direct(moments(*p.phi()).tolist(), mode)


def batch_cases(n_cases: int, seed: int = 0):
    import numpy as np

    rng = np.random.default_rng(seed)
    rho = rng.uniform(0.3, 1.0, n_cases)
    lo = rng.uniform(-60.0, -25.0, n_cases)
    hi = rng.uniform(0.5, 0.95, n_cases) * np.degrees(np.arctan2(1.0, rho))
    return rho, lo, hi


def batch(n_cases: int, repeats: int, workers: int) -> dict:
    import statistics

    from kinsym.fourbar.batch import synthesize_batch

    rho, lo, hi = batch_cases(n_cases)
    synthesize_batch(rho[:64], lo[:64], hi[:64], 40)  # kernels built
    rss_before = _rss_mib()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = synthesize_batch(rho, lo, hi, 40, workers=workers)
        times.append(time.perf_counter() - t0)
    med = statistics.median(times)
    return {"cases": n_cases, "workers": workers, "repeats": repeats,
            "median_s": med, "min_s": min(times), "max_s": max(times),
            "syntheses_per_s": n_cases / med,
            "valid": int(res.valid.sum()), "certified": int(res.certified.sum()),
            "ill_conditioned": int(res.ill_conditioned.sum()),
            "rss_after_warmup_mib": rss_before, "peak_rss_mib": _rss_mib()}


def batch_traced(n_cases: int) -> dict:
    import tracemalloc

    from kinsym.fourbar.batch import synthesize_batch

    rho, lo, hi = batch_cases(n_cases)
    synthesize_batch(rho[:64], lo[:64], hi[:64], 40)
    tracemalloc.start()
    synthesize_batch(rho, lo, hi, 40)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return {"cases": n_cases, "tracemalloc_peak_mib": peak / 2**20}


def main(argv: list[str]) -> None:
    task = argv[0]
    if task == "fresh":
        out = fresh()
    elif task == "cold":
        out = cold()
    elif task == "sympy":
        out = sympy_task(argv[1])
    elif task == "batch":
        out = batch(int(argv[1]), int(argv[2]), int(argv[3]))
    elif task == "batch-traced":
        out = batch_traced(int(argv[1]))
    else:
        raise SystemExit(f"unknown task {task!r}")
    print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv[1:])
