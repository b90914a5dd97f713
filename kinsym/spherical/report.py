"""Sec. 4 side by side: Tables 2 and 3, both transmission qualities, errata."""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import sympy as sp

from kinsym.report.records import Comparison, Erratum
from kinsym.spherical import derivation as d
from kinsym.spherical.offsets import optimize_offsets
from kinsym.spherical.pairs import io_pairs, transmission_ratio
from kinsym.spherical.synthesis import (
    SphericalLinkage,
    evaluate,
    synthesize,
    transmission_quality,
)

__all__ = ["comparisons", "errata", "figures", "PAPER_TABLE2", "PAPER_TABLE3",
           "paper_linkage", "alternative_quality"]

SEC = "4"
# Printed values (references only).
PAPER_TABLE2 = {"k1": 0.1334, "k2": 2.0196, "k3": 0.7071, "k4": 4.4809,
                "alpha2": 8.9675, "alpha3": 49.2807, "alpha4": 19.2961,
                "theta0": 50.0, "gamma0": -80.0, "quality": 0.9642}
PAPER_TABLE3 = {"k1": -0.0991, "k2": 0.0037, "k3": 0.7071, "k4": 2.2652,
                "alpha2": 17.3366, "alpha3": 88.1041, "alpha4": 89.6981,
                "theta0": -1.4825, "gamma0": -92.554, "quality": 0.7689}


def paper_linkage(table: dict) -> SphericalLinkage:
    r = math.radians
    return SphericalLinkage(r(45.0), r(table["alpha2"]), r(table["alpha3"]),
                            r(table["alpha4"]), r(table["theta0"]), r(table["gamma0"]))


def alternative_quality(linkage: SphericalLinkage, pairs) -> float:
    """The quality with the input angle replaced by pi - Th (a sign slip in
    the transmission angle); the nearest alternative to the printed values."""
    Th = pairs.total_input(linkage.theta0)
    return transmission_quality(linkage, math.pi - float(Th.max()),
                                math.pi - float(Th.min()))


@cache
def _results():
    pairs = io_pairs()
    t2 = synthesize(50.0, -80.0, 45.0, pairs)
    t3 = optimize_offsets(pairs)[0]
    p2 = evaluate(paper_linkage(PAPER_TABLE2), pairs)
    p3 = evaluate(paper_linkage(PAPER_TABLE3), pairs)
    from kinsym.spherical.offsets import linkage_at

    at_paper = linkage_at(pairs, math.radians(PAPER_TABLE3["theta0"]),
                          math.radians(PAPER_TABLE3["gamma0"]), math.radians(45))
    return pairs, t2, t3, p2, p3, evaluate(at_paper, pairs)


def comparisons() -> list[Comparison]:
    pairs, t2, t3, p2, p3, atp = _results()
    out = []
    ratio = (pairs.theta[-1] - pairs.theta[0]) / (pairs.gamma[-1] - pairs.gamma[0])
    out.append(Comparison(SEC, "transmission ratio dtheta/dgamma (overall)", "Sec. 4.2",
                          2.0, float(ratio), 1, note=(
                              "target 2:1; local ratio ranges "
                              f"{transmission_ratio(pairs).min():.3f}.."
                              f"{transmission_ratio(pairs).max():.3f}; assumes "
                              "b = a1 = 1 m, a = b/rho")))
    for tab, res, paper, tag in ((PAPER_TABLE2, t2, p2, "Table 2"),
                                 (PAPER_TABLE3, t3, p3, "Table 3")):
        d_ = res.to_dict()
        note = ("pairs equally spaced in theta; sense = -1" if tag == "Table 2" else
                "flat valley: paper's offsets give SSE "
                f"{np.sum(atp.error**2) / np.sum(res.error**2):.3f}x kinsym's "
                "global optimum; LS at the paper's offsets gives alpha2..4 = "
                f"{math.degrees(atp.linkage.alpha2):.4f}, "
                f"{math.degrees(atp.linkage.alpha3):.4f}, "
                f"{math.degrees(atp.linkage.alpha4):.4f}; kinsym's optimum in its "
                "equivalent form gamma0 + 180 deg has alpha3, alpha4 = "
                f"{180 - d_['alpha3']:.4f}, {180 - d_['alpha4']:.4f}, k1, k2 = "
                f"{-d_['k1']:.4f}, {-d_['k2']:.4f}")
        if tag == "Table 3":
            for q, dig in (("theta0", 4), ("gamma0", 3)):
                out.append(Comparison(SEC, q, tag, tab[q], d_[q], dig, "deg", note))
        for q, dig in (("k1", 4), ("k2", 4), ("k3", 4), ("k4", 4)):
            out.append(Comparison(SEC, q, tag, tab[q], d_[q], dig, "", note))
        for q in ("alpha2", "alpha3", "alpha4"):
            out.append(Comparison(SEC, q, tag, tab[q], d_[q], 4, "deg", note))
        out.append(Comparison(
            SEC, "transmission quality", f"Sec. 4.3 ({tag})", tab["quality"],
            res.quality, 4, "", note=(
                "unexplained; kinsym: mean sin^2(mu) at V over the input range. "
                f"Printed linkage on the same pairs: {paper.quality:.4f}; with "
                "input angle pi - Th (nearest alternative): "
                f"{alternative_quality(res.linkage, pairs):.4f}")))
        out.append(Comparison(SEC, "max |gamma_des - gamma_gen| of printed linkage",
                              f"{tag} (Fig. {15 if tag == 'Table 2' else 16})",
                              paper.max_error_deg, res.max_error_deg, None, "deg",
                              "paper column = printed linkage simulated by kinsym"))
    out.append(Comparison(SEC, "input is a crank (1 = yes)", "Sec. 4.3 (Table 2)",
                          1.0, float(t2.mobility.input_is_crank), 0))
    out.append(Comparison(SEC, "output is a crank (1 = yes)", "Sec. 4.3 (Table 3)",
                          1.0, float(t3.mobility.output_is_crank), 0, note="E-S2"))
    return out


def errata() -> list[Erratum]:
    pairs, t2, t3, p2, p3, atp = _results()
    v = d.vehicle()
    r32 = sp.simplify(v["printed_32"] - v["R"])
    m = p3.mobility
    return [
        Erratum("E-S1", "eq. (32)", "kappa = (2a - b tan(phi1))/(2 tan(phi1))",
                "kappa = 1/R = 2 tan(phi1)/(2a - b tan(phi1))",
                f"sympy: printed (32) - R(31) = {r32}, i.e. the print is R itself, "
                "which is unbounded at phi1 = 0 contrary to the text", SEC),
        Erratum("E-S2", "Sec. 4.3, text after Table 3",
                "the output link of the second linkage is a crank as well",
                "the output of the Table 3 linkage is not a crank",
                f"printed k's: (k1-k4)^2-(k2+k3)^2 = {m.out_plus:.4f} > 0; a full "
                "turn of the output fails to assemble (full-rotation simulation: "
                f"{p3.output_full_turn}); kinsym's optimum likewise "
                f"({t3.output_full_turn}). The input is a crank "
                f"({p3.input_full_turn})", SEC),
        Erratum("E-S3", "caption of Fig. 15", "Error plot of the linkage of Table 3",
                "Fig. 15 is the error of the Table 2 linkage",
                "text: Table 2 -> 'the error ... being plotted in Fig. 15'; "
                "second linkage -> 'error plot is shown in Fig. 16'", SEC),
    ]


def figures() -> list[tuple[str, object]]:
    from kinsym.plotting.spherical import (
        plot_curvature,
        plot_error,
        plot_io,
        plot_linkage_3d,
    )

    pairs, t2, t3, *_ = _results()
    L = t2.linkage
    return [
        ("fig12_phi1_vs_kappa", plot_curvature(name=None)[0]),
        ("fig14_gamma_vs_theta", plot_io(pairs, name=None)[0]),
        ("fig15_error_table2", plot_error(t2, name=None)[0]),
        ("fig16_error_table3", plot_error(t3, name=None)[0]),
        ("spherical_3d", plot_linkage_3d(
            L, L.theta0 + np.radians([-40.0, 0.0, 40.0]), name=None)[0]),
    ]
