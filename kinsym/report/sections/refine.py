"""Report section beyond the paper: structural optima, convergence, minimax.

The paper prints no numbers for these extensions, so ``comparisons()`` is
empty; the numbers are in ``tables()``. The one quantitative claim it
cites, ref. [15] (Hayes, Parsa & Angeles 1999: a large data set makes the
design-error optimum minimize the structural error), is checked there.
"""

from __future__ import annotations

from kinsym.fourbar.paper import DUDITA
from kinsym.refine.study import (
    dudita_convergence,
    dudita_minimax,
    dudita_refined,
    dudita_synthesis,
)
from kinsym.report.records import Comparison, Erratum, Figure, Table

__all__ = ["TITLE", "comparisons", "errata", "tables", "figures", "assumptions"]

TITLE = "Structural-error optima, convergence with n, minimax"


def comparisons() -> list[Comparison]:
    return []


def errata() -> list[Erratum]:
    return []


def tables() -> list[Table]:
    """kinsym-only results: quantity, value, unit, note."""
    res = dudita_synthesis()
    g = res.global_minimum_index
    cp = res.critical_points[g]
    opt = dudita_refined()[g]
    mm = dudita_minimax()
    conv = dudita_convergence()
    rows = [
        ("certified real roots of the octic (Dudita, n = 40)",
         res.certificate.n_real, "", "real-root count proven (python-flint)"),
        ("global z minimum: x, y", f"{cp.x:.6f}, {cp.y:.6f}", "", "eq. (8)"),
        ("rms structural optimum from it: x, y", f"{opt.x:.6f}, {opt.y:.6f}", "",
         "least squares on 1001 points"),
        ("rms structural error: design opt -> structural opt",
         f"{opt.rms_before_deg:.6f} -> {opt.rms_after_deg:.6f}", "deg", ""),
        ("max structural error: design opt -> structural opt",
         f"{opt.max_before_deg:.6f} -> {opt.max_after_deg:.6f}", "deg", ""),
        ("distance design vs structural optimum (x, y)", f"{opt.distance_xy:.3e}",
         "", f"dbeta = {opt.dbeta_deg:.4f} deg, da2 = {opt.da2:.4f} a1"),
        ("starts that reach the same structural optimum",
         sum(1 for o in dudita_refined() if o.converged
             and abs(o.x - opt.x) < 1e-6 and abs(o.y - opt.y) < 1e-6), "",
         "of the assemblable critical points"),
        ("minimax max error: rms opt -> minimax",
         f"{mm.max_before_deg:.6f} -> {mm.max_after_deg:.6f}", "deg",
         f"{mm.n_alternation} alternation points"),
        ("convergence: distance decreases monotonically from n =",
         conv.decreasing_from, "", "distance to the continuum structural optimum"),
        ("limit distance n -> inf (continuum design vs structural)",
         f"{conv.limit_distance_xy:.3e}", "",
         f"dbeta = {conv.limit_dbeta_deg:.4f} deg: nonzero"),
        ("continuum design optimum vs f_phi2-weighted structural optimum",
         f"{conv.weighted_vs_design_limit:.1e}", "",
         "z is a weighted structural error"),
        ("rms error at the n -> inf design optimum vs structural optimum",
         f"{conv.design_limit_rms_deg:.6f} vs {conv.structural_rms_deg:.6f}", "deg",
         "the difference is negligible in practice"),
    ]
    rows += [(f"distance at n = {r.n}", f"{r.distance_xy:.3e}", "",
              f"dbeta = {r.dbeta_deg:.4f} deg") for r in conv.rows]
    return [Table("Results (kinsym only: the paper prints no value)",
                  ("quantity", "value", "unit", "note"), rows, "lrll")]


def figures() -> list[Figure]:
    from kinsym.plotting.refine import plot_convergence, plot_refined_errors

    res = dudita_synthesis()
    g = res.global_minimum_index
    cp, opt, mm = res.critical_points[g], dudita_refined()[g], dudita_minimax()
    f1, _ = plot_convergence(dudita_convergence(), name=None)
    lines = (("design optimum (z)", cp.x, cp.y),
             ("rms structural optimum", opt.x, opt.y), ("minimax", mm.x, mm.y))
    f2, _ = plot_refined_errors(DUDITA["rho"], DUDITA["phi1_deg"], lines,
                                name=None)
    names = tuple(n for n, *_ in lines)
    return [
        Figure("refine_convergence", f1,
               "Distance in (x, y) between the design-error optimum at n points "
               "and the continuum rms structural optimum, against n (the claim of "
               "ref. [15]).", "", quantity="distance in (x, y)"),
        Figure("refine_errors", f2,
               "The structural error over the steering range of the "
               + ", the ".join(names) + " linkage (Dudita's data; the design "
               "optimum is the global minimum of z).", "", legend=names,
               quantity="structural error"),
    ]


def assumptions() -> list[str]:
    return [
        "structural error e = phi2_linkage - phi2_steering (3a), exact loop closure, "
        "assembly branch fixed by phi2 = 0 straight ahead",
        "rms and max of e over 1001 points uniform in phi1, ends included; the "
        "continuum structural optimum uses 200-node Gauss-Legendre quadrature",
        "ref. [15] checked as: distance in (x, y) between the global z minimum at n "
        "points and the continuum rms structural optimum started from it",
        "minimax: SLSQP epigraph form on the 1001-point grid; an alternation point "
        "is a local extremum with |e| >= (1 - 1e-3) max |e|",
        "design: the 'track' is the kingpin track b (a1 = b); other rules in "
        "kinsym.design.RULES",
    ]
