"""``kinsym design``: a steering linkage for a given vehicle (beyond the paper)."""

from __future__ import annotations

from kinsym.cli_help import HelpFormatter
from kinsym.design.output import FILES, text_summary, write_design
from kinsym.design.vehicle import ROOTS, design_vehicle
from kinsym.progress import Progress

__all__ = ["register", "run"]


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "design", help="steering six-bar and drive for a vehicle, in mm",
        formatter_class=HelpFormatter,
        description="From wheelbase, kingpin track and maximum inner-wheel angle: "
        "all design-error optima of the theoretical four-bar (Sec. 2), their "
        "structural refinements, the focal six-bar that gets built (Sec. 3, "
        "link lengths and joint coordinates in mm) and its spherical drive "
        "(Sec. 4). A design that cannot be completed is refused with the "
        "stage, the quantity and what to change. With --out DIR: "
        + ", ".join(FILES) + ".")
    p.add_argument("--wheelbase", type=float, required=True,
                   help="wheelbase in m, 0.001..1000")
    p.add_argument("--track", type=float, required=True,
                   help="kingpin track in m, 0.001..1000 and < 10 * wheelbase "
                   "(the four-bar's a1)")
    p.add_argument("--max-inner", type=float, required=True,
                   help="maximum inner-wheel angle in deg, in (0, 89)")
    p.add_argument("--n", type=int, default=40,
                   help="data points of the design error, uniform in phi1, >= 5")
    p.add_argument("--root", choices=ROOTS, default="chain",
                   help="six-bar lambda root: chain = both roots through the "
                   "drive, the one with the smaller drive error is built, a root "
                   "that cannot be completed is skipped; quality = larger "
                   "min(Q_l, Q_r); short = larger lambda (the paper's); long")
    p.add_argument("--no-refine", action="store_true",
                   help="only the design-error minima as candidates")
    p.add_argument("--optimize-offsets", action="store_true",
                   help="search the drive offsets theta0, gamma0 (Table 3 style; "
                   "about 10 s more)")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="directory to write " + ", ".join(FILES))
    p.add_argument("--quiet", action="store_true",
                   help="no progress bar (it is shown only on a terminal)")
    p.add_argument("--json", action="store_true",
                   help="print the design as JSON (lengths in m, 'built' "
                   "section in mm, angles in deg)")
    p.set_defaults(run=run)


def run(args) -> dict | str:
    roots = 2 if args.root == "chain" else 1
    with Progress(1 + roots + (3 if args.out else 0), "design",
                  quiet=args.quiet) as bar:
        d = design_vehicle(args.wheelbase, args.track, args.max_inner, n=args.n,
                           refine=not args.no_refine, root=args.root,
                           optimize_offsets=args.optimize_offsets, progress=bar)
        paths = write_design(d, args.out, progress=bar) if args.out else []
    if args.json:
        out = d.to_dict()
        out["files"] = [str(p) for p in paths]
        return out
    return text_summary(d, paths)
