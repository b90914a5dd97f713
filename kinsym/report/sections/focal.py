"""Sec. 3 side by side with the paper: comparisons, errata, figures."""

from __future__ import annotations

import math

import numpy as np

from kinsym.focal.general import equilateral_example
from kinsym.focal.position import io_check
from kinsym.focal.synthesis import paper_example
from kinsym.focal.transmission import quality_curve
from kinsym.fourbar.paper import DUDITA
from kinsym.paper.sec3 import q_max  # re-exported for notebook 04
from kinsym.paper.sec3_rows import (  # the side-by-side records shown here
    DEVIATION,
    SEC,
    TITLE,
    assumptions,
    comparisons,
    errata,
)
from kinsym.report.records import Figure

__all__ = ["DEVIATION", "SEC", "TITLE", "assumptions", "comparisons", "errata",
           "figures", "q_max"]

def figures() -> list[Figure]:
    from kinsym.fourbar.paper import SEC3
    from kinsym.plotting import focal as F

    sb = paper_example()
    gf = equilateral_example(sb)
    curve = quality_curve(sb.fourbar, np.linspace(0.05, 0.95, 37))
    i = curve.argmax()
    best = f"max {curve.Q_l[i]:.4f} at s = {curve.s[i]:.3f} m"  # as the legend
    printed = f"paper {SEC3['Q']}"
    lo, hi = DUDITA["phi1_deg"]
    strip = (lo, -20, 0, 15, hi)  # phi1 (deg) of the strip's panels
    v1, v2 = math.degrees(gf.varphi1), math.degrees(gf.varphi2)
    return [
        Figure("focal_linkage", F.plot_focal_linkage(sb, name=None)[0],
               "Table 1's linkage 2 (four-bar ABCD) and its focal six-bar "
               f"equivalent APFSDQF with s = {sb.s:g} m, straight ahead.",
               "Figs. 7, 8"),
        Figure("focal_extremes", F.plot_focal_extremes(sb, name=None)[0],
               "The focal six-bar in the two extreme positions of SF that cover "
               "the steering range.", "Fig. 10"),
        Figure("focal_general", F.plot_general_focal(gf, name=None)[0],
               "The general focal six-bar of eqs. (21)-(29) with φ1′ = "
               f"{v1:.0f}°, φ2′ = {v2:.0f}°: S'F'F'' equilateral (E-F3).", "Fig. 9"),
        Figure("focal_strip", F.plot_focal_strip(sb, strip, name=None)[0],
               "The focal six-bar and its four-bar ABCD at "
               f"{len(strip)} steering angles φ1 = "
               + ", ".join(f"{a:g}" for a in strip) + " deg across the range "
               "(ground pivots A, S, D).", "",
               legend=("focal six-bar", "four-bar ABCD", "ground pivots A, S, D")),
        Figure("focal_quality", F.plot_quality_curve(curve, name=None)[0],
               "Transmission quality Q_l (left) and Q_r (right) of eq. (30) "
               f"against the pivot position s: {best} ({printed}).", "Fig. 11",
               legend=("(left)", "(right)", best, printed),
               quantity="transmission quality Q"),
        Figure("focal_io_deviation", F.plot_io_deviation(io_check(sb), name=None)[0],
               f"{DEVIATION}, the angle θ2 of the six-bar's DQ against the angle "
               "σ2 of the four-bar's DC, over the rotation γ of SF across the "
               "steering range: the focal six-bar reproduces the four-bar to "
               "floating-point round-off.", "", quantity=DEVIATION),
    ]
