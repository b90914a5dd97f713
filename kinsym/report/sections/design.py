"""Designing for a vehicle (beyond the paper): ``kinsym design`` run for one
stated example vehicle, its key numbers and its one-page figure.

The paper designs for rho = b/a only; the design tool goes from wheelbase,
kingpin track and maximum inner-wheel angle to the focal six-bar in mm and
its drive. It prints no number the paper prints, so ``comparisons()`` is
empty; the numbers are in ``tables()``.
"""

from __future__ import annotations

from functools import cache

import numpy as np

from kinsym.report.records import Comparison, Erratum, Figure, Table

__all__ = ["TITLE", "VEHICLE", "assumptions", "comparisons", "errata", "figures",
           "tables", "example"]

TITLE = "Designing for a vehicle: kinsym design"
# The stated example: a mid-size car (m, m, deg).
VEHICLE = {"wheelbase": 2.6, "track": 1.2, "max_inner": 45.0}


@cache
def example():
    """The example vehicle's design (``kinsym.design.design_vehicle``)."""
    from kinsym.design import design_vehicle

    return design_vehicle(VEHICLE["wheelbase"], VEHICLE["track"],
                          VEHICLE["max_inner"])


def _vehicle() -> str:
    return (f"wheelbase {VEHICLE['wheelbase']:g} m, kingpin track "
            f"{VEHICLE['track']:g} m, maximum inner-wheel angle "
            f"{VEHICLE['max_inner']:g} deg")


def assumptions() -> list[str]:
    d = example()
    return [f"Example vehicle: {_vehicle()}; the same as `kinsym design "
            f"--wheelbase {VEHICLE['wheelbase']:g} --track {VEHICLE['track']:g} "
            f"--max-inner {VEHICLE['max_inner']:g}` (n = {d.n} data points, "
            f"lambda roots: {d.root_mode}).",
            "The design rules (kinsym.design.rules): " + "; ".join(
                d.to_dict()["rules"]) + "."]


def comparisons() -> list[Comparison]:
    return []  # the paper designs no vehicle


def errata() -> list[Erratum]:
    return []


def tables() -> list[Table]:
    d = example()
    out = d.to_dict()
    b, c = out["built"], d.choice
    lengths = Table("What gets built: the focal six-bar's links", ("link",
                    "length (mm)"), [(k, f"{v:.1f}") for k, v in
                                     b["link_lengths_mm"].items()], "lr",
                    note=f"{b['mechanism']}; frame: {b['frame']}.")
    angles = Table("Transmission-angle extremes over the steering range",
                   ("loop", "min (deg)", "max (deg)"),
                   [(k, f"{v['min_deg']:.1f}", f"{v['max_deg']:.1f}")
                    for k, v in b["transmission_angle_extremes_deg"].items()],
                   "lrr")
    tc = b["turning_circle"]
    err = np.abs(b["ackermann_curve"]["outer_error_deg"])
    lo, hi = d.phi1_deg
    rows = [
        ("rho = track / wheelbase (eq. 3b)", f"{d.rho:.4f}", ""),
        ("phi1 range (left wheel)", f"[{lo:.4f}, {hi:.4f}]", "deg"),
        ("recommended candidate", c.label, ""),
        ("lambda root built", d.root, ""),
        ("structural error of the recommended: rms, max",
         f"{c.rms_deg:.4f}, {c.max_deg:.4f}", "deg"),
        ("Ackermann error, outer wheel, built - ideal: max over both turns",
         f"{float(err.max()):.4f}", "deg"),
        ("turning-circle diameter at the outer kingpin",
         f"{tc['diameter_m']:.2f}", "m"),
        ("six-bar transmission quality Q_l, Q_r (eq. 30)",
         f"{c.sixbar_quality[0]:.3f}, {c.sixbar_quality[1]:.3f}", ""),
        ("six-bar balance (longest / shortest link)", f"{c.built_balance:.2f}", ""),
    ]
    if d.spherical is not None:
        rows += [("spherical drive: max error, transmission quality",
                  f"{d.spherical.max_error_deg:.4f}, {d.spherical.quality:.3f}",
                  "deg, -")]
    rows += [("warning", w, "") for w in b["warnings"]]
    key = Table(f"Key numbers ({_vehicle()})", ("quantity", "value", "unit"), rows,
                "lrl")
    return [key, lengths, angles]


def figures() -> list[Figure]:
    from kinsym.plotting.design import plot_design

    d = example()
    fig, _ = plot_design(d, name=None)
    # the legend keys, from the same records the figure draws
    turns = ("built, right turn", "built, left turn", "ideal (eq. 3a)")
    cands = tuple(k.label for k in d.candidates)
    rec = d.choice.label
    cap = (f"The design for {_vehicle()}: the theoretical four-bar (not built), "
           f"the focal six-bar that gets built ({d.root} lambda root), the "
           "Ackermann curve (" + "; ".join(turns) + ") and the steering error "
           "of every candidate (" + "; ".join(cands) + f"), '{rec}' recommended.")
    return [Figure("design_example", fig, cap, "", legend=turns + cands)]
