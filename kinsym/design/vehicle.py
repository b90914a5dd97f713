"""Vehicle-level design: from wheelbase, track and maximum inner-wheel angle to a
steering four-bar, its focal six-bar and its spherical drive.

Pipeline, in three stages (each step a kinsym call; the rules are stated in
:func:`rules`):

1. **four-bar** -- rho = track / wheelbase (eq. 3b; the track is the kingpin
   track b) and a1 = b (m); range lo = -delta, hi = phi1(phi2 = delta)
   (:mod:`.steering_range`). :func:`kinsym.fourbar.synthesize` gives every
   critical point of z (eq. 10a); the candidates are each assemblable minimum,
   its rms-structural optimum and the minimax refinement of that
   (:mod:`kinsym.refine`). This four-bar is the *theoretical equivalent*: its
   arms and coupler are metres long; the six-bar is what gets built.
2. **six-bar root** -- each candidate's focal six-bar (Sec. 3) with s = a1/2
   on one lambda root. Recommendation: least max structural error among
   candidates whose six-bar (ground included) has balance <= BALANCE_MAX; if
   none, the best balance.
3. **drive** -- the spherical drive (Sec. 4) from the recommended six-bar's
   gamma(phi1), k set for an overall 2:1 reduction.

``root="chain"`` (default) runs stages 2-3 for both lambda roots; a root that
cannot be completed is skipped with a note, and of the completed ones the
root whose drive has the smaller max error is kept. When neither root's drive
can be built the six-bar is still what gets built: it is returned without a
drive and ``drive_note`` (a warning) says why and what to change. A design
that cannot be completed raises :class:`DesignRefusal`, naming the stage, the
quantity and what to change; in chain mode only the four-bar stage (no
assemblable minimum of z: a masked cell of ``kinsym chart``) or a six-bar
that assembles on neither root can refuse.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import partial

import numpy as np

from kinsym.design.limits import LENGTH_RANGE_M, N_RANGE, RHO_RANGE, check_rho
from kinsym.design.metrics import VehicleDims
from kinsym.design.steering_range import MAX_INNER_RANGE, phi1_range_deg
from kinsym.design.target_fit import synthesize_target, target_structural_error
from kinsym.design.targets import DEFAULT_TARGET, Target
from kinsym.errors import (
    InputError,
    NumericalError,
    check_int,
    check_interval,
    collect,
)
from kinsym.focal import (
    FocalSixBar,
    FourBar,
    fourbar_from_lengths,
    gamma_from_phi1,
    io_check,
    quality,
)
from kinsym.focal import synthesize as focal_synthesize
from kinsym.fourbar import (
    FourBarSynthesis,
    fourbar_kernels,
    structural_error,
    synthesize,
)
from kinsym.refine import minimax, structural_optimum
from kinsym.spherical import SynthesisResult, Vehicle, curvature, io_pairs
from kinsym.spherical import optimize_offsets as spherical_offsets
from kinsym.spherical import synthesize as spherical_synthesize

__all__ = ["VehicleDesign", "Candidate", "DesignRefusal", "design_vehicle",
           "phi1_range_deg", "rules", "BALANCE_MAX", "REDUCTION", "RULES",
           "MAX_INNER_RANGE", "ROOTS", "STAGES", "DRIVE_ERROR_LIMIT_DEG",
           "N_RANGE", "RHO_RANGE", "LENGTH_RANGE_M", "check_rho",
           "check_vehicle"]

BALANCE_MAX = 5.0  # longest / shortest link of the built mechanism
REDUCTION = 2.0  # N of the N:1 drive (Sec. 1)
ROOTS = ("chain", "quality", "short", "long")
STAGES = ("four-bar", "six-bar root", "drive")
# A drive whose max error (in the six-bar's input gamma) exceeds this does not
# follow the six-bar at all; it is refused, not built.
DRIVE_ERROR_LIMIT_DEG = 45.0

_ROOT_RULE = {
    "chain": "both lambda roots are carried through the drive stage; a root "
    "that cannot be completed is skipped with a note; of the completed roots "
    "the one whose spherical drive has the smaller max error is built",
    "quality": "of the two lambda roots the one with the larger min(Q_l, Q_r) "
    "(eq. 30) is built for each candidate",
    "short": "the short-link lambda root (the larger lambda, the paper's) is built",
    "long": "the long-link lambda root (the smaller lambda) is built",
}


def rules(root: str = "chain") -> list[str]:
    """The design rules in words, for the given lambda-root mode."""
    return [
        "rho = track / wheelbase (eq. 3b); 'track' is the kingpin track b, and "
        "a1 = AD = b in metres",
        "range: lo = -max_inner, hi = phi1 where the inner wheel phi2 = max_inner "
        "(cot phi1 = cot phi2 + rho); left end by the symmetry (phi1, phi2) -> "
        "(-phi2, -phi1) of eq. (3a)",
        "data set: n points uniform in phi1, ends included (as Sec. 2.4.1)",
        "candidates: assemblable minima of z (the design error, eq. 10a), their "
        "rms structural optima and the minimax refinement of those",
        f"focal six-bar: s = a1/2; {_ROOT_RULE[root]}",
        f"recommended: least max structural error among candidates whose built "
        f"six-bar (ground AS, SD, AD included) has balance <= {BALANCE_MAX:g}; "
        "if none, the best balance",
        f"spherical drive: gamma(phi1) of the recommended six-bar; k = "
        f"(kappa_hi - kappa_lo) / ({REDUCTION:g} (gamma_hi - gamma_lo)) for an "
        f"overall {REDUCTION:g}:1 reduction; offsets theta0 = 50, gamma0 = -80, "
        "alpha1 = 45 deg (Table 2) unless optimize_offsets",
        "structural error evaluated on 1001 points uniform in phi1",
    ]


RULES = rules("chain")


class DesignRefusal(InputError):
    """A design that cannot be completed: the stage (one of STAGES), the
    quantity that fails and what to change (a flag or an input range)."""

    def __init__(self, stage: str, quantity: str, fix: str):
        self.stage, self.quantity, self.fix = stage, quantity, fix
        super().__init__(f"{stage} stage: {quantity}; to change: {fix}")


@dataclass
class Candidate:
    """One linkage considered for the vehicle (lengths m, angles deg)."""

    label: str
    x: float
    y: float
    beta_deg: float
    a1: float
    a2: float
    a3: float
    rms_deg: float
    max_deg: float
    fourbar_balance: float
    sixbar: FocalSixBar | None = None
    sixbar_quality: tuple[float, float] | None = None
    sixbar_note: str = ""

    @property
    def built_balance(self) -> float:
        return self.sixbar.balance() if self.sixbar is not None \
            else self.fourbar_balance

    def to_dict(self) -> dict:
        d = {k: getattr(self, k) for k in ("label", "x", "y", "beta_deg", "a1", "a2",
                                            "a3", "rms_deg", "max_deg",
                                            "fourbar_balance", "built_balance")}
        d["a4"] = self.a2
        if self.sixbar is not None:
            sb = self.sixbar
            d["sixbar"] = {"s": sb.s, "lambda": sb.lambda_, "lambdas": list(sb.lambdas),
                           **sb.lengths(), "balance": sb.balance(),
                           "Q_l": self.sixbar_quality[0], "Q_r": self.sixbar_quality[1]}
        else:
            d["sixbar"] = None
        d["sixbar_note"] = self.sixbar_note
        return d


@dataclass
class _Completion:
    """Stages 2-3 for one lambda-root mode."""

    root: str
    candidates: list[Candidate]
    recommended: int
    spherical: SynthesisResult | None
    k: float | None
    notes: list[str]


@dataclass
class VehicleDesign:
    """Everything :func:`design_vehicle` decided, with the numbers behind it."""

    wheelbase: float
    track: float
    max_inner_deg: float
    rho: float
    phi1_deg: tuple[float, float]
    n: int
    synthesis: FourBarSynthesis
    candidates: list[Candidate]
    recommended: int
    fourbar: FourBar
    spherical: SynthesisResult | None
    spherical_k: float | None
    io_deviation_deg: float
    alternative: dict | None = None  # the other lambda root and its drive
    notes: list[str] = field(default_factory=list)
    root_mode: str = "chain"
    root: str = "short"  # the lambda root built ("short" or "long")
    drive_note: str = ""  # why there is no spherical drive, when there is none
    optimize_offsets: bool = False  # the drive's offsets were searched
    mu_min_deg: float = 30.0  # buildability: least distance from dead centre
    target: Target = DEFAULT_TARGET  # the target curve the four-bar is fitted to
    dims: VehicleDims = field(default_factory=VehicleDims)

    @property
    def choice(self) -> Candidate:
        return self.candidates[self.recommended]

    @property
    def sixbar(self) -> FocalSixBar | None:
        return self.choice.sixbar

    def to_dict(self) -> dict:
        from kinsym.design.built import built_dict

        c = self.choice
        out = {
            "input": {"wheelbase_m": self.wheelbase, "track_m": self.track,
                      "max_inner_deg": self.max_inner_deg, "n": self.n,
                      "root": self.root_mode, "target": self.target.spec,
                      "vehicle_dims_m": self.dims.to_dict()},
            "target": self.target.to_dict(),
            "rho": self.rho, "a1_m": self.track,
            "phi1_range_deg": list(self.phi1_deg),
            "phi2_range_deg": [-self.phi1_deg[1], -self.phi1_deg[0]],
            "critical_points": len(self.synthesis.critical_points),
            "candidates": [k.to_dict() for k in self.candidates],
            "recommended_index": self.recommended,
            "recommended": c.to_dict(),
            "fourbar": {"a1": c.a1, "a2": c.a2, "a3": c.a3, "a4": c.a2,
                        "beta_deg": c.beta_deg, "crossed": c.a3 < 0,
                        "balance": c.fourbar_balance,
                        "role": "theoretical equivalent: the six-bar is built"},
            "sixbar": c.to_dict()["sixbar"],
            "lambda_root": self.root,
            "sixbar_vs_fourbar_io_deviation_deg": self.io_deviation_deg,
            "spherical": (None if self.spherical is None else
                          {**self.spherical.to_dict(), "k": self.spherical_k}),
            "other_root": self.alternative,
            "drive_note": self.drive_note,
            "rules": rules(self.root_mode),
            "notes": self.notes,
        }
        out.update(built_dict(self))
        from kinsym.design.buildability import buildability

        out["buildability"] = buildability(self, self.mu_min_deg).to_dict()
        out["buildable"] = out["buildability"]["buildable"]
        return out


def _in_unit(check, unit: str):
    """``check`` whose refusal says the unit the value is read in."""

    def checked(name, value, *args, **kwargs):
        try:
            return check(name, value, *args, **kwargs)
        except InputError as exc:
            raise InputError(f"{exc}, in {unit}") from None

    return checked


_length = _in_unit(partial(check_interval, closed=True), "metres")
_angle = _in_unit(check_interval, "degrees")


def check_vehicle(wheelbase: float, track: float, max_inner_deg: float,
                  n: int = 40) -> tuple[float, float, float, int]:
    """The vehicle inputs of :func:`design_vehicle`, checked (every problem in
    one InputError naming the parameter, its value, the range and the unit)."""
    return _check(wheelbase, track, max_inner_deg, n)


def _check(wheelbase, track, max_inner_deg, n):
    wb, tr, mi, n = collect([
        (_length, "wheelbase", wheelbase, *LENGTH_RANGE_M),
        (_length, "track", track, *LENGTH_RANGE_M),
        (_angle, "max_inner", max_inner_deg, *MAX_INNER_RANGE),
        (check_int, "n", n, *N_RANGE),
    ])
    check_rho(tr / wb, tr, wb)
    return wb, tr, mi, n


def _candidate(label, x, y, rho_v, rng, a1, target=None, wb=None
               ) -> Candidate | None:
    if target is None or target.is_paper:
        se = structural_error(x, y, rho_v, *rng)
    else:
        se = target_structural_error(x, y, target, wb, a1, *rng)
    if not se.assemblable:
        return None
    beta, a2, a3 = _fourbar_links(x, y, a1)
    L = (a1, a2, abs(a3))
    return Candidate(label, x, y, beta, a1, a2, a3, se.rms_deg, se.max_deg,
                     max(L) / min(L))


def _fourbar_links(x: float, y: float, a1: float) -> tuple[float, float, float]:
    _k2, beta, a2n, a3n = (float(v) for v in fourbar_kernels("numpy").links(x, y))
    return math.degrees(beta), a1 * a2n, a1 * a3n


def _fourbar_stage(rho_v, rng, n, tr, refine, target=DEFAULT_TARGET, wb=None):
    """Stage 1: the synthesis and the candidates (raises DesignRefusal)."""
    notes: list[str] = []
    if target.is_paper:
        res = synthesize(rho_v, rng, n, digits=None, a1=tr)
    else:
        res = synthesize_target(target, wb, tr, rng, n, tr)
        if refine:
            notes.append("the rms and minimax refinements are defined against "
                         "the steering condition (3a); for the target "
                         f"{target.spec} the candidates are the minima of z")
            refine = False
    cands: list[Candidate] = []
    for i, cp in enumerate(res.critical_points):
        if cp.kind != "minimum" or not cp.usable:
            continue
        c = _candidate(f"z minimum #{i}", cp.x, cp.y, rho_v, rng, tr, target, wb)
        if c is None:
            continue
        cands.append(c)
        if not refine:
            continue
        opt = structural_optimum(cp.x, cp.y, rho_v, rng, a1=tr, start_index=i)
        if not opt.converged:
            notes.append(f"rms refinement from #{i}: {opt.status}")
            continue
        c2 = _candidate(f"rms optimum from #{i}", opt.x, opt.y, rho_v, rng, tr)
        if c2 is None:
            continue
        cands.append(c2)
        mm = minimax(opt.x, opt.y, rho_v, rng, a1=tr)
        if mm.converged:
            c3 = _candidate(f"minimax from #{i}", mm.x, mm.y, rho_v, rng, tr)
            if c3 is not None:
                cands.append(c3)
    if not cands and not target.knots_deg and target.percent == (0.0,):
        raise DesignRefusal(
            "four-bar", "parallel steer is reached only by the parallelogram "
            "(x = 0 in eq. 8), which Sec. 2's usable linkages exclude, so no "
            "minimum of z is usable",
            "--target ackermann:X with X > 0 (e.g. ackermann:20)")
    if not cands:
        n_min = sum(cp.kind == "minimum" for cp in res.critical_points)
        raise DesignRefusal(
            "four-bar",
            f"none of the {n_min} minima of the design error z for rho = "
            f"{rho_v:.4g} assembles over phi1 in [{rng[0]:.4g}, {rng[1]:.4g}] deg "
            "(or its coupler |a3|/a1 < 0.01)",
            "a smaller --max-inner, or track/wheelbase (rho) inside the valid "
            "cells of 'kinsym chart'" + ("" if target.is_paper else
                                          ", or another --target"))
    return res, cands, notes


def _attach_sixbar(c: Candidate, rng, root: str = "quality") -> None:
    try:
        fb = fourbar_from_lengths(c.a2, c.a2, abs(c.a3), c.a1, beta_deg=c.beta_deg,
                                  crossed=c.a3 < 0)
    except InputError as exc:
        c.sixbar_note = f"no focal four-bar: {exc}"
        return
    best = None
    for r in (("short", "long") if root == "quality" else (root,)):
        try:
            sb = focal_synthesize(fb, c.a1 / 2, root=r)
            q = quality(sb, rng)
        except (InputError, NumericalError) as exc:
            c.sixbar_note += f"{r} root: {exc}; "
            continue
        if best is None or min(q) > min(best[1]):
            best = (sb, q, r)
    if best is not None:
        c.sixbar, c.sixbar_quality = best[0], best[1]
        why = " (larger min(Q_l, Q_r))" if root == "quality" else " (as asked)"
        c.sixbar_note += f"lambda root '{best[2]}'{why}"


def _complete(cands: list[Candidate], root: str, rho_v, tr, rng, spherical: bool,
              optimize: bool, chain: bool = False, prefer: tuple | None = None
              ) -> _Completion:
    """Stages 2-3 for one root mode on fresh copies of the candidates."""
    cands = [replace(c, sixbar=None, sixbar_quality=None, sixbar_note="")
             for c in cands]
    for c in cands:
        _attach_sixbar(c, rng, root)
    built = [i for i, c in enumerate(cands) if c.sixbar is not None]
    if not built:
        why = cands[0].sixbar_note.rstrip("; ")
        raise DesignRefusal(
            "six-bar root",
            f"no candidate's focal six-bar on the {root} lambda root assembles "
            f"over the steering range ({why})",
            ("a smaller --max-inner" if chain else
             "--root chain (tries both roots), or a smaller --max-inner"))
    notes: list[str] = []
    ok = [i for i in built if cands[i].built_balance <= BALANCE_MAX]
    if prefer is not None:
        from kinsym.design.buildability import sixbar_passes

        dims, mu_min = prefer
        good = [i for i in built if sixbar_passes(cands[i].sixbar, rho_v, rng,
                                                  dims, mu_min)]
        good = [i for i in good if i in ok] or good
        if good and not set(good) & set(ok[:1] if not ok else [min(
                ok, key=lambda i: cands[i].max_deg)]):
            notes.append(f"{root} lambda root: the least-error six-bar is not "
                         "buildable; the least-error buildable one is recommended")
        ok = good or ok
    if ok:
        rec = min(ok, key=lambda i: cands[i].max_deg)
    else:
        rec = min(built, key=lambda i: cands[i].built_balance)
        notes.append(f"no six-bar has balance <= {BALANCE_MAX:g}; the best "
                     "balance is recommended")
    sph = k = None
    if spherical:
        try:
            sph, k, why = _spherical(cands[rec].sixbar, rho_v, tr, rng, optimize)
            if why:
                notes.append(f"{root} lambda root: {why}")
        except NumericalError as exc:
            raise DesignRefusal(
                "drive",
                f"the spherical drive of the {root} lambda root's six-bar "
                f"cannot be built: {exc}", _drive_fix(chain, optimize)) from None
        if sph.max_error_deg > DRIVE_ERROR_LIMIT_DEG:
            raise DesignRefusal(
                "drive",
                f"the spherical drive of the {root} lambda root's six-bar has a "
                f"max error of {sph.max_error_deg:.1f} deg > "
                f"{DRIVE_ERROR_LIMIT_DEG:g} deg (it does not follow the six-bar)",
                _drive_fix(chain, optimize))
    return _Completion(root, cands, rec, sph, k, notes)


def one_of(options: list[str]) -> str:
    """Options as a phrase: "a", "a or b", "a, b or c"."""
    return options[0] if len(options) == 1 else \
        ", ".join(options[:-1]) + " or " + options[-1]


def _drive_fix(chain: bool, optimize: bool) -> str:
    """What to change when a drive fails, never a flag already in use."""
    opts = [] if chain else ["--root chain (tries both roots)"]
    if not optimize:
        opts.append("--optimize-offsets")
    return one_of([*opts, "a smaller --max-inner"])


def _built_root(comp: _Completion) -> str:
    sb = comp.candidates[comp.recommended].sixbar
    return "short" if sb.lambdas.index(sb.lambda_) == 0 else "long"


def design_vehicle(wheelbase: float, track: float, max_inner_deg: float, *,
                   n: int = 40, refine: bool = True, spherical: bool = True,
                   optimize_offsets: bool = False, root: str = "chain",
                   progress=None, target: Target | None = None,
                   dims: VehicleDims | None = None, mu_min_deg: float = 30.0,
                   prefer_buildable: bool = False) -> VehicleDesign:
    """Design the steering linkage of a vehicle (see the module docstring).

    Parameters
    ----------
    wheelbase : a (m), in [1e-3, 1e3].
    track : kingpin track b (m), in [1e-3, 1e3] and b / a <= 10.
    max_inner_deg : maximum inner-wheel angle (deg), in (0, 89).
    n : data points for the design error (5..100000).
    refine : add the rms-structural and minimax refinements as candidates.
    spherical : synthesize the spherical drive (Sec. 4).
    optimize_offsets : search the drive's offsets (Table 3) instead of Table 2's.
    root : six-bar lambda root: "chain" (default: both roots are carried
        through to the spherical drive and the one with the smaller drive max
        error wins; a root that cannot be completed is skipped with a note),
        "quality" (larger min(Q_l, Q_r)), "short" (larger lambda, the
        paper's) or "long".
    progress : a :class:`kinsym.progress.Progress` (or None) told of
        each stage.
    target : the target curve (:mod:`kinsym.design.targets`); None: 100 %
        Ackermann, the steering condition (3a).
    dims : sizes for the engineer's metrics and the clearance checks
        (:class:`kinsym.design.metrics.VehicleDims`); None: the defaults.
    mu_min_deg : the least distance of a transmission angle from a dead
        centre for a buildable design (:mod:`kinsym.design.buildability`).
    prefer_buildable : recommend the least-error candidate among those whose
        six-bar passes the buildability rules (``kinsym design`` does);
        False: the balance rule alone, as without it.

    Raises
    ------
    InputError for bad input; DesignRefusal (an InputError) naming the stage,
    the quantity and the fix when no design can be completed.
    """
    wb, tr, mi, n = _check(wheelbase, track, max_inner_deg, n)
    if root not in ROOTS:
        raise InputError(f"root={root!r} is not allowed; allowed: "
                         + ", ".join(ROOTS))
    target = DEFAULT_TARGET if target is None else target
    dims = (VehicleDims() if dims is None else dims).checked()
    mu_min = _in_unit(partial(check_interval, closed=True), "degrees")(
        "mu_min", mu_min_deg, 0.0, 89.0)
    prefer = (dims, mu_min) if prefer_buildable else None
    step = progress.step if progress is not None else (lambda _label: None)
    rho_v = tr / wb
    if target.is_paper:
        rng = phi1_range_deg(rho_v, mi)
    else:
        target.check(mi, wb, tr)
        rng = target.phi1_range_deg(mi, wb, tr)
    step("four-bar: critical points and refinements")
    res, cands, notes = _fourbar_stage(rho_v, rng, n, tr, refine, target, wb)
    modes = ("short", "long") if root == "chain" and spherical else (
        ("quality",) if root == "chain" else (root,))
    done: list[_Completion] = []
    refusals: list[DesignRefusal] = []
    for r in modes:
        step(f"six-bar and drive: {r} root")
        try:
            done.append(_complete(cands, r, rho_v, tr, rng, spherical,
                                  optimize_offsets, chain=len(modes) > 1,
                                  prefer=prefer))
        except DesignRefusal as exc:
            if len(modes) == 1:
                raise
            refusals.append(exc)
            notes.append(f"{r} lambda root skipped: {exc}")
    drive_note = ""
    if not done and len(modes) > 1 and all(e.stage == "drive" for e in refusals):
        # chain mode: the six-bar is what gets built; without a drive that
        # follows it, build the six-bar alone and say so
        drive_note = ("drive stage: no lambda root's spherical drive can be "
                      "built: " + " | ".join(e.quantity for e in refusals)
                      + f"; to change: {refusals[0].fix}")
        notes.append("six-bar built without a drive (the quality rule picks "
                     "the lambda root)")
        step("six-bar: quality root")
        done.append(_complete(cands, "quality", rho_v, tr, rng, False,
                              optimize_offsets, chain=True, prefer=prefer))
        refusals = []
    if not done:
        first = refusals[0]
        raise DesignRefusal(first.stage, "no lambda root can be completed: "
                            + " | ".join(e.quantity for e in refusals), first.fix)
    if len(done) > 1:
        err = [c.spherical.max_error_deg for c in done]
        best, other = (done[0], done[1]) if err[0] <= err[1] else (done[1], done[0])
        notes.append(
            "six-bar root chosen for the whole chain: drive max error "
            f"{err[0]:.3f} deg with the short root vs {err[1]:.3f} deg with the "
            "long root (--root to override)")
    else:
        best, other = done[0], None
    notes += best.notes
    c = best.candidates[best.recommended]
    fb = fourbar_from_lengths(c.a2, c.a2, abs(c.a3), c.a1, beta_deg=c.beta_deg,
                              crossed=c.a3 < 0)
    dev = io_check(c.sixbar, rng).max_io_deviation_deg
    alt = None
    if other is not None:
        alt = _completion_summary(other, rng)
    elif spherical and root != "chain":
        alt = _other_root(c, rng, rho_v, tr)
    elif refusals:
        alt = {"error": str(refusals[0])}
    elif drive_note:
        alt = {"error": drive_note}
    if spherical and alt and "error" not in alt and root != "chain" and \
            alt["drive_max_error_deg"] < 0.5 * best.spherical.max_error_deg:
        notes.append(
            f"trade-off: the other lambda root ({alt['lambda']:.4f}) has a "
            f"lower six-bar quality (min Q {min(alt['Q_l'], alt['Q_r']):.3f}) "
            f"but its smaller gamma sweep gives a drive max error of "
            f"{alt['drive_max_error_deg']:.3f} deg instead of "
            f"{best.spherical.max_error_deg:.3f} deg (Table-2 offsets); choose it "
            "with --root chain")
    if not spherical:
        notes.append("spherical drive not synthesized (spherical=False)")
    return VehicleDesign(wheelbase=wb, track=tr, max_inner_deg=mi, rho=rho_v,
                         phi1_deg=rng, n=n, synthesis=res,
                         candidates=best.candidates, recommended=best.recommended,
                         fourbar=fb, spherical=best.spherical,
                         spherical_k=best.k, io_deviation_deg=float(dev),
                         alternative=alt, notes=notes, root_mode=root,
                         root=_built_root(best), drive_note=drive_note,
                         target=target, dims=dims,
                         optimize_offsets=optimize_offsets, mu_min_deg=mu_min)


def _completion_summary(comp: _Completion, rng) -> dict:
    """The other completed root, in the keys of :func:`_other_root`."""
    c = comp.candidates[comp.recommended]
    ob = c.sixbar
    g = np.degrees(gamma_from_phi1(ob, np.radians(np.array(rng))))
    sph = comp.spherical
    return {"root": _built_root(comp), "candidate": c.label,
            "lambda": ob.lambda_, **ob.lengths(), "balance": ob.balance(),
            "Q_l": c.sixbar_quality[0], "Q_r": c.sixbar_quality[1],
            "gamma_range_deg": sorted(map(float, g)), "drive_k": comp.k,
            "drive_max_error_deg": sph.max_error_deg,
            "drive_rms_error_deg": sph.rms_error_deg,
            "drive_quality": sph.quality}


def _other_root(c: Candidate, rng, rho_v, tr) -> dict | None:
    """The six-bar from the other lambda root and its drive (Table-2 offsets),
    so the trade-off between six-bar quality and drive error is visible."""
    sb = c.sixbar
    other = 1 - sb.lambdas.index(sb.lambda_)
    try:
        ob = focal_synthesize(sb.fourbar, sb.s, root=other)
        q = quality(ob, rng)
        drive, k, _why = _spherical(ob, rho_v, tr, rng, False)
    except (InputError, NumericalError) as exc:
        return {"lambda": sb.lambdas[other], "error": str(exc)}
    g = np.degrees(gamma_from_phi1(ob, np.radians(np.array(rng))))
    return {"lambda": ob.lambda_, **ob.lengths(), "balance": ob.balance(),
            "Q_l": q[0], "Q_r": q[1], "gamma_range_deg": sorted(map(float, g)),
            "drive_k": k, "drive_max_error_deg": drive.max_error_deg,
            "drive_rms_error_deg": drive.rms_error_deg,
            "drive_quality": drive.quality}


def _spherical(sb: FocalSixBar, rho_v, tr, rng, optimize):
    veh = Vehicle(rho=rho_v, b=tr)
    ends = np.radians(np.array(rng))
    g = np.asarray(gamma_from_phi1(sb, ends), dtype=float)
    kap = curvature(ends, veh)
    k = float((kap[1] - kap[0]) / (REDUCTION * abs(g[1] - g[0])))
    pairs = io_pairs(40, k, vehicle=veh, phi1_range_deg=rng,
                     gamma_of_phi1=lambda ph: gamma_from_phi1(sb, ph))
    if optimize:
        found = spherical_offsets(pairs, step_deg=60.0)
        if found:
            return found[0], k, ""
        # the search can find no local optimum over (theta0, gamma0); the
        # drive is then built on Table 2's offsets, and the design says so
        return spherical_synthesize(pairs=pairs), k, (
            "--optimize-offsets found no local optimum of the drive error over "
            "(theta0, gamma0) for this six-bar; the drive uses Table 2's "
            "offsets (theta0 = 50, gamma0 = -80, alpha1 = 45 deg)")
    return spherical_synthesize(pairs=pairs), k, ""

