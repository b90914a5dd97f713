"""Sec. 2 of the reproduction report: comparisons, errata, assumptions, figures."""

from __future__ import annotations

from kinsym.fourbar import paper
from kinsym.paper.sec2 import audit
from kinsym.paper.sec2_rows import (  # the side-by-side records shown here
    _D,
    ASSUME_ERMS,
    ASSUME_FH,
    NOTE_CORR,
    NOTE_SCALE,
    TITLE,
    analysis,
    assumptions,
    comparisons,
    data_note,
    errata,
)
from kinsym.report.records import Figure

__all__ = ["ASSUME_ERMS", "ASSUME_FH", "NOTE_CORR", "NOTE_SCALE", "TITLE",
           "analysis", "assumptions", "comparisons", "data_note", "errata",
           "figures"]

def figures() -> list[Figure]:
    from kinsym.plotting.fourbar import plot_design_error, plot_structural_errors

    a = audit()
    res, fh = a.res, a.fh
    # Table 1's linkages 1-3 (paper order, by y) are these critical points
    idx = [res.critical_points.index(c) for c in a.cps[:3]]
    keys = tuple(f"#{i}" for i in idx)
    f1, _ = plot_structural_errors(res, indices=idx)
    g = fh.global_minimum_index
    f2, _ = plot_structural_errors(fh, indices=[g])
    f3, _ = plot_design_error(res)
    pairs = ", ".join(f"linkage {k + 1} = {key}" for k, key in enumerate(keys))
    kinds = ", ".join(f"#{i} {c.kind}" for i, c in enumerate(res.critical_points))
    lo, hi = _D["phi1_deg"]
    fl, fhi = paper.FAHEY_HUSTON["phi1_deg"]
    return [
        Figure("fig04_error_curves", f1,
               "The structural error φ2(linkage) - φ2(steering condition) of Table "
               f"1's linkages 1-3, kinsym's critical points ({pairs}; kinsym's "
               f"roots of Dudita's data), over φ1 in [{lo:g}, {hi:g}] deg.",
               "Fig. 4", legend=keys, quantity="structural error"),
        Figure("fig06_fahey_huston", f2,
               f"The structural error of the global optimum #{g} for Fahey & "
               f"Huston's data (ρ = {paper.FAHEY_HUSTON['rho']:g}) over φ1 in "
               f"[{fl:g}, {fhi:g}] deg.", "Fig. 6", legend=(f"#{g}",),
               quantity="structural error"),
        Figure("fig02_design_error_landscape", f3,
               "The design error z of eq. (10a) over (x, y) with the "
               f"{len(res.critical_points)} real critical points of Dudita's "
               f"example ({kinds}): minima and saddles in one curved valley (E9).",
               quantity="y"),
    ]
