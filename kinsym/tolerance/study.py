"""What the built linkage does under its tolerances: a seeded Monte Carlo of
the maximum steering error beside the first-order (RSS, worst-case)
estimates from the derived sensitivities, the ranking of the dimensions, the
tie rod's adjustment sensitivity, the lock-angle band and the robust choice.

First order: e(delta, p0 + dp) ~ e0(delta) + J(delta) dp with J the derived
partials (:meth:`Mechanism.sensitivities`). At each left-wheel angle the
error's first-order sd is sqrt(sum J_i^2 sigma_i^2), the RSS band
sqrt(sum (J_i T_i)^2) and the worst case sum |J_i T_i| (ADCATS-style direct
linearisation). The sd compared with the Monte Carlo is the error's at the
angle where the first-order band is widest.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from kinsym.angles import wrap
from kinsym.errors import InputError, check_int, check_positive
from kinsym.tolerance.mechanisms import CHUNK, Mechanism
from kinsym.tolerance.models import ToleranceSpec, iso2768, parse_class

__all__ = ["ToleranceStudy", "monte_carlo", "spec_for", "adjustment",
           "robust_choice", "loosest_class", "sensitivity_table",
           "sensitivity_markdown", "N_GRID",
           "MAX_SAMPLES"]

N_GRID = 101  # left-wheel angles of the Monte Carlo, uniform, ends included
MAX_SAMPLES = 10**7
_QUANTILES = (50, 95, 99)


def spec_for(mech: Mechanism, tolerance: str, *, basis: str = "hardpoints",
             distribution: str = "uniform") -> ToleranceSpec:
    """An ISO 2768 class ('ISO2768-m') or a CSV/JSON file path, on the
    mechanism's dimensions (``basis`` 'hardpoints' or 'links')."""
    from pathlib import Path

    from kinsym.tolerance.models import read_tolerances

    if basis not in ("hardpoints", "links"):
        raise InputError(f"basis={basis!r} is not allowed; allowed: "
                         "'hardpoints' or 'links'")
    names = mech.names if basis == "hardpoints" else mech.link_names
    nominal = mech.nominal if basis == "hardpoints" else mech.links
    text = str(tolerance)
    if text.lower().replace(" ", "").startswith("iso2768") or not Path(text).exists():
        cls = parse_class(text)
        legs = None
        # an arm's angle: its shorter leg is the arm (the rack has no angle)
        if basis == "links" and mech.kind != "rack":
            legs = {n: min(nominal[names.index(a)], nominal[0])
                    for n, a in zip(names[-2:] if mech.kind == "sixbar" else
                                    names[3:5], _arms(mech), strict=True)}
        return iso2768(names, nominal, cls, legs_m=legs, distribution=distribution)
    return read_tolerances(text, names, distribution=distribution)


def _arms(mech: Mechanism) -> tuple[str, str]:
    return ("arm_L", "arm_R") if mech.kind == "trapezoid" else ("AP (m)", "DQ (n)")


@dataclass
class ToleranceStudy:
    """A Monte Carlo and its first-order companions (angles in deg).

    ``max_error`` (N,) max |e| over the range of each assembled sample;
    ``grid_deg`` the left-wheel angles; ``band`` per angle: MC mean, sd and
    the 0.5/99.5 percentiles, first-order sd, RSS and worst case; ``J`` (G, P)
    rad per unit; ``failed`` the samples that did not assemble (left out).
    """

    mech: Mechanism
    spec: ToleranceSpec
    toe_set: bool
    samples: int
    seed: int
    basis: str
    grid_deg: np.ndarray
    nominal_error_deg: np.ndarray
    max_error: np.ndarray
    first_order_max: np.ndarray
    band: dict[str, np.ndarray]
    J: np.ndarray
    lock: dict[str, dict[str, float]]
    failed: int
    notes: list[str] = field(default_factory=list)

    @property
    def mode(self) -> str:
        return "toe set at assembly" if self.toe_set else "as made"

    @property
    def widest(self) -> int:
        """Grid index where the first-order band is widest."""
        return int(np.argmax(self.band["first_order_sd"]))

    def percentiles(self, values=None) -> dict[str, float]:
        v = self.max_error if values is None else values
        out = {f"p{q}": float(np.percentile(v, q)) for q in _QUANTILES}
        out["max"] = float(np.max(v))
        return out

    def estimates(self) -> dict[str, float]:
        """First-order estimates of the max error beside the Monte Carlo's:
        RSS max_delta(|e0| + RSS), worst case max_delta(|e0| + WC), and the
        p99 of the linearised model on the same samples."""
        e0 = np.abs(self.nominal_error_deg)
        return {"rss_max_deg": float(np.max(e0 + self.band["rss"])),
                "worst_case_max_deg": float(np.max(e0 + self.band["worst_case"])),
                "first_order_p99_deg": float(np.percentile(self.first_order_max, 99)),
                "monte_carlo_p99_deg": self.percentiles()["p99"],
                "monte_carlo_max_deg": float(np.max(self.max_error))}

    def to_dict(self) -> dict:
        """The design tool's ``tolerance`` block."""
        i = self.widest
        est = self.estimates()
        fo, mc = float(self.band["first_order_sd"][i]), float(self.band["sd"][i])
        return {"class": self.spec.source, "mode": self.mode,
                "distribution": self.spec.distribution,
                "sigma_convention": "uniform on [-T, T] (sd T/sqrt(3))"
                if self.spec.distribution == "uniform" else "normal, T = 3 sigma",
                "samples": self.samples, "seed": self.seed,
                "failed_samples": self.failed,
                "max_error_deg": self.percentiles(),
                "nominal_max_error_deg": float(np.max(np.abs(self.nominal_error_deg))),
                "first_order_sd_deg": fo, "monte_carlo_sd_deg": mc,
                "sd_at_left_wheel_deg": float(self.grid_deg[i]),
                "sd_agreement_percent": 100.0 * abs(fo - mc) / mc if mc > 0 else 0.0,
                "rss_max_error_deg": est["rss_max_deg"],
                "worst_case_max_error_deg": est["worst_case_max_deg"],
                "first_order_p99_deg": est["first_order_p99_deg"],
                "lock_band_deg": self.lock,
                "sensitivities": sensitivity_table(self)[:10],
                "notes": self.notes}


def monte_carlo(mech: Mechanism, spec: ToleranceSpec, *, toe_set: bool = False,
                samples: int = 100_000, seed: int = 0, n_grid: int = N_GRID,
                basis: str = "hardpoints") -> ToleranceStudy:
    """Seeded Monte Carlo of the max steering error over the range.

    Each sample draws every dimension of ``spec`` (``basis`` 'hardpoints' or
    'links') independently, closes the loops at ``n_grid`` left-wheel angles
    (vectorised, blocks of CHUNK samples) and keeps max |e|; a sample that
    does not assemble somewhere is counted in ``failed`` and left out. With
    ``toe_set`` the adjustable tie rod is re-chosen per sample (both wheels
    at zero straight ahead). The same deviations feed the linearised model.
    """
    samples = check_int("samples", samples, 2, MAX_SAMPLES)
    n_grid = check_int("n_grid", n_grid, 3, 100_001)
    seed = check_int("seed", seed, 0, 2**63 - 1)
    nominal = np.array(mech.nominal if basis == "hardpoints" else mech.links)
    if spec.names != (mech.names if basis == "hardpoints" else mech.link_names):
        raise InputError(f"tolerance dimensions {spec.names} do not match the "
                         f"mechanism's {basis} basis")
    g = mech.grid(n_grid)
    J = mech.sensitivities(g, toe_set, basis)
    e0 = mech.error(np.array(mech.nominal)[None], g, toe_set)[0][0]
    rng = np.random.default_rng(seed)
    mx, lin = [], []
    s1 = np.zeros(g.size)
    s2 = np.zeros(g.size)
    keep, kept = [], 0
    ends = []
    failed = 0
    for start in range(0, samples, CHUNK):
        k = min(CHUNK, samples - start)
        dev = spec.sample(rng, k)
        rows = nominal + dev
        hp = rows if basis == "hardpoints" else mech.hardpoints_of_links(rows)
        dr, ok, solved = mech.solve(hp, g, toe_set)
        e = wrap(dr - mech.ideal(solved, g))
        failed += int(np.count_nonzero(~ok))
        e, dr = e[ok], dr[ok]
        mx.append(np.degrees(np.max(np.abs(e), axis=1)))
        lin.append(np.degrees(np.max(np.abs(e0 + dev[ok] @ J.T), axis=1)))
        s1 += e.sum(axis=0)
        s2 += (e * e).sum(axis=0)
        ends.append(np.degrees(dr[:, [0, -1]]))
        if kept < 10_000:  # the band's percentiles from the first 10,000
            keep.append(e[: 10_000 - kept].astype(np.float32))
            kept += keep[-1].shape[0]
    n_ok = samples - failed
    if n_ok < 2:
        raise InputError(f"only {n_ok} of {samples} samples assemble over the "
                         "range; allowed: tolerances the linkage can take")
    mean = s1 / n_ok
    sd = np.sqrt(np.maximum(s2 / n_ok - mean**2, 0.0) * n_ok / (n_ok - 1))
    sig = spec.sigma
    T = np.asarray(spec.tol)
    kept_e = np.concatenate(keep)
    band = {"mean": np.degrees(mean), "sd": np.degrees(sd),
            "p0.5": np.degrees(np.percentile(kept_e, 0.5, axis=0)),
            "p99.5": np.degrees(np.percentile(kept_e, 99.5, axis=0)),
            "first_order_sd": np.degrees(np.sqrt((J * J) @ (sig * sig))),
            "rss": np.degrees(np.sqrt((J * J) @ (T * T))),
            "worst_case": np.degrees(np.abs(J) @ T)}
    ends = np.concatenate(ends)
    dr0 = np.degrees(mech.solve(np.array(mech.nominal)[None], g[[0, -1]],
                                toe_set)[0][0])
    lock = {}
    for j, (side, wheel) in enumerate((("right turn", "inner"),
                                       ("left turn", "outer"))):
        v = ends[:, j]
        lock[side] = {"left_wheel_deg": float(np.degrees(g[[0, -1]][j])),
                      "right_wheel": wheel, "nominal_deg": float(dr0[j]),
                      "p0.5_deg": float(np.percentile(v, 0.5)),
                      "p99.5_deg": float(np.percentile(v, 99.5)),
                      "three_sd_deg": float(3 * np.std(v, ddof=1))}
    notes = []
    if failed:
        notes.append(f"{failed} of {samples} samples do not assemble over the "
                     "range and are left out")
    return ToleranceStudy(mech, spec, toe_set, samples, seed, basis,
                          np.degrees(g), np.degrees(e0), np.concatenate(mx),
                          np.concatenate(lin), band, J, lock, failed, notes)


def sensitivity_table(study: ToleranceStudy) -> list[dict]:
    """Dimensions ranked by their share of the first-order variance at the
    widest angle: partial (deg per mm, deg per deg for an angle), +-T and
    |J T| (deg), the largest |partial| over the range."""
    i = study.widest
    names = study.spec.names
    J = study.J
    sig = study.spec.sigma
    var = (J[i] ** 2) * sig**2
    tot = float(var.sum()) or 1.0
    rows = []
    for k, n in enumerate(names):
        ang = n.startswith("beta")
        unit = 1.0 if ang else 1e-3  # per deg (rad->deg both ways) or per mm
        per = math.degrees(J[i, k]) * unit if not ang else J[i, k]
        rows.append({"dimension": n,
                     "unit": "deg/deg" if ang else "deg/mm",
                     "partial": per,
                     "max_abs_partial": float(np.max(np.abs(J[:, k])))
                     * (1.0 if ang else math.degrees(1e-3)),
                     "tolerance": study.spec.tol[k] * (math.degrees(1) if ang
                                                       else 1000.0),
                     "contribution_deg": abs(math.degrees(J[i, k] * study.spec.tol[k])),
                     "variance_share_percent": 100.0 * float(var[k]) / tot})
    return sorted(rows, key=lambda r: -r["variance_share_percent"])


def sensitivity_markdown(study: ToleranceStudy | dict, rows: int = 10) -> list[str]:
    """Lines of a Markdown table of the first ``rows`` dimensions of
    :func:`sensitivity_table` (its ranking), for the design Markdown and the
    report: dimension, partial at the widest angle, the largest |partial|
    over the range, +-T, |J T| and the share of the first-order variance.
    ``study`` a :class:`ToleranceStudy`, or the design tool's ``tolerance``
    block (:meth:`ToleranceStudy.to_dict`, its ``sensitivities`` rows)."""
    from kinsym.errors import check_int
    from kinsym.fmt import fixed
    from kinsym.markdown_table import table

    rows = check_int("rows", rows, 1, 1000)
    if isinstance(study, ToleranceStudy):
        ranked, at = sensitivity_table(study), float(study.grid_deg[study.widest])
    elif isinstance(study, dict) and "sensitivities" in study:
        ranked, at = study["sensitivities"], float(study["sd_at_left_wheel_deg"])
    else:
        raise InputError(f"study={type(study).__name__} is not allowed; allowed: "
                         "a ToleranceStudy or its to_dict() block")
    body = [(r["dimension"], f"{fixed(r['partial'], 4)} {r['unit']}",
             fixed(r["max_abs_partial"], 4), fixed(r["tolerance"], 3)
             + (" deg" if r["unit"] == "deg/deg" else " mm"),
             fixed(r["contribution_deg"], 4), fixed(r["variance_share_percent"], 1))
            for r in ranked[:rows]]
    return table(("dimension", f"partial at {fixed(at, 1)} deg", "max abs partial",
                  "tolerance +-", "abs(J T) deg", "variance share %"), body, "lrrrrr")


def adjustment(mech: Mechanism, pitch_mm: float = 1.5, starts: int = 1
               ) -> dict[str, float]:
    """Toe change of the adjustable tie rod straight ahead: d delta_R / d L
    (deg per mm, derived) and per turn (pitch x starts mm per turn; a sleeve
    threaded left and right at its two ends has starts = 2)."""
    check_positive("pitch_mm", pitch_mm, upper=20.0)
    starts = check_int("starts", starts, 1, 2)
    J = mech.sensitivities(np.zeros(1), False)
    k = mech.names.index(mech.adjustable)
    per_mm = math.degrees(float(J[0, k])) * 1e-3
    return {"tie_rod": mech.adjustable, "deg_per_mm": per_mm,
            "deg_per_turn": per_mm * pitch_mm * starts,
            "pitch_mm": float(pitch_mm), "starts": starts}


def robust_choice(mechs: list[Mechanism], tolerance: str, *, toe_set: bool = False,
                  samples: int = 20_000, seed: int = 0) -> dict:
    """The mechanism of ``mechs`` whose Monte Carlo p99 max error is the
    smallest, beside each one's nominal max error and p99 (deg)."""
    if not mechs:
        raise InputError("mechs=[] is not allowed; allowed: at least one linkage")
    rows = []
    for m in mechs:
        st = monte_carlo(m, spec_for(m, tolerance), toe_set=toe_set,
                         samples=samples, seed=seed)
        rows.append({"label": m.label,
                     "nominal_max_deg": float(np.max(np.abs(st.nominal_error_deg))),
                     **{f"{k}_deg": v for k, v in st.percentiles().items()}})
    best = min(range(len(rows)), key=lambda i: rows[i]["p99_deg"])
    nominal = min(range(len(rows)), key=lambda i: rows[i]["nominal_max_deg"])
    return {"rows": rows, "robust": best, "nominal_optimum": nominal}


def loosest_class(mech: Mechanism, p99_deg: float, *, toe_set: bool = False,
                  samples: int = 20_000, seed: int = 0) -> dict:
    """The loosest ISO 2768 class (c, then m, then f) under which the Monte
    Carlo p99 max error of ``mech`` is at most ``p99_deg``; ``class`` None
    when even f does not meet it (a class the table cannot give, such as f
    beyond 2000 mm, counts as not met)."""
    check_positive("p99_deg", p99_deg, upper=90.0)
    tried = {}
    for cls in ("c", "m", "f"):
        try:
            spec = spec_for(mech, f"ISO2768-{cls}")
        except InputError as exc:
            tried[cls] = str(exc)
            continue
        p99 = monte_carlo(mech, spec, toe_set=toe_set, samples=samples,
                          seed=seed).percentiles()["p99"]
        tried[cls] = p99
        if p99 <= p99_deg:
            return {"class": f"ISO2768-{cls}", "p99_deg": p99, "tried": tried}
    return {"class": None, "p99_deg": None, "tried": tried}
