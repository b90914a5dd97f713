"""``kinsym spherical``: the spherical drive of Sec. 4 (Tables 2 and 3)."""

from __future__ import annotations

from kinsym.errors import check_int, check_positive
from kinsym.spherical.offsets import optimize_offsets
from kinsym.spherical.pairs import K_PAPER, io_pairs
from kinsym.spherical.quality import alternatives
from kinsym.spherical.synthesis import synthesize

__all__ = ["register", "run"]


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "spherical", help="synthesise the spherical four-bar drive (Sec. 4)",
        description="Least-squares spherical four-bar (eqs. 34-36) driving the "
                    "focal six-bar's link SF; Table 2 (given offsets) or Table 3 "
                    "(--optimize-offsets).")
    p.add_argument("--theta0", type=float, default=50.0,
                   help="input offset theta0 [deg] (default 50)")
    p.add_argument("--gamma0", type=float, default=-80.0,
                   help="output offset gamma0 [deg] (default -80)")
    p.add_argument("--alpha1", type=float, default=45.0,
                   help="fixed-link arc alpha1 [deg] (default 45)")
    p.add_argument("--n", type=int, default=40,
                   help="number of input-output pairs [-] (default 40)")
    p.add_argument("--k", type=float, default=K_PAPER,
                   help="curvature/steering-wheel scale k of eq. (33) [1/(m rad)]")
    p.add_argument("--spacing", choices=("theta", "phi1"), default="theta",
                   help="pairs equally spaced in theta or in phi1 [-]")
    p.add_argument("--optimize-offsets", action="store_true",
                   help="treat theta0, gamma0 [deg] as design variables (Table 3)")
    p.add_argument("--grid-step", type=float, default=30.0,
                   help="start-grid step for the global offset search [deg]")
    p.add_argument("--json", action="store_true", help="print JSON [-] (default)")
    p.set_defaults(run=run)


def run(args) -> dict:
    n = check_int("n", args.n, 4, 10000)
    k = check_positive("k", args.k)
    pairs = io_pairs(n, k, spacing=args.spacing)
    if args.optimize_offsets:
        found = optimize_offsets(pairs, step_deg=args.grid_step,
                                 alpha1_deg=args.alpha1)
        best = found[0].to_dict()
        best["transmission_quality_alternatives"] = alternatives(found[0])
        best["local_optima"] = [r.to_dict() for r in found]
        return best
    res = synthesize(args.theta0, args.gamma0, args.alpha1, pairs)
    return {**res.to_dict(), "transmission_quality_alternatives": alternatives(res)}
