"""`make bench`: kinsym's four-bar fast path against its baselines.

Writes build/BENCHMARKS.md and build/benchmarks.json. Every kinsym case and
the in-process baselines run in this one process (so ratios hold); cases
that need a fresh interpreter (cold start, sympy with a time limit, the 1e5
batch with its peak memory) run in subprocesses of benchmarks/_worker.py.

    .venv/bin/python benchmarks/run.py [--full] [--quick] [--out DIR]

Case (h) quotes the wall times of `make reproduce` and `make test` that the
Makefile recorded last (build/walltimes.json) and runs the missing ones;
--full re-times both; --quick uses fewer repeats and skips (h)
(development only; the targets are judged on a default run).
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

import numpy as np
from _baselines import distinct, multistart, multistart_problem
from _timing import fmt_time, machine_info, measure

from kinsym.fourbar import synthesis, synthesize
from kinsym.fourbar.certify import certify_octic
from kinsym.fourbar.data import make_problem, moments
from kinsym.fourbar.kernels import kernels
from kinsym.fourbar.roots import real_roots_float
from kinsym.fourbar.structural import structural_error

# the Hessian classification of synthesis (public name since 5109e4f)
_classify = synthesis.classify
ROOT = Path(__file__).resolve().parent.parent
WORKER = Path(__file__).resolve().parent / "_worker.py"
RHO, RANGE, N = 0.46, (-40.0, 31.1918), 40  # Dudita's data set (Sec. 2.4.1)
SYMPY_TIMEOUT = 120.0
SYMPY_MODES = ("float-solve_poly_system", "float-resultant", "exact-resultant",
               "exact-solve_poly_system")
N_SCALING = (10, 100, 1_000, 10_000, 100_000)
BATCH_CASES = 100_000
OCTIC_NP = "octic kernel, M as numpy scalars (as synthesize)"
OCTIC_PY = "octic kernel, M as Python floats (M.tolist())"

TARGETS = {  # case: (description, limit, unit)
    "a": "median <= 150 us, >= 1000x faster than (c), every minimum (c) finds",
    "b": "median <= 20 ms",
    "d0": "median <= 5 ms",
    "e": ">= 50,000 syntheses/s and < 1 GiB peak for 1e5 cases",
    "g": "derivation from scratch <= 2 s; fresh import + first synthesis <= 1.5 s",
    "h": "make reproduce <= 3 min; make test <= 10 min",
}


def _sub(args: list[str], env: dict | None = None, timeout: float = 600.0) -> dict:
    """Run a worker task; its JSON, or the failure (timeout, crash)."""
    full_env = {**os.environ, **(env or {})}
    t0 = time.perf_counter()
    try:
        cp = subprocess.run([sys.executable, str(WORKER), *args], capture_output=True,
                            text=True, timeout=timeout, env=full_env, cwd=ROOT)
    except subprocess.TimeoutExpired:
        return {"status": f"timeout after {timeout:g} s", "wall_s": timeout}
    wall = time.perf_counter() - t0
    if cp.returncode != 0:
        tail = (cp.stderr.strip().splitlines() or ["?"])[-1]
        return {"status": f"crashed (exit {cp.returncode}): {tail[:160]}",
                "wall_s": wall}
    out = json.loads(cp.stdout.strip().splitlines()[-1])
    out["wall_s"] = wall
    return out


# ----------------------------------------------------------------------- cases

def core_fast_path(problem, k):
    """(a) core: moments, octic, real roots, x + Newton, kind, link lengths."""
    p1, p2 = problem.phi()
    M = moments(p1, p2)
    Ml = M.tolist()
    r = np.array(k.octic(Ml), dtype=float)
    roots = real_roots_float(r, M)
    out = []
    for x, y, _res in synthesis._float_points(Ml, roots.y):
        kind, _ev = _classify(*(float(v) for v in k.hess(x, y, Ml)))
        out.append((x, y, kind, float(k.z(x, y, Ml)), k.links(x, y)))
    return out


def case_a(rep: dict, reps: int) -> dict:
    k = kernels("numpy")
    problem = make_problem(RHO, RANGE, N)
    full = measure(lambda: synthesize(RHO, RANGE, N, digits=None), repeats=reps)
    core = measure(lambda: core_fast_path(problem, k), repeats=reps)
    rep["a_full"] = {**full, "label": "(a) fast path, synthesize(digits=None)"}
    rep["a_core"] = {**core, "label": "(a) core: no structural error, no result "
                     "objects"}
    return {"full": full, "core": core}


def breakdown(reps: int) -> dict:
    """Where the fast path spends its time (the profile behind the gaps)."""
    from kinsym.fourbar import vectorized
    from kinsym.fourbar.structural import structural_many

    k = kernels("numpy")
    problem = make_problem(RHO, RANGE, N)
    p1, p2 = problem.phi()
    M = moments(p1, p2)
    Ml = M.tolist()
    r = np.array(k.octic(Ml), dtype=float)
    ys = real_roots_float(r, M).y
    pts = synthesis._float_points(Ml, ys)
    Mc = M[:, None]
    y = np.asarray(ys)
    pc, px, py = vectorized.x_candidates(np.zeros(y.size, dtype=int), y, Mc)
    Mk = [np.full(px.size, m) for m in Ml]
    xs = np.array([q[0] for q in pts])
    yv = np.array([q[1] for q in pts])
    one = np.ones_like(xs)
    m = {
        "phi (data set, eq. 3a)": lambda: problem.phi(),
        "moments (eq. 10 via 9b)": lambda: moments(p1, p2),
        OCTIC_NP: lambda: k.octic(list(M)),
        OCTIC_PY: lambda: k.octic(Ml),
        "real_roots_float (companion eigvals + doubt logic)":
            lambda: real_roots_float(r, M),
        "x_candidates, all roots (3x3 companions)":
            lambda: vectorized.x_candidates(np.zeros(y.size, dtype=int), y, Mc),
        "newton, all points (vectorized)": lambda: vectorized.newton(px, py, Mk),
        "grad kernel, one call": lambda: k.grad(px, py, Mk),
        "_float_points, all roots": lambda: synthesis._float_points(Ml, ys),
        "structural error, all points (N_EVAL grid)":
            lambda: structural_many(xs, yv, RHO * one, RANGE[0] * one, RANGE[1] * one),
        "structural_error, one point (N_EVAL grid)":
            lambda: structural_error(pts[0][0], pts[0][1], RHO, *RANGE),
    }
    out = {name: measure(f, repeats=max(3, reps // 2), min_time=0.05)["median_s"]
           for name, f in m.items()}
    prof = cProfile.Profile()
    prof.enable()
    for _ in range(50):
        synthesize(RHO, RANGE, N, digits=None)
    prof.disable()
    st = pstats.Stats(prof)
    top = sorted(st.stats.items(), key=lambda kv: -kv[1][2])[:10]
    synthesize(RHO, RANGE, N, digits=50)  # mpmath kernels built outside
    prof_b = cProfile.Profile()
    prof_b.enable()
    for _ in range(3):
        synthesize(RHO, RANGE, N, digits=50)
    prof_b.disable()
    sb = pstats.Stats(prof_b)
    top_b = sorted(sb.stats.items(), key=lambda kv: -kv[1][3])[:12]
    return {"profile_b_cumtime": [
                {"function": f"{Path(f).name}:{ln}({fn})", "calls": v[1],
                 "cumtime_per_synthesis_s": v[3] / 3} for (f, ln, fn), v in top_b],
            "pieces_s": out, "critical_points": len(pts),
            "profile_top_tottime": [
                {"function": f"{Path(f).name}:{ln}({fn})", "calls": v[1],
                 "tottime_per_synthesis_s": v[2] / 50} for (f, ln, fn), v in top]}


def case_c(rep: dict, reps: int, kinsym_minima: list, global_xy) -> dict:
    problem = make_problem(RHO, RANGE, N)
    M = moments(*problem.phi())
    fun, jac, starts = multistart_problem(M)
    t = measure(lambda: multistart(fun, jac, starts), repeats=max(3, reps // 2),
                min_time=0.0)
    ends = multistart(fun, jac, starts)
    found = distinct(ends)
    trivial = [p for p in found if abs(p[0]) < 1e-6 and abs(p[1]) < 1e-6]
    design = [p for p in found if p not in trivial]
    counts = [sum(1 for e in ends if abs(e[0] - p[0]) <= 1e-5 * (1 + abs(p[0]))
                  and abs(e[1] - p[1]) <= 1e-5 * (1 + abs(p[1]))) for p in design]

    def near(p, q):
        return (abs(p[0] - q[0]) <= 1e-5 * (1 + abs(q[0]))
                and abs(p[1] - q[1]) <= 1e-5 * (1 + abs(q[1])))

    info = {"starts": len(starts), "distinct_end_points": len(found),
            "trivial_origin_found": bool(trivial),
            "starts_ending_at_origin": len(ends) - sum(counts),
            "minima": [{"x": p[0], "y": p[1], "z": p[2], "starts": c}
                       for p, c in zip(design, counts, strict=True)],
            "found_global_minimum": any(near(p, global_xy) for p in design),
            "kinsym_finds_all": all(any(near(p, q) for q in kinsym_minima)
                                    for p in design),
            "kinsym_minima": len(kinsym_minima)}
    rep["c"] = {**t, **info, "label": "(c) scipy multistart BFGS, 64 starts"}
    return rep["c"]


def run_all(args) -> dict:
    reps = 3 if args.quick else 7
    rep: dict = {"machine": machine_info(), "data_set": {
        "rho": RHO, "phi1_deg": list(RANGE), "n": N,
        "convention": "n points uniform in phi1, ends included (kinsym.fourbar.data)"},
        "cases": {}}
    cases = rep["cases"]
    print("(a) fast path ...", flush=True)
    res = synthesize(RHO, RANGE, N, digits=None)
    kin_min = [(c.x, c.y) for c in res.critical_points if c.kind == "minimum"]
    g = res.critical_points[res.global_minimum]
    case_a(cases, reps)
    rep["breakdown"] = breakdown(reps)
    print("(b) digits=50 ...", flush=True)
    cases["b"] = {**measure(lambda: synthesize(RHO, RANGE, N, digits=50),
                            repeats=reps, min_time=0.1),
                  "label": "(b) synthesize(digits=50), mpmath polishing"}
    print("(c) scipy multistart ...", flush=True)
    case_c(cases, reps, kin_min, (g.x, g.y))
    print("(d0) certified route ...", flush=True)
    M = moments(*make_problem(RHO, RANGE, N).phi())
    cases["d0"] = {**measure(lambda: certify_octic(M), repeats=reps),
                   "label": "(d0) certify_octic on the float moments (flint)"}
    print("(d) sympy direct solve (subprocesses) ...", flush=True)
    cases["d"] = {"label": "(d) sympy direct solve of (11a)-(11b)", "modes": {
        mode: _sub(["sympy", mode], timeout=SYMPY_TIMEOUT) for mode in SYMPY_MODES}}
    print("(e) batch 1e5 (subprocesses) ...", flush=True)
    n_batch = 10_000 if args.quick else BATCH_CASES
    ncores = rep["machine"]["usable_cores"] or 1
    cases["e"] = {"label": f"(e) synthesize_batch, {n_batch} cases", "runs": [
        _sub(["batch", str(n_batch), "1" if args.quick else "3", str(w)])
        for w in sorted({1, ncores})],
        "traced": _sub(["batch-traced", str(n_batch)])}
    print("(f) scaling with n ...", flush=True)
    prob = {}
    k = kernels("numpy")
    for n in N_SCALING:
        problem = make_problem(RHO, RANGE, n)
        prob[str(n)] = {
            "full": measure(lambda n=n: synthesize(RHO, RANGE, n, digits=None),
                            repeats=max(3, reps // 2), min_time=0.1),
            "core": measure(lambda p=problem: core_fast_path(p, k),
                            repeats=max(3, reps // 2), min_time=0.1)}
    cases["f"] = {"label": "(f) fast path vs n", "by_n": prob}
    print("(g) cold start (subprocesses) ...", flush=True)
    runs = 1 if args.quick else 3
    cold = [_sub(["cold"], env={"KINSYM_NO_CACHE": "1"}) for _ in range(runs)]
    fresh = [_sub(["fresh"]) for _ in range(runs)]
    cases["g"] = {"label": "(g) cold start", "cold": cold, "fresh": fresh}
    cases["h"] = {"label": "(h) make reproduce / make test"}
    rec = {} if args.full else _recorded_walltimes()
    todo = [t for t in ("reproduce", "test") if t not in rec]
    if todo and not args.quick:
        for target in todo:
            print(f"(h) make {target} ...", flush=True)
            t0 = time.perf_counter()
            cp = subprocess.run(["make", target], cwd=ROOT, capture_output=True,
                                text=True)
            cases["h"][target] = {"wall_s": time.perf_counter() - t0,
                                  "exit_code": cp.returncode}
    # otherwise the latest wall times recorded by the Makefile (scripts/timed.py)
    for target in ("reproduce", "test"):
        if target in rec:
            cases["h"][target] = {**rec[target], "recorded": True}
    if args.quick and todo:
        cases["h"]["status"] = "not measured with --quick"
    return rep


def _recorded_walltimes() -> dict:
    path = ROOT / "build" / "walltimes.json"
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return {}


# ---------------------------------------------------------------------- report

def _med(runs: list[dict], key: str) -> float | None:
    vals = sorted(r[key] for r in runs if key in r)
    return vals[len(vals) // 2] if vals else None


def judge(rep: dict) -> list[tuple[str, str, str, bool | None]]:
    c = rep["cases"]
    a, cc = c["a_full"]["median_s"], c["c"]["median_s"]
    ratio = cc / a
    e_best = max(c["e"]["runs"], key=lambda r: r.get("syntheses_per_s", 0))
    e_rate = e_best.get("syntheses_per_s")
    e_peak = max(r.get("peak_rss_mib", 0) for r in c["e"]["runs"])
    cold = _med(c["g"]["cold"], "derivation_plus_kernels_s")
    fresh = _med(c["g"]["fresh"], "import_plus_first_s")
    out = [
        ("a", TARGETS["a"], f"{fmt_time(a)} (core {fmt_time(c['a_core']['median_s'])}),"
         f" {ratio:.0f}x vs (c), finds all of (c)'s minima: "
         f"{c['c']['kinsym_finds_all']}",
         a <= 150e-6 and ratio >= 1000 and c["c"]["kinsym_finds_all"]),
        ("b", TARGETS["b"], fmt_time(c["b"]["median_s"]), c["b"]["median_s"] <= 20e-3),
        ("d0", TARGETS["d0"], fmt_time(c["d0"]["median_s"]),
         c["d0"]["median_s"] <= 5e-3),
        ("e", TARGETS["e"], f"{e_rate:,.0f}/s (workers={e_best.get('workers')}), "
         f"peak RSS {e_peak:.0f} MiB" if e_rate else "failed",
         bool(e_rate) and e_rate >= 50_000 and e_peak < 1024),
        ("g", TARGETS["g"], f"derivation+kernels {fmt_time(cold)}, fresh import + "
         f"first synthesis {fmt_time(fresh)}",
         cold is not None and fresh is not None and cold <= 2 and fresh <= 1.5),
    ]
    h = c["h"]
    if "reproduce" in h and "test" in h:
        r, t = h["reproduce"], h["test"]
        out.append(("h", TARGETS["h"], f"reproduce {fmt_time(r['wall_s'])} (exit "
                    f"{r['exit_code']}), test {fmt_time(t['wall_s'])} (exit "
                    f"{t['exit_code']})", r["wall_s"] <= 180 and t["wall_s"] <= 600
                    and r["exit_code"] == 0 and t["exit_code"] == 0))
    else:
        out.append(("h", TARGETS["h"], h.get("status", "only one of the two "
                                             "recorded yet"), None))
    return out


def _row(name: str, t: dict, note: str = "") -> str:
    return (f"| {name} | {fmt_time(t['median_s'])} | {fmt_time(t['min_s'])} | "
            f"{fmt_time(t['max_s'])} | {t['iterations']} | {note} |")


def markdown(rep: dict, verdicts) -> str:
    c, m, bd = rep["cases"], rep["machine"], rep["breakdown"]
    L = ["# kinsym benchmarks", "",
         f"Machine: {m['cpu_model']}, {m['logical_cores']} logical cores "
         f"({m['usable_cores']} usable), load average at start "
         f"{', '.join(f'{v:.2f}' for v in m['load_average_at_start'])}; Python "
         f"{m['python']}; " + ", ".join(f"{k} {v}" for k, v in m["versions"].items())
         + ".", "",
         f"Data set: rho = {RHO}, phi1 in [{RANGE[0]}, {RANGE[1]}] deg, n = {N} "
         "(Dudita, Sec. 2.4.1), unless stated. Timer: time.perf_counter, one "
         "warm-up, loops calibrated to >= 0.2 s, median/min/max per call over the "
         "repeats; iterations = calls timed. Kinsym and the scipy baseline run in "
         "the same process.", "",
         "| case | median | min | max | iterations | notes |",
         "|---|---|---|---|---|---|",
         _row("(a) fast path synthesize(digits=None)", c["a_full"],
              "includes structural error of every point"),
         _row("(a) core (octic, roots, x, Newton, kind, links)", c["a_core"],
              "no structural error, no result objects"),
         _row("(b) synthesize(digits=50)", c["b"], "mpmath polishing"),
         _row("(c) scipy multistart BFGS x64", c["c"],
              f"{len(c['c']['minima'])} design minima + origin; global found: "
              f"{c['c']['found_global_minimum']}"),
         _row("(d0) certify_octic (flint, exact)", c["d0"], "exact octic + isolation"),
         ]
    for mode, r in c["d"]["modes"].items():
        secs = r.get("seconds")
        note = r.get("status", "?")
        if "solutions" in r:
            note += (f"; {r['solutions']} solution(s), "
                     f"{r.get('nontrivial_real')} non-trivial real")
        if "note" in r:
            note += f"; {r['note']}"
        if "error" in r:
            note += f"; {r['error']}"
        L.append(f"| (d) sympy {mode} | {fmt_time(secs)} | - | - | 1 | {note} "
                 "(one call, fresh process) |")
    for r in c["e"]["runs"]:
        if "median_s" in r:
            L.append(f"| (e) batch {r['cases']:,} cases, workers={r['workers']} | "
                     f"{fmt_time(r['median_s'])} | {fmt_time(r['min_s'])} | "
                     f"{fmt_time(r['max_s'])} | {r['repeats']} | "
                     f"{r['syntheses_per_s']:,.0f} syntheses/s; peak RSS "
                     f"{r['peak_rss_mib']:.0f} MiB (after warm-up "
                     f"{r['rss_after_warmup_mib']:.0f}); valid {r['valid']}, "
                     f"certified {r['certified']} |")
        else:
            L.append(f"| (e) batch | - | - | - | - | {r.get('status')} |")
    tr = c["e"]["traced"]
    if "tracemalloc_peak_mib" in tr:
        L.append(f"| (e) batch, tracemalloc peak | - | - | - | 1 | "
                 f"{tr['tracemalloc_peak_mib']:.0f} MiB allocated by numpy/Python |")
    for n, v in c["f"]["by_n"].items():
        L.append(_row(f"(f) n = {int(n):,}, full", v["full"]))
        L.append(_row(f"(f) n = {int(n):,}, core", v["core"]))
    for key, field, label in (("cold", "derive_all_s", "derive_all() from scratch"),
                              ("cold", "octic_cse_s", "cse of r8..r0"),
                              ("cold", "lambdify_s", "lambdify kernels"),
                              ("cold", "derivation_plus_kernels_s",
                               "derivation + kernels"),
                              ("fresh", "import_s", "import kinsym.fourbar (warm)"),
                              ("fresh", "import_plus_first_s",
                               "import + first synthesis (warm)")):
        runs = c["g"][key]
        vals = [r[field] for r in runs if field in r]
        if vals:
            L.append(f"| (g) {label} | {fmt_time(_med(runs, field))} | "
                     f"{fmt_time(min(vals))} | {fmt_time(max(vals))} | {len(vals)} | "
                     "fresh process |")
        else:
            L.append(f"| (g) {label} | - | - | - | - | "
                     f"{runs[0].get('status') if runs else '?'} |")
    h = c["h"]
    for t in ("reproduce", "test"):
        if t in h:
            when = (f", recorded by the Makefile at {h[t]['finished']}"
                    if h[t].get("recorded") else "")
            L.append(f"| (h) make {t} | {fmt_time(h[t]['wall_s'])} | - | - | 1 | "
                     f"exit {h[t]['exit_code']}{when} |")
        else:
            L.append(f"| (h) make {t} | - | - | - | - | "
                     f"{h.get('status', 'not recorded yet')} |")
    L += ["", "## Targets", "", "| case | target | measured | verdict |",
          "|---|---|---|---|"]
    for case, target, meas, ok in verdicts:
        v = "not measured" if ok is None else ("met" if ok else "**missed**")
        L.append(f"| ({case}) | {target} | {meas} | {v} |")
    cc = c["c"]
    L += ["", "## (c) multistart details", "",
          f"{cc['starts']} scrambled-Sobol starts (seed 0) in |x|, |y| <= 5, BFGS "
          "(gtol 1e-12) with the gradient kernel. Distinct end points: "
          f"{cc['distinct_end_points']}; {cc['starts_ending_at_origin']} starts "
          "end at the trivial minimum x = y = 0 (z = 0, no linkage). Design "
          "minima found: " + "; ".join(f"({p['x']:.6f}, {p['y']:.6f}) z = "
                                       f"{p['z']:.4e} from {p['starts']} starts"
                                       for p in cc["minima"])
          + f". kinsym finds {cc['kinsym_minima']} minima (and every critical "
          "point); multistart never reports saddles.", "",
          "## Where the fast path spends its time (profile)", "",
          "| piece | median |", "|---|---|"]
    for name, s in bd["pieces_s"].items():
        L.append(f"| {name} | {fmt_time(s)} |")
    L += ["", f"Critical points: {bd['critical_points']}.", "",
          "cProfile of synthesize(digits=None), top own time per synthesis:", "",
          "| function | calls/50 | own time per synthesis |", "|---|---|---|"]
    for p in bd["profile_top_tottime"]:
        L.append(f"| `{p['function']}` | {p['calls']} | "
                 f"{fmt_time(p['tottime_per_synthesis_s'])} |")
    L += ["", "cProfile of synthesize(digits=50), top cumulative time per synthesis:",
          "", "| function | calls/3 | cumulative per synthesis |", "|---|---|---|"]
    for p in bd["profile_b_cumtime"]:
        L.append(f"| `{p['function']}` | {p['calls']} | "
                 f"{fmt_time(p['cumtime_per_synthesis_s'])} |")
    L += ["", "## Gaps and causes", ""] + gaps(rep, verdicts)
    return "\n".join(L) + "\n"


def gaps(rep: dict, verdicts) -> list[str]:
    """The cause of every missed target, from the numbers of this run."""
    c, bd = rep["cases"], rep["breakdown"]
    pcs = bd["pieces_s"]
    missed = {v[0] for v in verdicts if v[3] is False}
    out = []
    if "a" in missed:
        out += [
            f"- (a) {fmt_time(c['a_full']['median_s'])} for the full fast path "
            f"({fmt_time(c['a_core']['median_s'])} for the core, which skips the "
            "exact root-count certificate) vs 150 us. Every synthesize proves its "
            f"real-root count exactly ({fmt_time(c['d0']['median_s'])}, case d0): "
            "float64 alone lost a cluster of real roots for small rho. The rest "
            "is vectorized over the critical points, so what is left is "
            "per-call overhead of ~15 small numpy/lambdify calls: octic kernel "
            f"{fmt_time(pcs[OCTIC_PY])}, real-root decision "
            f"{fmt_time(pcs['real_roots_float (companion eigvals + doubt logic)'])}, "
            "back-substitution "
            f"{fmt_time(pcs['x_candidates, all roots (3x3 companions)'])}, Newton "
            f"{fmt_time(pcs['newton, all points (vectorized)'])}, structural error "
            f"{fmt_time(pcs['structural error, all points (N_EVAL grid)'])} "
            "(1001-point exact loop closure for every critical point, part of "
            "every result). Reaching 150 us would need a compiled kernel or "
            "dropping checks (doubt logic, residual test), which the design "
            "forbids. Against (c) kinsym is "
            f"{c['c']['median_s'] / c['a_full']['median_s']:.0f}x faster and finds "
            "every critical point, saddles included.",
        ]
    if "b" in missed:
        out.append(f"- (b) {fmt_time(c['b']['median_s'])}: the float fast path "
                   "runs first, then the data, moments and octic at 60 digits, "
                   "Newton on the octic from the float roots and on (11) for every "
                   "point; see the cumulative profile above.")
    if "d0" in missed:
        out.append(f"- (d0) {fmt_time(c['d0']['median_s'])}: exact octic from the "
                   "rational moments plus flint isolation.")
    if "e" in missed:
        out.append("- (e) the per-case structural error on structural.N_EVAL = 1001 "
                   "points (two kernels with 6 transcendental calls per point, plus "
                   "arctan2/arccos) is most of the batch time; the rest is 8x8 "
                   "np.linalg.eigvals (~13 us per case in LAPACK dgeev). The grid "
                   "is kept at 1001 so that the batch equals synthesize; a coarser "
                   "grid or an analytic assemblability test would change the "
                   "result's definition, so the gap is left standing.")
    if "g" in missed:
        cold = c["g"]["cold"]
        out.append("- (g) from scratch: derive_all "
                   f"{fmt_time(_med(cold, 'derive_all_s'))}, cse of the octic "
                   f"{fmt_time(_med(cold, 'octic_cse_s'))}, lambdify "
                   f"{fmt_time(_med(cold, 'lambdify_s'))}; warm: import "
                   f"{fmt_time(_med(c['g']['fresh'], 'import_s'))} + first synthesis "
                   f"{fmt_time(_med(c['g']['fresh'], 'first_synthesis_s'))} (cache "
                   "load by eval of srepr strings + lambdify of every kernel).")
    return out or ["- none: every measured target is met."]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--full", action="store_true",
                    help="also time make reproduce and make test (slow)")
    ap.add_argument("--quick", action="store_true",
                    help="fewer repeats and a 1e4 batch (development only)")
    ap.add_argument("--out", default=str(ROOT / "build"), help="output directory")
    args = ap.parse_args()
    t0 = time.perf_counter()
    rep = run_all(args)
    rep["bench_wall_s"] = time.perf_counter() - t0
    verdicts = judge(rep)
    rep["targets"] = [{"case": v[0], "target": v[1], "measured": v[2],
                       "met": v[3]} for v in verdicts]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "benchmarks.json").write_text(json.dumps(rep, indent=1, default=str))
    (out / "BENCHMARKS.md").write_text(markdown(rep, verdicts))
    print(f"wrote {out / 'BENCHMARKS.md'} and {out / 'benchmarks.json'} "
          f"in {rep['bench_wall_s']:.0f} s")


if __name__ == "__main__":
    main()
