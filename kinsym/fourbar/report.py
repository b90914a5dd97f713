"""Sec. 2 of the reproduction report: comparisons, errata, assumptions."""

from __future__ import annotations

import math
from functools import cache

import numpy as np

from kinsym.fourbar import paper
from kinsym.report.records import Comparison, Erratum

__all__ = ["TITLE", "assumptions", "comparisons", "errata", "figures", "analysis"]

TITLE = "Sec. 2 — the steering four-bar"

NOTE_DATA = ("data set (assumption 1): the paper's own point set is not "
             "recoverable (its (12)-(13) fit rho = 0.4598 and trade range against "
             "n; notebook 03) — a few % in coefficients, <= 1.5 % in roots and links")
NOTE_CORR = ("from the paper's own printed (12)-(13), with the three misprints of "
             "E2 corrected, solved by kinsym's octic route")
NOTE_SCALE = ("the printed coefficients are ~95x a plain 40-point sum: a uniform "
              "scale that does not affect the roots; its origin is unexplained")


@cache
def analysis() -> dict:
    """Every kinsym number that Sec. 2.4 is compared against (cached)."""
    d = paper.DUDITA
    res = paper.dudita(digits=50)
    corr = paper.printed_coefficients(corrected=True)
    M_corr, resid_corr = paper.implied_moments(corr)
    M_print, resid_print = paper.implied_moments()
    pts_corr = paper.points_from_moments(M_corr)
    fh = paper.fahey_huston(digits=50)
    fh_lo, fh_hi = paper.FAHEY_HUSTON["max_err_range"]
    fh_max = [paper.max_error_over(c.x, c.y, 0.6, fh_lo, fh_hi)
              for c in fh.critical_points]
    cps = sorted(res.critical_points, key=lambda c: -c.y)  # paper orders by y
    erms = [paper.erms_definitions(c.x, c.y, d["rho"], *d["phi1_deg"], d["n"])
            if c.assemblable else None for c in cps]
    erms_paper_xy = [paper.erms_definitions(x, y, d["rho"], *d["phi1_deg"], d["n"])
                     for x, y in zip(paper.PRINTED_X[:3], paper.PRINTED_Y[:3],
                                     strict=True)]
    # kinsym's normality coefficients for its data set, keyed like PRINTED
    forms = paper.coefficient_forms()
    own = {k: sum(w * res.moments[paper.MOMENT_NAMES.index(m)]
                  for m, w in f.items()) for k, f in forms.items()}
    return {"res": res, "cps": cps, "M_corr": M_corr, "resid_corr": resid_corr,
            "M_print": M_print, "resid_print": resid_print, "pts_corr": pts_corr,
            "fh": fh, "fh_max": fh_max, "erms": erms, "erms_paper_xy": erms_paper_xy,
            "own_coeffs": own,
            "hi_for_rho": paper.range_end_for_rho(d["rho"]),
            "rho_for_3089": paper.rho_for_range_end(d["printed_hi_sec241"]),
            "printed_octic_roots": paper.printed_octic_real_roots(),
            "gram_print": paper.gram_eigenvalues(M_print),
            "gram_corr": paper.gram_eigenvalues(M_corr)}


def assumptions() -> list[str]:
    return [
        "Data set (Sec. 2.4.1): n = 40 points uniformly spaced in phi1 over "
        "[-40, 31.1918] deg, ends included, phi2 from the steering condition (3a), "
        "rho = 0.46. The upper end 31.1918 is Sec. 4.1's; Sec. 2.4.1's 30.89 is "
        "inconsistent with rho = 0.46 (erratum E8).",
        "f is kinsym's derived form -A x^2 + A y^2 + B x + C y + D x y (erratum E1).",
        "e_rms: the paper does not define it. kinsym reports the rms of the "
        "structural error (linkage phi2 from exact loop closure minus the steering "
        "condition's phi2) over 1001 uniform points in phi1, in degrees; notebook "
        "03 tabulates the alternatives — none reproduces 0.17 / 0.08 / 0.01.",
        "Fahey & Huston (Sec. 2.4.2): rho = 0.6, phi1 in [-61, 41] deg, n = 40 "
        "(the paper gives no n), same data convention.",
        "The printed octic is compared after scaling by the least-squares factor "
        "(it is only defined up to a constant).",
        "Link lengths with a1 = 1 m.",
    ]


def _fit_scale(ours, printed) -> float:
    o, p = np.asarray(ours, float), np.asarray(printed, float)
    return float(o @ p / (o @ o))


def comparisons() -> list[Comparison]:
    a = analysis()
    cps, rows = a["cps"], []
    S = "2.4.1"
    # (12)-(13): scale-free, every coefficient relative to p1 (x^3 in (12))
    own, p1_own = a["own_coeffs"], a["own_coeffs"][("p", 3, 0)]
    p1_print = paper.PRINTED[("p", 3, 0)]
    rows.append(Comparison(S, "p1 (x^3 coefficient of (12)), absolute", "eq. (12)",
                           p1_print, p1_own, digits=6, note=NOTE_SCALE))
    for key, val in paper.PRINTED.items():
        if key == ("p", 3, 0):
            continue
        label, kx, ky = key
        note = NOTE_DATA
        if key in paper.CORRECTIONS:
            note = "misprint, erratum E2; " + NOTE_DATA
        rows.append(Comparison(
            S, f"{label}: coefficient of x^{kx} y^{ky} / p1",
            "eq. (12)" if label == "p" else "eq. (13)", val / p1_print,
            own[key] / p1_own, digits=3, note=note))
    # the octic, scaled
    ours = np.array(a["res"].octic)
    s = _fit_scale(ours, paper.PRINTED_OCTIC)
    corr_oct = np.array(a["pts_corr"][0]["octic"])
    sc = _fit_scale(corr_oct, paper.PRINTED_OCTIC)
    for j, pv in enumerate(paper.PRINTED_OCTIC):
        rows.append(Comparison(S, f"octic r{8 - j} (scaled), kinsym data", "eq. (16)",
                               pv, s * ours[j], digits=4, note=NOTE_DATA))
        rows.append(Comparison(S, f"octic r{8 - j} (scaled), corrected printed "
                               "(12)-(13)", "eq. (16)", pv, sc * corr_oct[j], digits=4,
                               note=NOTE_CORR + "; the printed 4-decimal octic "
                               "itself has only 2 real roots (erratum E10)"))
    rows.append(Comparison(S, "number of real roots of the octic", "Sec. 2.4.1",
                           4, len(cps), digits=0))
    for i in range(4):
        c, pc = cps[i], a["pts_corr"][i]
        t = paper.TABLE1[i]
        for q, pv, kv, kc, dg in (
            ("y", paper.PRINTED_Y[i], c.y, pc["y"], 4),
            ("x", paper.PRINTED_X[i], c.x, pc["x"], 4),
            ("a2 = a4 (m)", t["a2"], c.a2, pc["a2"], 4),
            ("a3 (m)", t["a3"], c.a3, pc["a3"], 4),
            ("beta (deg)", t["beta"], c.beta_deg, pc["beta_deg"], 2 if i < 3 else 3),
        ):
            ref = "Sec. 2.4.1" if q in ("x", "y") else "Table 1"
            note_k = NOTE_DATA
            note_c = NOTE_CORR
            if q == "beta (deg)" and i == 3:
                note_k = note_c = ("erratum E6: the printed 23.767 contradicts the "
                                   "paper's own x4, y4 (atan(0.4992/1.166) = "
                                   "23.18 deg)")
            if q == "a3 (m)" and i == 3:
                note_k = note_c = ("a3 = a1(1 - 2x) is a small difference of "
                                   "nearly equal numbers: 4-digit x gives it to "
                                   "+-0.0002 only")
            rows.append(Comparison(S, f"linkage {i + 1}: {q}, kinsym data", ref, pv,
                                   kv, digits=dg, note=note_k))
            rows.append(Comparison(S, f"linkage {i + 1}: {q}, corrected printed "
                                   "(12)-(13)", ref, pv, kc, digits=dg, note=note_c))
        if t["erms"] is not None:
            rows.append(Comparison(
                S, f"linkage {i + 1}: e_rms (deg), kinsym's definition", "Table 1",
                t["erms"], c.structural_error_rms_deg, digits=2,
                note="e_rms is undefined in the paper; no candidate definition "
                "reproduces 0.17/0.08/0.01 (notebook 03): unexplained"))
    rows.append(Comparison(S, "upper end of phi1 range consistent with rho = 0.46",
                           "Sec. 2.4.1", paper.DUDITA["printed_hi_sec241"],
                           a["hi_for_rho"], digits=2, note="erratum E8"))
    rows.append(Comparison(S, "upper end of phi1 range consistent with rho = 0.46",
                           "Sec. 4.1", 31.1918, a["hi_for_rho"], digits=4,
                           note="31.1918 rounds phi2(-40 deg) = -31.19143 at "
                           "rho = 0.46; consistent to 4e-4 deg"))
    # Sec. 2.4.2
    fh = a["fh"]
    g = fh.global_minimum
    rows.append(Comparison("2.4.2", "number of real solutions", "Sec. 2.4.2", 4,
                           len(fh.critical_points), digits=0))
    rows.append(Comparison(
        "2.4.2", "max structural error of the global optimum over [-60, 0] deg "
        "(deg)", "Sec. 2.4.2", paper.FAHEY_HUSTON["paper_max_err"], a["fh_max"][g],
        digits=1, note="kinsym's global optimum (lowest z) is far more accurate "
        "than the paper states. Over [-60, 0] deg kinsym's critical points give "
        + ", ".join(f"{c.kind} {v:.3f}" if np.isfinite(v) else f"{c.kind} (not "
                    "assemblable)" for c, v in zip(fh.critical_points, a["fh_max"],
                                                   strict=True))
        + " deg; none is 0.7: unexplained (n is not given in the paper)"))
    rows.append(Comparison(
        "2.4.2", "Fahey & Huston's own max structural error (deg) vs kinsym's global "
        "optimum over [-60, 0] deg", "Sec. 2.4.2 (from [2])",
        paper.FAHEY_HUSTON["fh_max_err"], a["fh_max"][g], digits=2,
        note="a different linkage (Fahey & Huston's local optimum, whose "
        "dimensions the paper does not give); the comparison only confirms the "
        "paper's claim that the global optimum is much better"))
    return rows


def errata() -> list[Erratum]:
    a = analysis()
    audit = [c for c in paper.identity_audit() if not c.holds]
    x4, y4 = paper.PRINTED_X[3], paper.PRINTED_Y[3]
    sec = TITLE
    return [
        Erratum("E1", "eq. (9a)", "A x^2 - A y^2 + B x + C y + D x y",
                "-A x^2 + A y^2 + B x + C y + D x y",
                "Derived from (4)-(8) in sympy (kinsym.fourbar.derive_freudenstein."
                "f_coefficients, proved by simplification). On an actual linkage the "
                "derived f vanishes to 1e-15 in every configuration, the printed one "
                "to only ~1e-3 (notebook 01). The paper's own (12)-(13) satisfy the "
                "identities of the derived f (q1 = -M_AD = -(y^3 coeff. of p4), ...), "
                "so the printed (9a) is a typesetting error, not the form used.",
                sec),
        Erratum("E2", "eqs. (12)-(13), Sec. 2.4.1",
                "(12): +8.964945 x^2; (13): 81.60599 y x^2 and -104.691 x^2",
                "-8.964945; 86.60599; -104.692789",
                "The derived coefficient forms require coef(q, x^2 y) = coef(p, x y^2) "
                f"(printed 81.60599 vs 86.606) and coef(q, x^2) = coef(p, x y)/2 "
                f"(printed -104.691 vs -104.692789): {len(audit)} identities fail as "
                "printed, all hold after correction. As printed, the implied moment "
                "(Gram) matrix has eigenvalue "
                f"{a['gram_print'][0]:.3f} < 0, so no data set can produce it; with "
                "p2's constant negated it is positive definite (smallest eigenvalue "
                f"{a['gram_corr'][0]:.2e}). The corrected system reproduces Table 1 "
                "to 3-4 digits.", sec),
        Erratum("E3", "eq. (14), row 5", "0 0 q1 p2 p3 p4", "0 0 p1 p2 p3 p4",
                "Row 5 is (12) times 1; kinsym builds (14) and checks every row "
                "against x^k (12), x^k (13).", sec),
        Erratum("E4", "eq. (17)", "beta = arctan(y / x)", "beta = atan2(x, y)",
                "From (8), x / y = sin(beta) / cos(beta). Table 1's beta values "
                "(32.91, 51.86, 70.63) are atan(x/y) of the printed roots.", sec),
        Erratum("E5", "eq. (18)", "a3 = a1 - 2 a2 cos(beta)",
                "a3 = a1 - 2 a2 sin(beta) = a1 (1 - 2x)",
                "Eq. (6) (derived by kinsym from the straight-ahead loop closure) "
                "and Table 1: 1 - 2(2.4502) sin(51.86 deg) = -2.8543.", sec),
        Erratum("E6", "Table 1, linkage 4, beta", "23.767 deg",
                f"{math.degrees(math.atan2(x4, y4)):.2f} deg",
                f"atan(x4 / y4) with the paper's own x4 = {x4}, y4 = {y4}; the "
                "corrected printed system gives "
                f"{a['pts_corr'][3]['beta_deg']:.2f} deg.", sec),
        Erratum("E7", "Sec. 2.1, text after (8)",
                "y = 0: parallelogram; x = 0: structure with all joints aligned",
                "y = 0 (beta = 90 deg): joints aligned (structure); x = 0 "
                "(beta = 0): a3 = a1, parallelogram",
                "From (6) and (8): B = a1 (x, y), C = a1 (1 - x, y); x = 0 gives "
                "AB parallel to DC with a3 = a1.", sec),
        Erratum("E8", "Sec. 2.4.1, range", "phi1 from -40 to 30.89 deg",
                f"-40 to {a['hi_for_rho']:.4f} deg (phi2(-40) at rho = 0.46)",
                f"(3a): cot(phi2) = cot(phi1) - rho. 30.89 deg fits rho = "
                f"{a['rho_for_3089']:.4f}, not 0.46; Sec. 4.1 uses 31.1918.", sec),
        Erratum("E9", "Sec. 2.4.1, 'four possible linkages ... locally-minimum error'",
                "all four real roots are local minima",
                "; ".join(f"linkage {i + 1}: {c.kind}" for i, c in enumerate(a["cps"])),
                "Eigenvalues of the Hessian of z at each polished point, at 50 "
                "digits; for the corrected printed system: "
                + ", ".join(p["kind"] for p in a["pts_corr"]) + ". The "
                "minima sit in one curved valley of z with a saddle between them "
                "(notebook 02).", sec),
        Erratum("E10", "Sec. 2.4.1, printed octic",
                "the four-decimal octic, 'four real roots'",
                "the printed octic has only "
                f"{len(a['printed_octic_roots'])} real roots "
                f"({', '.join(f'{v:.3f}' for v in a['printed_octic_roots'])})",
                "Roots of the printed coefficients; four decimals of an "
                "ill-conditioned octic cannot carry its roots. Eq. (16) is also "
                "printed monic while r8 depends on the data (it is -0.0008 in the "
                "example).", sec),
        Erratum("E11", "Sec. 2.4.2, global optimum's maximum error",
                "0.7 deg over [-60, 0] deg",
                f"{a['fh_max'][a['fh'].global_minimum]:.3f} deg for the lowest-z "
                "minimum (n = 40)",
                "kinsym's structural error from exact loop closure; see the "
                "comparison table (n is not stated in the paper).", sec),
    ]


def figures() -> list:
    from kinsym.plotting.fourbar import plot_design_error, plot_structural_errors

    a = analysis()
    f1, _ = plot_structural_errors(a["res"])
    f2, _ = plot_structural_errors(a["fh"],
                                   indices=[a["fh"].global_minimum])
    f3, _ = plot_design_error(a["res"])
    return [("sec2_fig4_error_curves", f1), ("sec2_fig6_fahey_huston", f2),
            ("sec2_design_error_landscape", f3)]
