"""Design charts in the reproduction report (issue 6, beyond the paper).

The paper reports no chart; the one check against it is the chart cell at
the paper's own problem (rho = 0.46, maximum inner angle 40 deg), which by
the chart convention is the range [-40, 31.1918] deg of Sec. 4.1 and must
give Table 1's best linkage (no. 3, the lowest e_rms).
"""

from __future__ import annotations

from functools import cache

import numpy as np

from kinsym.fourbar.paper import DUDITA, TABLE1
from kinsym.report.records import Comparison, Erratum

__all__ = ["TITLE", "assumptions", "comparisons", "errata", "figures",
           "paper_cell"]

TITLE = "Beyond the paper — design charts"
NOTE = ("chart cell rho = 0.46, max inner angle 40 deg (range [-40, hi], phi2(hi) "
        "= 40 deg, hi = 31.1914; n = 40) against Table 1, linkage 3; the data set "
        "is kinsym's (the paper's is not recoverable, see Sec. 2), so ~1 % "
        "differences are expected")


def assumptions() -> list[str]:
    return [
        "Chart range convention: for a maximum inner-wheel angle m, phi1 runs "
        "over [-m, hi] with phi2(hi) = m, i.e. cot(hi) = cot(m) + rho (eq. 3a and "
        "its mirror symmetry (phi1, phi2) -> (-phi2, -phi1)); n points uniform in "
        "phi1, ends included.",
        "Each cell's value is the lowest-z minimum that is acceptable (|a3| >= "
        "0.01 a1, x, y != 0) and assembles over the whole range; cells without "
        "one are masked with a reason, never shown as a value.",
    ]


@cache
def paper_cell():
    """The chart at the single cell of the paper's problem (cached)."""
    from kinsym.charts.chart import design_chart

    return design_chart([DUDITA["rho"]], [-DUDITA["phi1_deg"][0]], DUDITA["n"])


def comparisons() -> list[Comparison]:
    d = paper_cell()
    t = TABLE1[2]
    hi = float(d.hi_deg[0, 0])
    out = [Comparison("charts", "range end hi for max inner angle 40 deg",
                      "Sec. 4.1", DUDITA["phi1_deg"][1], hi, digits=4, unit="deg",
                      note="derived from cot(hi) = cot(40 deg) + 0.46; Sec. 4.1's "
                      "31.1918 is 0.0004 deg higher (unexplained, immaterial); "
                      "Sec. 2.4.1 prints 30.89 (erratum E8)")]
    if not d.valid[0, 0]:
        return out
    for q, key, digits, unit in (("beta_deg", "beta", 2, "deg"),
                                 ("a2", "a2", 4, "a1"), ("a3", "a3", 4, "a1")):
        out.append(Comparison("charts", f"optimum {key} at the paper's cell",
                              "Table 1, linkage 3", t[key],
                              float(getattr(d, q)[0, 0]), digits=digits, unit=unit,
                              note=NOTE))
    return out


def errata() -> list[Erratum]:
    return []  # the charts add no printed number to contradict


def figures() -> list:
    from kinsym.charts.chart import QUANTITIES, design_chart
    from kinsym.plotting.charts import plot_design_chart

    d = design_chart(np.linspace(0.3, 0.8, 26), np.linspace(30, 50, 21), 40)
    return [(f"charts_{q}", plot_design_chart(d, q)[0]) for q in QUANTITIES]
