"""``kinsym verify-minimax LOG``: re-prove a minimax certificate's proof log.

Exit 0 when the log's enclosure [lower, upper] re-proves, 1 when it does not
(the line says which box or cell fails), 2 when the file is not a proof log.
"""

from __future__ import annotations

from kinsym.cli.help import HelpFormatter

__all__ = ["register", "run"]


def register(sub) -> None:
    p = sub.add_parser(
        "verify-minimax",
        help="re-prove the proof log of a certified minimax (four-bar or "
        "rack-and-pinion)",
        description="Re-prove, from the log alone and in Arb ball arithmetic, "
        "the enclosure [lower, upper] of the best maximum steering error over "
        "the log's design box (written by kinsym fourbar --minimax "
        "--minimax-log): the boxes cover the design box and each bound "
        "holds, and the design's cells bound its error over the continuous "
        "range.",
        formatter_class=HelpFormatter,
    )
    p.add_argument("log", metavar="LOG", help="the proof log (JSON)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run)


def run(args) -> dict | str:
    from kinsym.minimax.verify import verify_file

    v = verify_file(args.log)  # a ProofFailure: "proof failed", exit 1
    if args.json:
        return {"proven": True, "mechanism": v.mechanism,
                "lower_deg": v.lower_deg, "upper_deg": v.upper_deg,
                "box": v.box, "design": v.design, "n_boxes": v.n_boxes,
                "n_excluded": v.n_excluded, "n_cells": v.n_cells}
    if v.mechanism == "rack-and-pinion":
        box = ", ".join(f"{n} in [{lo:g}, {hi:g}]" for n, (lo, hi) in v.box.items())
        des = ", ".join(f"{n} = {x:.8f}" for n, x in v.design.items())
        return (f"proven: the best maximum steering error of the "
                f"rack-and-pinion over {box} (gauge p = 1, within the "
                f"packaging box) lies in [{v.lower_deg:.8f}, {v.upper_deg:.8f}] "
                f"deg; the design {des} attains the upper bound ({v.n_boxes} "
                f"boxes, {v.n_excluded} excluded, {v.n_cells} cells)")
    return (f"proven: the best maximum steering error over beta_deg in "
            f"[{v.box['beta_deg'][0]:g}, {v.box['beta_deg'][1]:g}], a2 in "
            f"[{v.box['a2'][0]:g}, {v.box['a2'][1]:g}] (a1 = 1) lies in "
            f"[{v.lower_deg:.8f}, {v.upper_deg:.8f}] deg; the design beta = "
            f"{v.design['beta_deg']:.8f} deg, a2 = {v.design['a2']:.8f} attains "
            f"the upper bound ({v.n_boxes} boxes, {v.n_excluded} excluded, "
            f"{v.n_cells} cells)")
