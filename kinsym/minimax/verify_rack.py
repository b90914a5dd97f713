"""Re-prove a rack-and-pinion minimax certificate from its proof log alone.

The claim (:mod:`kinsym.minimax.rack_bounds` defines the error and what
qualifies): over the search box of the gauge unknowns (alpha_deg, lam, h),
every qualifying design that some scale puts inside the packaging box has a
maximum steering error of at least ``lower_deg``, and the logged design
qualifies, fits the packaging box and has a maximum of at most
``upper_deg``. Why each step holds:

* Coverage: every box carries its ``path`` in the bisection of the search
  box (one letter per split: ``0``/``a`` the lower/upper half in alpha,
  ``1``/``b`` in lam, ``2``/``c`` in h, the midpoint in binary64 as the
  search computed it); the box is rebuilt from the path and must equal the
  logged one, and the paths must be the leaves of one complete bisection
  tree (every split has both halves, no path is the prefix of another).
* Each box is excluded (packaging: no scale admits any of its designs;
  assembly or transmission at its witness angle) or its bound re-proves
  (:func:`kinsym.minimax.rack_bounds.box_lower_bound`).
* The design's cells cover [0, max] for both turns and bound |e| below U,
  with assembly and mu >= mu_min proven on every cell.
"""

from __future__ import annotations

import math
from typing import Any

from flint import arb

import kinsym.minimax.rack_bounds as RB
from kinsym.minimax.balls import (
    MAX_BOXES,
    MAX_CELLS,
    ProofFailure,
    Verified,
    _fail,
    _get,
    _num,
    _pair,
    to_rad,
)

__all__ = ["verify_rack_log"]

_AXES = {"0": (0, 0), "a": (0, 1), "1": (1, 0), "b": (1, 1), "2": (2, 0),
         "c": (2, 1)}


def _rebuild(root, path: str, i: int):
    box = [list(v) for v in root]
    for ch in path:
        if ch not in _AXES:
            _fail(f"box {i} path has {ch!r}; allowed: 0 1 2 a b c")
        ax, up = _AXES[ch]
        lo, hi = box[ax]
        mid = 0.5 * (lo + hi)
        box[ax] = [mid, hi] if up else [lo, mid]
    return box


def _complete(paths: list[str]) -> bool:
    """The paths are the leaves of one complete bisection tree."""
    leaves = set(paths)
    if len(leaves) != len(paths):
        return False
    if leaves == {""}:
        return True
    nodes: dict[str, str] = {}  # internal node -> its split axis
    for p in paths:
        if p == "":
            return False  # the root and other leaves
        for j in range(len(p)):
            pre, ch = p[:j], p[j]
            ax = _AXES[ch][0]
            if nodes.setdefault(pre, str(ax)) != str(ax):
                return False
            if pre in leaves:
                return False
    # every internal node has both halves (as a leaf or an internal node)
    for pre, ax in nodes.items():
        for ch in ("012"[int(ax)], "abc"[int(ax)]):
            kid = pre + ch
            if kid not in leaves and kid not in nodes:
                return False
    return True


def verify_rack_log(doc: dict[str, Any], version: int) -> Verified:
    """Re-prove a rack-and-pinion log (parsed JSON, format checked by
    :func:`kinsym.minimax.verify.verify_log`)."""
    if version < 2:
        _fail("a rack-and-pinion log needs format version 2")
    prob = _get(doc, "problem", "the log")
    ratio = _num(_get(prob, "ratio", "problem"), "ratio")
    if not 0 < ratio <= 10:
        _fail(f"ratio={ratio!r}; allowed: 0 < ratio <= 10")
    mx = _num(_get(prob, "max_inner_deg", "problem"), "max_inner_deg")
    if not 1 <= mx <= 80:
        _fail(f"max_inner_deg={mx!r}; allowed: 1..80 deg")
    mu = _num(_get(prob, "mu_min_deg", "problem"), "mu_min_deg")
    if not 0 <= mu <= 89:
        _fail(f"mu_min_deg={mu!r}; allowed: 0..89 deg")
    pkd = _get(prob, "packaging", "problem")
    pk = tuple(_pair(_get(pkd, n, "packaging"), f"packaging.{n}")
               for n in ("arm", "offset", "joint"))
    if not (pk[0][0] > 0 and pk[1][0] <= 0 <= pk[1][1]
            and 0 < pk[2][0] and pk[2][1] < 0.5):
        _fail(f"packaging={pkd!r:.80}; allowed: arm > 0, offset holding 0, "
              "0 < joint < 0.5")
    sb = _get(prob, "box", "problem")
    root = [_pair(_get(sb, n, "box"), f"box.{n}") for n in RB.UNKNOWNS]
    if not (-360 <= root[0][0] and root[0][1] <= 360 and root[1][0] > 0):
        _fail("box: allowed alpha_deg within [-360, 360], lam > 0")
    claim = _get(doc, "claim", "the log")
    L = _num(_get(claim, "lower_deg", "claim"), "claim.lower_deg")
    U = _num(_get(claim, "upper_deg", "claim"), "claim.upper_deg")
    if not 0 <= L <= U:
        _fail(f"claim [{L!r}, {U!r}]; allowed: 0 <= lower_deg <= upper_deg")
    k = RB.rack_arb_kernels()

    raw = _get(doc, "boxes", "the log")
    if not isinstance(raw, list) or not raw or len(raw) > MAX_BOXES:
        _fail(f"boxes: a list of 1..{MAX_BOXES} boxes expected")
    paths, n_ex, lowest = [], 0, math.inf
    parsed = []
    for i, bx in enumerate(raw):
        path = _get(bx, "path", f"box {i}")
        if not isinstance(path, str) or len(path) > 200:
            _fail(f"box {i} path: a string of at most 200 splits expected")
        want = _rebuild(root, path, i)
        got = [list(_pair(_get(bx, n, f"box {i}"), f"box {i} {n}"))
               for n in RB.UNKNOWNS]
        if got != want:
            raise ProofFailure(f"proof log: box {i} is not the box of its path "
                               f"{path!r}")
        ws = _get(bx, "witnesses", f"box {i}")
        if not isinstance(ws, list) or not 1 <= len(ws) <= 64:
            _fail(f"box {i} witnesses: a list of 1..64 [turn, deg] expected")
        wit = []
        for w in ws:
            if not (isinstance(w, list) and len(w) == 2 and w[0] in RB.TURNS):
                _fail(f"box {i} witness {w!r:.40}; allowed: [turn, deg]")
            d = _num(w[1], f"box {i} witness")
            if not 0 <= d <= mx:
                _fail(f"box {i} witness {d!r} deg outside [0, {mx!r}]")
            wit.append((w[0], d))
        paths.append(path)
        parsed.append((bx, tuple(tuple(v) for v in got), wit))
    if not _complete(paths):
        raise ProofFailure("proof log: the boxes are not the leaves of one "
                           "bisection of the search box")
    for i, (bx, box, wit) in enumerate(parsed):
        why = bx.get("excluded")
        if why is not None:
            if why == "packaging":
                ok = RB.packaging_excluded(box[1], box[2], *pk)
            elif why in ("assembly", "transmission"):
                ok = RB.excluded_at(k, why, wit[0][0], wit[0][1], box, ratio, mu)
            else:
                _fail(f"box {i} excluded={why!r:.30}; allowed: packaging, "
                      "assembly, transmission")
            if not ok:
                raise ProofFailure(f"proof log: box {i} is not excluded by {why}")
            n_ex += 1
            continue
        claimed = _num(_get(bx, "lower_deg", f"box {i}"), f"box {i} lower_deg")
        wts = _get(bx, "weights", f"box {i}")
        if not isinstance(wts, list) or len(wts) != len(wit):
            _fail(f"box {i} weights: one real per witness expected")
        wts = [_num(v, f"box {i} weight") for v in wts]
        if claimed > 0:
            lb = RB.box_lower_bound(k, wit, wts, box, ratio)
            if lb is None or not to_rad(arb(claimed)) <= lb:
                raise ProofFailure(f"proof log: box {i} does not re-prove its "
                                   f"lower bound {claimed!r} deg")
        elif claimed < 0:
            _fail(f"box {i} lower_deg={claimed!r}; allowed: >= 0")
        lowest = min(lowest, claimed)
    if not lowest >= L:
        raise ProofFailure(f"proof log: a box bound is below the claimed "
                           f"lower_deg={L!r}")

    inc = _get(doc, "design", "the log")
    des = tuple(_num(_get(inc, n, "design"), f"design.{n}") for n in RB.UNKNOWNS)
    if not all(lo <= v <= hi for v, (lo, hi) in zip(des, root, strict=True)):
        raise ProofFailure("proof log: the design is outside the search box")
    if not RB.packaging_included((des[1], des[1]), (des[2], des[2]), *pk):
        raise ProofFailure("proof log: the design is not proven to fit the "
                           "packaging box")
    n_cells = 0
    u_rad = to_rad(arb(U))
    for turn in RB.TURNS:
        cuts = _get(inc, f"cells_{turn}_deg", "design")
        if not isinstance(cuts, list) or not 2 <= len(cuts) <= MAX_CELLS + 1:
            _fail(f"design.cells_{turn}_deg: 2..{MAX_CELLS + 1} breakpoints "
                  "expected")
        cuts = [_num(c, f"design.cells_{turn}_deg") for c in cuts]
        if cuts[0] != 0 or cuts[-1] != mx or any(
                q <= p for p, q in zip(cuts, cuts[1:], strict=False)):
            raise ProofFailure(f"proof log: the {turn} turn's cells do not "
                               f"cover [0, {mx!r}] deg in increasing order")
        for p, q in zip(cuts, cuts[1:], strict=False):
            got = RB.cell_bound(k, turn, p, q, des, ratio, mu)
            if isinstance(got, str):
                raise ProofFailure(f"proof log: {turn} turn, inner in [{p!r}, "
                                   f"{q!r}] deg: the design's {got} is not proven")
            if not got[0] <= u_rad:
                raise ProofFailure(f"proof log: {turn} turn, inner in [{p!r}, "
                                   f"{q!r}] deg: the error is not proven below "
                                   f"upper_deg={U!r}")
        n_cells += len(cuts) - 1
    return Verified(lower_deg=L, upper_deg=U, n_boxes=len(parsed),
                    n_excluded=n_ex, n_cells=n_cells,
                    design=dict(zip(RB.UNKNOWNS, des, strict=True)),
                    box=dict(zip(RB.UNKNOWNS, (list(r) for r in root),
                                 strict=True)), mechanism="rack-and-pinion")
