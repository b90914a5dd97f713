"""``kinsym design``: a steering linkage for a given vehicle (beyond the paper)."""

from __future__ import annotations

from kinsym.design.output import text_summary, write_design
from kinsym.design.vehicle import ROOTS, design_vehicle

__all__ = ["register", "run"]


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "design", help="steering four-bar, focal six-bar and drive for a vehicle",
        description="From wheelbase, kingpin track and maximum inner-wheel angle: "
        "all design-error optima (Sec. 2), structural refinement, the recommended "
        "linkage, its focal six-bar (Sec. 3) and spherical drive (Sec. 4); writes "
        "design.md, design.png and design.json with --out.")
    p.add_argument("--wheelbase", type=float, required=True,
                   help="wheelbase a (m), > 0")
    p.add_argument("--track", type=float, required=True,
                   help="kingpin track b (m), 0 < b < 10 * wheelbase; a1 = b")
    p.add_argument("--max-inner", type=float, required=True,
                   help="maximum inner-wheel angle (deg), in (0, 89)")
    p.add_argument("--n", type=int, default=40,
                   help="data points of the design error (dimensionless, >= 5)")
    p.add_argument("--root", choices=ROOTS, default="chain",
                   help="six-bar lambda root (no units): chain = the one whose "
                   "spherical drive has the smaller max error (default), quality = "
                   "larger min(Q_l, Q_r), short = larger lambda (paper), long")
    p.add_argument("--no-refine", action="store_true",
                   help="only the design-error minima as candidates (no units)")
    p.add_argument("--optimize-offsets", action="store_true",
                   help="search the drive offsets theta0, gamma0 (deg), Table 3 "
                   "style; slower")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="directory for design.md, design.png, design.json (path)")
    p.add_argument("--json", action="store_true",
                   help="print the design as JSON (lengths m, angles deg)")
    p.set_defaults(run=run)


def run(args) -> dict | str:
    d = design_vehicle(args.wheelbase, args.track, args.max_inner, n=args.n,
                       refine=not args.no_refine, root=args.root,
                       optimize_offsets=args.optimize_offsets)
    paths = write_design(d, args.out) if args.out else []
    if args.json:
        out = d.to_dict()
        out["files"] = [str(p) for p in paths]
        return out
    return text_summary(d, paths)
