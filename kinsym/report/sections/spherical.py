"""Sec. 4 side by side: Tables 2 and 3, both transmission qualities, errata."""

from __future__ import annotations

import numpy as np

from kinsym.paper.sec4 import (  # paper_linkage: re-exported for notebook 05
    alternative_quality,
    audit,
    paper_linkage,
)
from kinsym.paper.sec4_rows import (  # the side-by-side records shown here
    ASSUME_PAIRS,
    ASSUME_QUALITY,
    PAPER_TABLE2,
    PAPER_TABLE3,
    SEC,
    TITLE,
    assumptions,
    comparisons,
    errata,
)
from kinsym.report.records import Figure

__all__ = ["ASSUME_PAIRS", "ASSUME_QUALITY", "PAPER_TABLE2", "PAPER_TABLE3", "SEC",
           "TITLE", "alternative_quality", "assumptions", "comparisons", "errata",
           "figures", "paper_linkage"]

def figures() -> list[Figure]:
    from kinsym.plotting.spherical import (
        plot_curvature,
        plot_error,
        plot_io,
        plot_linkage_3d,
    )
    from kinsym.plotting.style import fit_title

    a = audit()
    pairs, t2, t3 = a.pairs, a.t2, a.t3
    L = t2.linkage
    f12 = plot_curvature(name=None)[0]
    # phi1 is the left wheel's angle (the inner wheel only in a left turn)
    fit_title(f12.axes[0], r"left-wheel angle $\varphi_1$ against path curvature "
              r"$\kappa$")
    thetas = np.degrees(L.theta0) + np.array([-40.0, 0.0, 40.0])  # total input
    keys = tuple(f"ϑ = {t:.1f}°" for t in thetas)
    return [
        Figure("fig12_phi1_vs_kappa", f12,
               "The left-wheel angle φ1 against the curvature κ of the vehicle's "
               "path, eq. (32) as derived (E-S1), b = 1 m.", "Fig. 12",
               quantity="φ1"),
        Figure("fig14_gamma_vs_theta", plot_io(pairs, name=None)[0],
               "The input-output pairs: rotation γ of the six-bar's SF against "
               "the steering-wheel angle ϑ (eq. 33), close to 2:1.", "Fig. 14",
               quantity="γ"),
        Figure("fig15_error_table2", plot_error(t2, name=None)[0],
               "Structural error γ_des - γ_gen of kinsym's Table 2 linkage "
               f"(offsets ϑ0 = {np.degrees(L.theta0):g}°, γ0 = "
               f"{np.degrees(L.gamma0):g}°).", "Fig. 15", quantity="γ_des - γ_gen"),
        Figure("fig16_error_table3", plot_error(t3, name=None)[0],
               "Structural error γ_des - γ_gen of kinsym's Table 3 linkage (offsets "
               f"optimised: ϑ0 = {np.degrees(t3.linkage.theta0):.2f}°, γ0 = "
               f"{np.degrees(t3.linkage.gamma0):.2f}°), max "
               f"{t3.max_error_deg:.3g}° against Fig. 15's "
               f"{t2.max_error_deg:.3g}°.", "Fig. 16", quantity="γ_des - γ_gen"),
        Figure("spherical_3d", plot_linkage_3d(L, np.radians(thetas), name=None)[0],
               "The Table 2 drive on the unit sphere: the ground link T-W and "
               "three configurations, " + ", ".join(keys) + " (the input offset "
               f"ϑ0 = {np.degrees(L.theta0):.1f}° and ±40° about it); cf. the "
               "sketch of Fig. 13.", "Fig. 13",
               legend=("ground link T-W", *keys)),
    ]
