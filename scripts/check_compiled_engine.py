"""The compiled float64 engine against the numpy reference stages and the
50-digit route on seeded random problems: rho 0.05-5 (log-uniform), ranges
0.5-85 deg on each side (within acot(rho)), n 3-300. Every count, kind,
escalation decision and global minimum must agree, and every point (x, y) to
1e-9 relative: max(|dx|, |dy|) <= 1e-9 max(|x|, |y|).

    python scripts/check_compiled_engine.py                 # 2000, all vs 50 digits
    python scripts/check_compiled_engine.py --count 200 --digits-subset 50
"""

from __future__ import annotations

import argparse
import sys
import time
from contextlib import contextmanager

import numpy as np

from kinsym.fourbar import engine
from kinsym.fourbar import structural as S
from kinsym.fourbar.engine import core

SEED = 20261217
GROUP = 25  # cases per solve call (one n each)
REL = 1e-9


def problems(count: int, seed: int = SEED) -> list[tuple[np.ndarray, ...]]:
    """Groups (rho, lo, hi, n) of GROUP cases, ``count`` cases in all."""
    rng = np.random.default_rng(seed)
    out = []
    left = count
    while left > 0:
        c, n = min(GROUP, left), int(rng.integers(3, 301))
        rho = np.exp(rng.uniform(np.log(0.05), np.log(5.0), c))
        top = np.minimum(85.0, np.degrees(np.arctan2(1.0, rho)) - 0.01)
        lo = -rng.uniform(0.5, 85.0, c)
        hi = np.maximum(rng.uniform(0.0, 1.0, c) * top, np.minimum(0.5, top / 2))
        out.append((rho, lo, hi, n))
        left -= c
    return out


@contextmanager
def numpy_engine():
    """The numpy reference stages for the float64 engine (the compiled
    structural error stays, as both paths share it)."""
    keep = core.compiled
    core.compiled = lambda name="_cstructural": (None if name == "_cengine"
                                                 else S.compiled(name))
    try:
        yield
    finally:
        core.compiled = keep


def _close(xa, ya, xb, yb, rel: float = REL) -> bool:
    """Points (xa, ya) and (xb, yb) within ``rel`` relative to their size."""
    scale = np.maximum(np.maximum(np.abs(xa), np.abs(ya)),
                       np.maximum(np.abs(xb), np.abs(yb)))
    return bool(np.all(np.maximum(np.abs(xa - xb), np.abs(ya - yb)) <= rel * scale))


def _per_case(sol: engine.Solution, i: int):
    p = sol.points
    idx = np.flatnonzero(p.case == i)
    order = idx[np.lexsort((p.x[idx], p.y[idx]))]
    return order


def compare(a: engine.Solution, b: engine.Solution, *, escalation: bool = True,
            rel: float = REL) -> list[str]:
    """Where solutions a and b of the same cases differ: counts, kinds,
    escalation (``escalation``), the global minimum (each case's optimum),
    and points beyond ``rel``."""
    bad = []
    names = ["n_real", "failed"] + (["escalated", "route", "n_distinct"]
                                    if escalation else [])
    for name in names:
        va, vb = getattr(a, name), getattr(b, name)
        for i in np.flatnonzero(va != vb):
            bad.append(f"case {i}: {name} {va[i]} != {vb[i]}")
    for i in range(a.n_real.size):
        oa, ob = _per_case(a, i), _per_case(b, i)
        if oa.size != ob.size:
            bad.append(f"case {i}: {oa.size} != {ob.size} points")
            continue
        pa, pb = a.points, b.points
        if not np.array_equal(pa.kind[oa], pb.kind[ob]):
            bad.append(f"case {i}: kinds {pa.kind[oa]} != {pb.kind[ob]}")
        if not _close(pa.x[oa], pa.y[oa], pb.x[ob], pb.y[ob], rel):
            bad.append(f"case {i}: points differ beyond {rel:g}")
        ka, kb = a.structural.optimum[i], b.structural.optimum[i]
        if (ka < 0) != (kb < 0):
            bad.append(f"case {i}: a global minimum in one only")
        elif ka >= 0 and not _close(pa.x[ka], pa.y[ka], pb.x[kb], pb.y[kb], rel):
            bad.append(f"case {i}: global minima differ")
    return bad


def run(count: int, digits_subset: int | None, seed: int = SEED) -> int:
    groups = problems(count, seed)
    if S.compiled("_cengine") is None:
        print("the compiled engine is not built: python scripts/build_inplace.py",
              file=sys.stderr)
        return 2
    bad, t_c, t_n, t_d, n_d, esc = [], 0.0, 0.0, 0.0, 0, 0
    done = 0
    for g, (rho, lo, hi, n) in enumerate(groups):
        t = time.process_time()
        a = engine.solve(rho, lo, hi, n)
        t_c += time.process_time() - t
        with numpy_engine():
            t = time.process_time()
            b = engine.solve(rho, lo, hi, n)
            t_n += time.process_time() - t
        esc += int(np.count_nonzero(a.escalated))
        bad += [f"group {g} (n={n}) {m}" for m in compare(a, b)]
        if digits_subset is None or done < digits_subset:
            k = rho.size if digits_subset is None else min(rho.size,
                                                           digits_subset - done)
            t = time.process_time()
            h = engine.solve(rho[:k], lo[:k], hi[:k], n, digits=50)
            t_d += time.process_time() - t
            a_k = engine.solve(rho[:k], lo[:k], hi[:k], n)
            bad += [f"group {g} (n={n}) vs 50 digits: {m}"
                    for m in compare(a_k, h, escalation=False)]
            n_d += k
        done += rho.size
    print(f"{done} problems: compiled vs numpy stages, {n_d} also vs digits=50; "
          f"{esc} escalated by float64 (the same in both)")
    print(f"CPU: compiled {t_c:.2f} s, numpy {t_n:.2f} s, digits=50 {t_d:.2f} s")
    for m in bad[:30]:
        print("MISMATCH", m)
    print("all agree" if not bad else f"{len(bad)} mismatches")
    return 0 if not bad else 1


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=2000)
    parser.add_argument("--digits-subset", type=int, default=None,
                        help="compare only this many with digits=50 (default all)")
    parser.add_argument("--seed", type=int, default=SEED)
    args = parser.parse_args(argv)
    return run(args.count, args.digits_subset, args.seed)


if __name__ == "__main__":
    sys.exit(main())
