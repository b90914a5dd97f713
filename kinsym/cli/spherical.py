"""``kinsym spherical``: the spherical drive of Sec. 4 (Tables 2 and 3)."""

from __future__ import annotations

from kinsym.cli.help import add_json, add_quiet, subcommand
from kinsym.errors import check_int, check_positive

__all__ = ["register", "run", "format_table"]

# the unit each ranged parameter is read in (added to range errors by the CLI)
UNITS = {"theta0": "in degrees", "gamma0": "in degrees", "alpha1": "in degrees",
         "k": "in 1/(m rad)"}


def register(subparsers) -> None:
    from kinsym.spherical.pairs import K_PAPER  # the section: imported here

    p = subcommand(
        subparsers, "spherical",
        help="synthesise the spherical four-bar drive (Sec. 4)",
        description="Least-squares spherical four-bar (eqs. 34-36) driving the "
                    "focal six-bar's link SF; Table 2 (given offsets) or Table 3 "
                    "(--optimize-offsets). Prints a table; --json for JSON.")
    p.add_argument("--theta0", type=float, default=50.0,
                   help="input offset theta0 in deg")
    p.add_argument("--gamma0", type=float, default=-80.0,
                   help="output offset gamma0 in deg")
    p.add_argument("--alpha1", type=float, default=45.0,
                   help="fixed-link arc alpha1 in deg")
    p.add_argument("--n", type=int, default=40,
                   help="number of input-output pairs, 4..10000")
    p.add_argument("--k", type=float, default=K_PAPER,
                   help="curvature/steering-wheel scale k of eq. (33) in 1/(m rad)")
    p.add_argument("--spacing", choices=("theta", "phi1"), default="theta",
                   help="pairs equally spaced in theta or in phi1")
    p.add_argument("--optimize-offsets", action="store_true",
                   help="treat theta0, gamma0 as design variables (Table 3; "
                   "takes seconds)")
    p.add_argument("--grid-step", type=float, default=30.0,
                   help="start-grid step of the global offset search in deg")
    add_quiet(p)
    add_json(p, "print JSON (angles in deg) instead of the table")
    p.set_defaults(run=run)


def run(args) -> dict | str:
    from kinsym.spherical.offsets import optimize_offsets
    from kinsym.spherical.pairs import io_pairs
    from kinsym.spherical.quality import alternatives
    from kinsym.spherical.synthesis import synthesize

    n = check_int("n", args.n, 4, 10000)
    k = check_positive("k", args.k)
    pairs = io_pairs(n, k, spacing=args.spacing)
    if args.optimize_offsets:
        from kinsym.progress import Progress

        with Progress(1, "spherical", quiet=getattr(args, "quiet", False)) as bar:
            bar.step("searching the offsets theta0, gamma0")
            found = optimize_offsets(pairs, step_deg=args.grid_step,
                                     alpha1_deg=args.alpha1)
        best = found[0].to_dict()
        best["transmission_quality_alternatives"] = alternatives(found[0])
        best["local_optima"] = [r.to_dict() for r in found]
    else:
        res = synthesize(args.theta0, args.gamma0, args.alpha1, pairs)
        best = res.to_dict()
        best["transmission_quality_alternatives"] = alternatives(res)
    return best if args.json else format_table(best)


def _yes(v) -> str:
    return "yes" if v else "no"


def format_table(d: dict) -> str:
    """The drive as readable lines: arcs, offsets, errors, quality, mobility;
    with --optimize-offsets also every local optimum."""
    lines = [
        f"spherical drive (Sec. 4): n = {d['n']} pairs spaced in {d['spacing']}, "
        f"gamma from {d['gamma_source']}",
        "arcs alpha1..alpha4 (deg): "
        + ", ".join(f"{d[f'alpha{i}']:.4f}" for i in range(1, 5)),
        "k1..k4 (eq. 34): " + ", ".join(f"{d[f'k{i}']:.6f}" for i in range(1, 5)),
        f"offsets theta0 = {d['theta0']:.4f} deg, gamma0 = {d['gamma0']:.4f} deg",
        f"structural error: max {d['max_error_deg']:.5f} deg, rms "
        f"{d['rms_error_deg']:.5f} deg (least-squares z = {d['z']:.4e})",
        f"transmission quality (mean sin^2 of the transmission angle): "
        f"{d['transmission_quality']:.4f}",
        f"input is a crank: {_yes(d['input_is_crank'])}; output is a crank: "
        f"{_yes(d['output_is_crank'])}",
    ]
    opt = d.get("local_optima")
    if opt:
        lines += ["", f"local optima of the offset search ({len(opt)}, best first):",
                  f"{'#':>3} {'theta0':>9} {'gamma0':>9} {'max err':>9} "
                  f"{'rms err':>9} {'quality':>8}  (deg, deg, deg, deg, -)"]
        lines += [f"{i:>3} {o['theta0']:>9.3f} {o['gamma0']:>9.3f} "
                  f"{o['max_error_deg']:>9.5f} {o['rms_error_deg']:>9.5f} "
                  f"{o['transmission_quality']:>8.4f}" for i, o in enumerate(opt)]
    return "\n".join(lines)
