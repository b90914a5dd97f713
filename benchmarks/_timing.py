"""Timing on time.perf_counter: warm-up, calibrated loops, repeats."""

from __future__ import annotations

import os
import platform
import statistics
import time
from collections.abc import Callable
from importlib import metadata


def measure(func: Callable[[], object], *, repeats: int = 7, min_time: float = 0.2,
            warmup: int = 1, max_number: int = 100_000) -> dict:
    """Per-call seconds: median / min / max over ``repeats`` timed loops.

    The loop length is calibrated so that one loop lasts >= ``min_time``
    (a single call for slow functions); ``iterations`` = total calls timed.
    """
    for _ in range(warmup):
        func()
    number, t = 1, 0.0
    while True:
        t0 = time.perf_counter()
        for _ in range(number):
            func()
        t = time.perf_counter() - t0
        if t >= min_time or number >= max_number:
            break
        number = min(max_number, max(number * 2, int(number * min_time / max(t, 1e-9))))
    per = [t / number]
    for _ in range(repeats - 1):
        t0 = time.perf_counter()
        for _ in range(number):
            func()
        per.append((time.perf_counter() - t0) / number)
    return {"median_s": statistics.median(per), "min_s": min(per), "max_s": max(per),
            "iterations": number * repeats, "repeats": repeats}


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine_info() -> dict:
    versions = {}
    for pkg in ("numpy", "scipy", "sympy", "mpmath", "python-flint", "kinsym"):
        try:
            versions[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            versions[pkg] = "not installed"
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:
        usable = os.cpu_count()
    return {"cpu_model": _cpu_model(), "logical_cores": os.cpu_count(),
            "usable_cores": usable, "load_average_at_start": list(os.getloadavg()),
            "python": platform.python_version(),
            "implementation": platform.python_implementation(),
            "platform": platform.platform(), "versions": versions}


def fmt_time(s: float | None) -> str:
    if s is None:
        return "-"
    if s < 1e-3:
        return f"{s * 1e6:.1f} us"
    if s < 1.0:
        return f"{s * 1e3:.2f} ms"
    return f"{s:.2f} s"
