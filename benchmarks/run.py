"""`make bench`: the four-bar engine against the project's speed goals.

Writes build/BENCHMARKS.md and build/benchmarks.json. Only the public API is
timed. The scalar cases and the multistart baseline run in this one process
(so their ratio holds); the batch and the fresh import run in subprocesses
of benchmarks/_worker.py. Every figure in the report is measured in the run.

    .venv/bin/python benchmarks/run.py [--quick] [--out DIR]
"""

from __future__ import annotations

import argparse
import cProfile
import json
import os
import pstats
import subprocess
import sys
import time
from pathlib import Path

import _structural
import numpy as np
from _timing import fmt_time, machine_info, measure
from scipy.optimize import minimize
from scipy.stats import qmc

from kinsym.fourbar import design_error_function, synthesize
from kinsym.fourbar.paper import DUDITA as PAPER
from kinsym.markdown_table import table

ROOT = Path(__file__).resolve().parent.parent
WORKER = Path(__file__).resolve().parent / "_worker.py"
DUDITA = (PAPER["rho"], PAPER["phi1_deg"], PAPER["n"])
N_STARTS = 64

# the project's goals (make bench judges each measured figure against them)
GOALS = {
    "fast_median_s": 60e-6,  # synthesize(digits=None), count proven
    "fast_stretch_s": 30e-6,
    "speedup_vs_multistart": 3000.0,
    "digits50_median_s": 10e-3,
    "batch_per_s_1": 20_000.0,  # proven syntheses per second, one thread
    "batch_per_s": 40_000.0,  # the same on 2 threads
    "batch_stretch_per_s": 50_000.0,
    "batch_1e6_mib": 400.0,
    "fresh_ratio": 3.0,  # warm first synthesis / `python -c "import numpy"`
}


def _sub(args: list[str], timeout: float = 900.0) -> dict:
    """A worker task's JSON, or the failure (timeout, crash)."""
    try:
        cp = subprocess.run([sys.executable, str(WORKER), *args], capture_output=True,
                            text=True, timeout=timeout, env=dict(os.environ), cwd=ROOT)
    except subprocess.TimeoutExpired:
        return {"status": f"timeout after {timeout:g} s"}
    if cp.returncode != 0:
        tail = (cp.stderr.strip().splitlines() or ["?"])[-1]
        return {"status": f"crashed (exit {cp.returncode}): {tail[:160]}"}
    return json.loads(cp.stdout.strip().splitlines()[-1])


def multistart() -> list[tuple[float, float, float]]:
    """64-start BFGS on z with its analytic gradient (Sobol starts in a box)."""
    fun, jac = design_error_function(*DUDITA)
    starts = qmc.scale(qmc.Sobol(2, scramble=True, seed=0).random(N_STARTS),
                       [-5.0, -5.0], [5.0, 5.0])
    out = []
    for s in starts:
        r = minimize(fun, s, jac=jac, method="BFGS", options={"gtol": 1e-12,
                                                               "maxiter": 2000})
        out.append((float(r.x[0]), float(r.x[1]), float(r.fun)))
    return out


STAGES = {"front": "compiled: data, moments, octic + bound, discs",
          "back": "compiled: x, Newton, kind, z",
          "float_roots": "discs' Python tiers (where the compiled discs fail)",
          "structural": "compiled structural error",
          "_shape": "result objects (API edge)",
          "octic_with_bound": "octic + rigorous error bound",
          "disc_roots": "float roots + inclusion discs",
          "data_errors": "a-priori bounds of the data's rounding",
          "data_term": "the data's effect on the octic (gradient bound)",
          "moments_float": "moments (fixed-order sums)",
          "compensated_sums": "moments' compensation (two_sum/two_prod)",
          "dd_discs": "double-double discs (where the float discs overlap)",
          "phi_float": "data set phi1, phi2",
          "x_candidates": "x from the cubics", "newton": "Newton polish",
          "design_error": "z from the data",
          "structural_many": "structural error (the 1001-point grid's answer)",
          "disc_certificate": "certificate (exact r0, origin Hessian)",
          "_data_moments_hp": "data and moments at high precision (integer balls)",
          "isolate": "exact octic + isolation (integer discs)",
          "isolate_balls": "octic over the moment balls + isolation",
          "_x_mp": "x from the cubics (high precision)",
          "_newton_mp": "Newton polish (high precision)",
          "synthesize": "total"}


def _stage(name: str) -> str:
    """A profiled function's key in STAGES (a built-in one by its method)."""
    for mod in ("_cengine", "_cstructural"):
        if f"{mod}." in name:
            return name.rsplit(".", 1)[-1].rstrip(">}")
    return name


def profile(calls: int, digits: int | None) -> list[tuple[str, float]]:
    """Where synthesize(digits=...) spends its time: per-call seconds of each
    stage (cumulative time of the engine's functions), largest first."""
    synthesize(*DUDITA, digits=digits)
    prof = cProfile.Profile()
    prof.enable()
    for _ in range(calls):
        synthesize(*DUDITA, digits=digits)
    prof.disable()
    out = [(STAGES[_stage(name)], row[3] / calls)
           for (_f, _l, name), row in pstats.Stats(prof).stats.items()
           if _stage(name) in STAGES]
    return sorted(out, key=lambda t: -t[1])


def run_all(quick: bool) -> dict:
    reps = 3 if quick else 7
    rep: dict = {"machine": machine_info(), "goals": GOALS}
    print("synthesize(digits=None) ...", flush=True)
    fast = synthesize(*DUDITA, digits=None)
    rep["fast"] = {**measure(lambda: synthesize(*DUDITA, digits=None), repeats=reps),
                   "root_method": fast.root_method,
                   "n_real_proven": fast.certificate.n_real}
    print("64-start BFGS ...", flush=True)
    rep["multistart"] = measure(multistart, repeats=max(3, reps // 2), min_time=0.0)
    ends = multistart()
    gm = fast.critical_points[fast.global_minimum_index]
    rep["multistart"]["found_global_minimum"] = any(
        abs(x - gm.x) < 1e-5 and abs(y - gm.y) < 1e-5 for x, y, _ in ends)
    print("synthesize(digits=50) ...", flush=True)
    rep["digits50"] = measure(lambda: synthesize(*DUDITA, digits=50), repeats=reps,
                              min_time=0.5)
    print("structural error ...", flush=True)
    rep["structural"] = _structural.run(DUDITA, reps)
    print("profile ...", flush=True)
    rep["profile"] = profile(100 if quick else 300, None)
    rep["profile50"] = profile(10 if quick else 30, 50)
    print("batch (subprocesses) ...", flush=True)
    # both sizes large enough that the chunks are full size on two threads:
    # the memory slope between them is then the per-case result arrays alone
    sizes = (40_000, 80_000) if not quick else (4_000, 12_000)
    rep["batch"] = [_sub(["batch", str(n), "2"]) for n in sizes]
    rep["batch_one_thread"] = _sub(["batch", str(sizes[-1]), "1"])
    print("fresh processes ...", flush=True)
    rep["fresh"] = [_sub(["fresh"]) for _ in range(3)]
    rep["cold"] = fresh_processes(5)
    return rep


FIRST = "from kinsym.fourbar import synthesize; synthesize(0.46)"


def fresh_processes(repeats: int) -> dict:
    """Wall seconds of a whole fresh interpreter: ``python -c "import numpy"``
    and the warm first synthesis ``python -c FIRST``, interleaved, each once
    unmeasured (the file cache warm), medians."""
    env = dict(os.environ)

    def wall(code: str) -> float:
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True, env=env, cwd=ROOT,
                       capture_output=True, timeout=300)
        return time.perf_counter() - t0

    wall("import numpy")
    wall(FIRST)
    numpy_s, first_s = [], []
    for _ in range(repeats):
        numpy_s.append(wall("import numpy"))
        first_s.append(wall(FIRST))
    probe = subprocess.run([sys.executable, "-c", FIRST + "; import sys; print("
                            "sorted({k.split('.')[0] for k in sys.modules}))"],
                           capture_output=True, text=True, env=env, cwd=ROOT,
                           timeout=300)
    return {"numpy_s": float(np.median(numpy_s)), "first_s": float(np.median(first_s)),
            "top_modules": probe.stdout.strip()}


def _threads(one: dict, rate: float) -> str:
    if "syntheses_per_s" not in one:
        return ""
    r1 = one["syntheses_per_s"]
    return (f"; the second thread adds {rate / r1 - 1:.0%} (the compiled loops "
            "release the GIL; the Python between them and the escalated cases' "
            "Arb reruns hold it)")


def _batch_cause(b: dict) -> str:
    prof = b.get("profile") or []
    return ("measured in the worker under cProfile: " + ", ".join(
        f"{k} {v:.0%}" for k, v in prof[:4])) if prof else "no profile"


def judge(rep: dict) -> list[tuple[str, str, str, bool | None, str]]:
    """(goal, target, measured, met, cause of a miss) rows."""
    g = rep["goals"]
    prof = dict(rep["profile"])
    top = [f"{k} {fmt_time(v)}" for k, v in rep["profile"] if k != "total"][:3]
    top50 = [f"{k} {fmt_time(v)}" for k, v in rep["profile50"] if k != "total"][:3]
    fast = rep["fast"]["median_s"]
    ratio = rep["multistart"]["median_s"] / fast
    target = (f"<= {fmt_time(g['fast_median_s'])} (stretch "
              f"{fmt_time(g['fast_stretch_s'])})")
    rows = [("synthesize(digits=None), count proven", target, fmt_time(fast),
             fast <= g["fast_median_s"],
             "under cProfile, per call: " + ", ".join(top)
             + f" of {fmt_time(prof.get('total'))}; the compiled stages are a "
             "small part: the Python around them (validation, the engine's "
             "array glue, the certificate's exact checks, the result objects) "
             "is the rest"),
            ("speed-up over 64-start BFGS, same process",
             f">= {g['speedup_vs_multistart']:g}x", f"{ratio:.0f}x",
             ratio >= g["speedup_vs_multistart"], "follows from the median above"),
            ("synthesize(digits=50)", f"<= {fmt_time(g['digits50_median_s'])}",
             fmt_time(rep["digits50"]["median_s"]),
             rep["digits50"]["median_s"] <= g["digits50_median_s"],
             "under cProfile, per call: " + ", ".join(top50))]
    ok = [b for b in rep["batch"] if "syntheses_per_s" in b]
    if ok:
        big = ok[-1]
        rate = big["syntheses_per_s"]
        one = rep.get("batch_one_thread", {})
        if "syntheses_per_s" in one:
            r1 = one["syntheses_per_s"]
            rows.append(("batch, proven syntheses per second (1 thread)",
                         f">= {g['batch_per_s_1']:,.0f}", f"{r1:,.0f}",
                         r1 >= g["batch_per_s_1"],
                         f"{one['escalated']} of {one['cases']:,} cases reran at "
                         "30 digits; per case "
                         f"{fmt_time(one['seconds'] / one['cases'])}: "
                         + _batch_cause(one)))
        rows.append(("batch, proven syntheses per second (2 threads)",
                     f">= {g['batch_per_s']:,.0f} (stretch "
                     f"{g['batch_stretch_per_s']:,.0f})", f"{rate:,.0f}",
                     rate >= g["batch_per_s"],
                     f"{big['escalated']} of {big['cases']:,} cases reran at 30 "
                     f"digits; per case {fmt_time(2 * big['seconds'] / big['cases'])}"
                     " of core time: " + _batch_cause(big)
                     + _threads(one, rate)))
        if len(ok) > 1:
            a, b = ok[0], ok[-1]
            slope = max(0.0, (b["peak_rss_mib"] - a["peak_rss_mib"])
                        / (b["cases"] - a["cases"]))
            est = max(a["peak_rss_mib"], b["peak_rss_mib"]) + slope * (1e6 - b["cases"])
            rows.append(("peak memory for 10^6 cases",
                         f"<= {g['batch_1e6_mib']:,.0f} MiB",
                         f"{est:,.0f} MiB (extrapolated from {a['peak_rss_mib']:.0f} "
                         f"and {b['peak_rss_mib']:.0f} MiB at {a['cases']:,} and "
                         f"{b['cases']:,} cases)", est <= g["batch_1e6_mib"],
                         "per-case result arrays grow with N; the chunk's working "
                         "set does not"))
    else:
        rows.append(("batch", "-", rep["batch"][0].get("status", "?"), None, ""))
    cold = rep.get("cold", {})
    if "first_s" in cold:
        ratio_f = cold["first_s"] / cold["numpy_s"]
        fr = [f for f in rep["fresh"] if "import_s" in f]
        imp = float(np.median([f["import_s"] for f in fr])) if fr else None
        first = float(np.median([f["first_synthesis_s"] for f in fr])) if fr else None
        rows.append((f"warm first synthesis, `python -c \"{FIRST}\"`",
                     f"<= {g['fresh_ratio']:g}x `python -c \"import numpy\"`",
                     f"{fmt_time(cold['first_s'])} = {ratio_f:.1f}x "
                     f"{fmt_time(cold['numpy_s'])}", ratio_f <= g["fresh_ratio"],
                     f"inside it: import kinsym.fourbar {fmt_time(imp)}, first "
                     f"synthesize(digits=None) {fmt_time(first)}; top-level "
                     f"modules loaded: {cold.get('top_modules', '?')}"))
    return rows


def markdown(rep: dict, rows) -> str:
    m = rep["machine"]
    load = ", ".join(f"{v:.2f}" for v in m["load_average_at_start"])
    lines = ["# Benchmarks", "",
             f"Machine: {m['cpu_model']}, {m['usable_cores']} usable cores, load "
             f"average at start {load}; Python {m['python']}; "
             + ", ".join(f"{k} {v}" for k, v in m["versions"].items()) + ".", "",
             f"Data set: rho = {DUDITA[0]:g}, phi1 in [{DUDITA[1][0]:g}, "
             f"{DUDITA[1][1]:g}] deg, n = {DUDITA[2]}. The root count is proven "
             f"on every call ({rep['fast']['root_method']}; "
             f"{rep['fast']['n_real_proven']} real roots).", ""]
    lines += table(("goal", "target", "measured", "met", "cause of a miss"),
                   [(goal, target, got,
                     "yes" if met else ("-" if met is None else "no"),
                     "" if met else cause)
                    for goal, target, got, met, cause in rows])
    ms = rep["multistart"]
    lines += ["", f"64-start BFGS: median {fmt_time(ms['median_s'])}; it "
              f"{'found' if ms['found_global_minimum'] else 'missed'} the global "
              "minimum, and it cannot prove that no critical point was missed.", "",
              "## Where the time goes: synthesize(digits=None), per call", "",
              "Cumulative time per stage under cProfile, whose overhead inflates "
              "Python-heavy stages: the shares matter, the median above is the "
              "time.", ""]
    lines += table(("stage", "time"), [(k, fmt_time(v)) for k, v in rep["profile"]])
    lines += ["", "## Where the time goes: synthesize(digits=50), per call", "",
              "Cumulative time per stage under cProfile, whose overhead inflates "
              "Python-heavy stages: the shares matter, the median above is the "
              "time.", ""]
    lines += table(("stage", "time"),
                   [(k, fmt_time(v)) for k, v in rep["profile50"]])
    lines += _structural.markdown(rep.get("structural", {}))
    lines += ["", "## Batch runs", ""]
    runs = [*rep["batch"], rep.get("batch_one_thread", {})]
    lines += table(("cases", "threads", "seconds", "per second", "escalated",
                    "peak RSS"),
                   [(f"{b['cases']:,}", b["workers"], f"{b['seconds']:.2f}",
                     f"{b['syntheses_per_s']:,.0f}", b["escalated"],
                     f"{b['peak_rss_mib']:.0f} MiB")
                    for b in runs if "seconds" in b])
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=str(ROOT / "build"))
    args = ap.parse_args()
    t0 = time.perf_counter()
    rep = run_all(args.quick)
    rows = judge(rep)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "benchmarks.json").write_text(json.dumps(rep, indent=1, default=str))
    (out / "BENCHMARKS.md").write_text(markdown(rep, rows))
    print(f"wrote {out / 'BENCHMARKS.md'} in {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
