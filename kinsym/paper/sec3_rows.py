"""Sec. 3 beside the print: the comparisons, errata and assumptions that the
report lays out and notebook 04 prints."""

from __future__ import annotations

import math

from kinsym.focal.general import equilateral_example, general_io_check
from kinsym.focal.position import io_check
from kinsym.focal.synthesis import STEERING_RANGE_DEG, paper_example, synthesize
from kinsym.focal.transmission import general_quality, quality
from kinsym.fourbar.paper import SEC3 as P
from kinsym.fourbar.paper import TABLE1
from kinsym.paper.records import Comparison, Erratum
from kinsym.paper.sec3 import q_max  # re-exported for notebook 04

__all__ = ["TITLE", "assumptions", "comparisons", "errata", "q_max"]

TITLE = "Replacement of the Four-Bar Linkage with Its Focal Six-Bar Equivalent"
SEC = "3"


def assumptions() -> list[str]:
    lo, hi = STEERING_RANGE_DEG
    T = TABLE1[1]
    return [
        f"The four-bar is Table 1's linkage 2 as printed (a = b = {T['a2']}, c = "
        f"{-T['a3']}, d = 1 m, crossed; beta from eq. (6)); the six-bar works on "
        "the assembly branches through straight ahead.",
        f"Steering range phi1 in [{lo:g}, {hi:g}] deg (Sec. 4.1); the transmission "
        "quality of eq. (30) is the mean of sin^2 of the transmission angle over "
        "the range of SF that covers it (E-F4).",
    ]


def comparisons() -> list[Comparison]:
    sb = paper_example()
    gf = equilateral_example(sb)
    Ql, Qr = quality(sb)
    s_star, q_star = q_max()
    C = [
        Comparison(SEC, "lambda (chosen root)", "Sec. 3.1", P["lambda"], sb.lambda_, 4,
                   note=f"other root {sb.lambdas[1]:.4f}"),
        Comparison(SEC, "m", "Sec. 3.1", P["m"], sb.m, 4, "m"),
        Comparison(SEC, "n", "Sec. 3.1", P["n"], sb.n, 4, "m"),
        Comparison(SEC, "p", "Sec. 3.1", P["p"], sb.p, 4, "m"),
        Comparison(SEC, "q", "Sec. 3.1", P["q"], sb.q, 4, "m"),
        Comparison(SEC, "r", "Sec. 3.1", P["r"], sb.r, 4, "m"),
        Comparison(SEC, "Q_l at s = 0.5", "Sec. 3.3, Fig. 11", P["Q"], Ql, 2),
        Comparison(SEC, "Q_r at s = 0.5", "Sec. 3.3, Fig. 11", P["Q"], Qr, 2),
        Comparison(SEC, "max over s of Q_l", "Sec. 3.3, Fig. 11", P["Q"], q_star, 2),
        Comparison(SEC, "s at max Q", "Sec. 3.3", P["s"], s_star, 1, "m",
                   note="steering range is asymmetric, so s* is not exactly d/2"),
        Comparison(SEC, "Q_l of general form (= base)", "Sec. 3.3", P["Q"],
                   general_quality(gf)[0], 2),
        Comparison(SEC, "varphi1 of equilateral general form", "Sec. 3.2",
                   P["varphi"], math.degrees(gf.varphi1), 0, "deg"),
        Comparison(SEC, "|varphi2| of equilateral general form", "Sec. 3.2",
                   P["varphi"], abs(math.degrees(gf.varphi2)), 0, "deg",
                   note="varphi2 = -30 deg counter-clockwise (E-F3)"),
        Comparison(SEC, "six-bar vs four-bar IO deviation", "Sec. 3.1 claim", 0.0,
                   io_check(sb).max_io_deviation_deg, 10, "deg"),
        Comparison(SEC, "general vs four-bar IO deviation", "Sec. 3.2 claim", 0.0,
                   general_io_check(gf), 10, "deg"),
    ]
    return C


def errata() -> list[Erratum]:
    sb = paper_example()
    gf = equilateral_example(sb)
    other = synthesize(sb.fourbar, sb.s, root="long")
    return [
        Erratum("E-F1", "eq. (23) and Sec. 3.2 text",
                "BQFS ~ BQ'F''S'; linkage AP'F'F''Q'BS'",
                "DQFS ~ DQ'F''S'; linkage AP'F'F''Q'DS'",
                "eqs. (28)-(29) rotate about d, the right fixed pivot; B is the "
                "four-bar's moving joint and no part of the six-bar", SEC),
        Erratum("E-F2", "Sec. 3.2 text", "perpendicular bisector of A'D",
                "perpendicular bisector of AD",
                "eq. (22) leaves A fixed (a' = a); with s = d/2, Re S' = d/2 gives "
                "mu = 1/cos(varphi1) (kinsym.focal.derivation: general.mu_eq)",
                SEC),
        Erratum("E-F3", "Sec. 3.2, 'varphi1 = varphi2 = 30 deg'",
                "varphi1 = varphi2 = 30 deg (one symbol mu for eq. 19b and eq. 21)",
                "varphi2 = -varphi1 = -30 deg when both are counter-clockwise; "
                f"mu_g = nu = 1/cos 30 deg = {gf.mu_g:.6f}",
                "the common S' forces nu e^{i varphi2} = (S'-D)/(S-D) = 1 - i tan "
                "varphi1; the triangle S'F'F'' is equilateral for varphi1 - varphi2 "
                "= 60 deg (sides " + ", ".join(
                    f"{gf.lengths()[k]:.6f}" for k in ("S'F'", "S'F''", "F'F''")) + ")",
                SEC),
        Erratum("E-F4", "eq. (30)",
                "Q_l = 1/(gamma1 - gamma2) int_{pi - gamma2}^{pi - gamma1} sin^2 mu_l "
                "dgamma",
                "Q = 1/(gamma_hi - gamma_lo) int_{gamma_lo}^{gamma_hi} sin^2 mu dgamma",
                "read literally (variable gamma), the prefactor and the oriented "
                "interval have opposite "
                "signs for either order of gamma1, gamma2, so Q < 0; the mean of "
                "sin^2 over the driving range gives 0.8287 vs the printed 0.83", SEC),
        Erratum("E-F5", "Sec. 3 opening and Sec. 3.1 example",
                "four-bar unbalance 'more than six times'; the six-bar is "
                "'dimensionally better balanced'",
                f"example four-bar (Table 1 linkage 2) longest/shortest = "
                f"{sb.fourbar.balance():.4f}; its six-bar {sb.balance():.4f} with AD "
                f"({sb.balance(with_ground=False):.4f} moving links only); the other "
                f"lambda root {other.lambda_:.4f} gives {other.balance():.4f} "
                f"({other.balance(with_ground=False):.4f}) and Q = "
                f"{quality(other)[0]:.4f}",
                "'six times' fits Table 1 linkage 3 (6.1491/1), not linkage 2 used in "
                "the example; by the longest/shortest ratio the printed six-bar is "
                "not better balanced than its four-bar", SEC),
    ]
