"""``kinsym design``: a steering linkage for a given vehicle (beyond the paper)."""

from __future__ import annotations

from kinsym.cli.help import HelpFormatter
from kinsym.export import check_out_dir
from kinsym.progress import Progress

__all__ = ["register", "run", "RACK_MAX_INNER_DEG"]

RACK_MAX_INNER_DEG = 80.0  # kinsym.rack.rack_and_pinion's range


def register(subparsers) -> None:
    # the domain and the writer: imported here, so that importing kinsym.cli
    # stays cheap
    from kinsym.design.vehicle import (
        LENGTH_RANGE_M,
        MAX_INNER_RANGE,
        N_RANGE,
        RHO_RANGE,
        ROOTS,
    )
    from kinsym.exports.design import FILES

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
    lo, hi = LENGTH_RANGE_M
    p.add_argument("--wheelbase", type=float, required=True,
                   help=f"wheelbase in metres, {lo:g}..{hi:g}")
    p.add_argument("--track", type=float, required=True,
                   help=f"kingpin track in metres, {lo:g}..{hi:g} and track / "
                   f"wheelbase <= {RHO_RANGE[1]:g} (the four-bar's a1)")
    p.add_argument("--max-inner", type=float, required=True,
                   help="maximum inner-wheel angle in degrees, in "
                   f"({MAX_INNER_RANGE[0]:g}, {MAX_INNER_RANGE[1]:g})")
    p.add_argument("--n", type=int, default=40,
                   help="data points of the design error, uniform in phi1, "
                   f"{N_RANGE[0]}..{N_RANGE[1]}")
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
    _engineer_options(p)
    p.add_argument("--out", metavar="DIR", default=None,
                   help="folder to write " + ", ".join(FILES) + " into, all or "
                   "nothing (the files appear together, or the folder is left "
                   "as it was)")
    p.add_argument("--quiet", action="store_true",
                   help="no progress bar (it is shown only on a terminal)")
    p.add_argument("--json", action="store_true",
                   help="print the design as JSON (lengths in m, 'built' "
                   "section in mm, angles in deg)")
    # tolerance study of the built six-bar (kinsym.tolerance)
    p.add_argument("--tolerance", metavar="CLASS|FILE", default=None,
                   help="ISO2768-f, ISO2768-m, ISO2768-c or a CSV/JSON file of "
                   "+- mm per dimension: adds a 'tolerance' block to the JSON")
    p.add_argument("--toe-set", action="store_true",
                   help="with --tolerance: tie rod QF set at assembly so both "
                   "wheels are at zero straight ahead (default: as made)")
    p.add_argument("--tolerance-samples", type=int, default=20_000,
                   help="Monte Carlo samples of --tolerance, 2..10000000")
    _mechanism_options(p)
    p.set_defaults(run=run)


def _mechanism_options(p) -> None:
    """Which mechanism, its packaging box and the certified minimax."""
    from kinsym.design.mechanisms import MECHANISMS
    from kinsym.rack import DEFAULT_BOX

    b = DEFAULT_BOX
    p.add_argument("--mechanism", choices=(*MECHANISMS, "all"),
                   default="focal-sixbar",
                   help="what to design on the same vehicle inputs: the focal "
                   "six-bar (Sec. 3, the default), the trapezoid (Sec. 2 four-bar "
                   "with short arms), the rack and pinion, or all of them side by "
                   "side")
    p.add_argument("--compare", action="store_true",
                   help="the same as --mechanism all")
    p.add_argument("--arm-length", type=float, nargs=2, metavar=("LO", "HI"),
                   default=None, help="steering-arm length limits of the "
                   "trapezoid and the rack, in units of the kingpin track "
                   f"(default {b.arm[0]:g} {b.arm[1]:g})")
    p.add_argument("--rack-offset", type=float, nargs=2, metavar=("LO", "HI"),
                   default=None, help="rack-axis offset from the kingpin line, "
                   "+ forward, in units of the kingpin track (default "
                   f"{b.offset[0]:g} {b.offset[1]:g})")
    p.add_argument("--rack-joint", type=float, nargs=2, metavar=("LO", "HI"),
                   default=None, help="lateral position |R_x| of the rack's "
                   "tie-rod joints, in units of the kingpin track (default "
                   f"{b.joint[0]:g} {b.joint[1]:g})")
    p.add_argument("--certify-minimax", action="store_true",
                   help="the certified global minimax [lower, upper] of the "
                   "trapezoid over its box (kinsym.minimax), beside the "
                   "least-squares optimum: a 'minimax_certificate' in JSON; the "
                   "trapezoid built is the design that attains upper")
    p.add_argument("--minimax-log", default=None, metavar="PATH",
                   help="with --certify-minimax: write the proof log there "
                   "(kinsym verify-minimax re-checks it)")


def _engineer_options(p) -> None:
    """The target curve, the buildability rules and the sizes they need."""
    from kinsym.design.buildability import MU_MIN_DEG
    from kinsym.design.metrics import VehicleDims
    from kinsym.design.targets import TARGET_FORMS

    v = VehicleDims()
    p.add_argument("--target", default="ackermann:100",
                   help=f"target curve: {TARGET_FORMS}; ackermann:X = toe-out "
                   "on turns X %% of 100 %% Ackermann's at the same inner angle; "
                   "pairs: a CSV of inner,outer degrees")
    p.add_argument("--mu-min", type=float, default=MU_MIN_DEG, metavar="DEG",
                   help="buildable only if every built loop's transmission "
                   "angle stays this far from dead centre, degrees, 0..89")
    p.add_argument("--allow-unbuildable", action="store_true",
                   help="write a design that fails a buildability rule, marked "
                   "as not buildable (otherwise: exit 1 with the rule)")
    p.add_argument("--tyre-diameter", type=float, default=v.tyre_diameter_m,
                   help="tyre outer diameter in metres (assumed 205/55 R16)")
    p.add_argument("--tyre-width", type=float, default=v.tyre_width_m,
                   help="tyre width in metres")
    p.add_argument("--scrub", type=float, default=v.scrub_m,
                   help="kingpin offset at the ground in metres, + outboard")
    p.add_argument("--front-overhang", type=float, default=v.front_overhang_m,
                   help="body ahead of the front axle in metres (wall-to-wall)")
    p.add_argument("--dxf", action="store_true",
                   help="with --out: also write design.dxf (needs kinsym[cad])")


def run(args) -> dict | str:
    mech = "all" if args.compare else args.mechanism
    _check_mechanism_flags(args, mech)
    if mech == "focal-sixbar" and not args.certify_minimax:
        return _run_sixbar(args)
    return _run_mechanisms(args, mech)


def _check_mechanism_flags(args, mech: str) -> None:
    """Flags that do not apply to the mechanism asked for: one line, exit 2."""
    from kinsym.errors import InputError

    if args.compare and args.mechanism not in ("focal-sixbar", "all"):
        raise InputError(f"--compare with --mechanism {args.mechanism}; allowed: "
                         "--compare alone or --mechanism all")
    applies = {"--arm-length": ("trapezoid", "rack-and-pinion", "all"),
               "--rack-offset": ("rack-and-pinion", "all"),
               "--rack-joint": ("rack-and-pinion", "all")}
    for flag, ok in applies.items():
        if getattr(args, flag[2:].replace("-", "_")) is not None and mech not in ok:
            raise InputError(f"{flag} with --mechanism {mech}; allowed: {flag} "
                             "with --mechanism " + " or ".join(ok))
    if args.minimax_log is not None and not args.certify_minimax:
        raise InputError("--minimax-log given without --certify-minimax; "
                         "allowed: --minimax-log together with --certify-minimax")
    if args.certify_minimax and mech == "rack-and-pinion":
        raise InputError("--certify-minimax with --mechanism rack-and-pinion is "
                         "not supported (the certificate is the trapezoid's); "
                         "allowed: --mechanism trapezoid, focal-sixbar or all")


def _run_sixbar(args) -> dict | str:
    from kinsym.design.metrics import VehicleDims
    from kinsym.design.targets import parse_target
    from kinsym.design.vehicle import design_vehicle
    from kinsym.errors import InputError, require_extra
    from kinsym.exports.design import (
        text_summary,
        tolerance_lines,
        tolerance_text,
        write_design,
    )
    from kinsym.tolerance.design import cli_block

    cli_block(args)  # the tolerance flags, checked before any work
    roots = 2 if args.root == "chain" else 1
    writes = args.out is not None
    if args.dxf:
        if not writes:
            raise InputError("--dxf needs --out DIR; allowed: --dxf with --out")
        require_extra("kinsym design --dxf", "cad", "ezdxf")
    if writes:  # refused before the computation, not after it
        check_out_dir("--out", args.out)
    dims = VehicleDims(scrub_m=args.scrub, tyre_diameter_m=args.tyre_diameter,
                       tyre_width_m=args.tyre_width,
                       front_overhang_m=args.front_overhang).checked()
    target = parse_target(args.target, args.wheelbase, args.track)
    with Progress(1 + roots + (3 if writes else 0), "design",
                  quiet=args.quiet) as bar:
        d = design_vehicle(args.wheelbase, args.track, args.max_inner, n=args.n,
                           refine=not args.no_refine, root=args.root,
                           optimize_offsets=args.optimize_offsets, progress=bar,
                           target=target, dims=dims, mu_min_deg=args.mu_min,
                           prefer_buildable=True)
        verdict = d.to_dict()["buildability"]
        if not verdict["buildable"] and not args.allow_unbuildable:
            _refuse(verdict["reason"])
        tol = _sixbar_tolerance(args, d)
        extra_md = tolerance_lines(*tol) if tol is not None else None
        extra_json = {"tolerance": tol[0]} if tol is not None else None
        paths = write_design(d, args.out, progress=bar, dxf=args.dxf,
                             extra_md=extra_md,
                             extra_json=extra_json) if writes else []
    if args.json:
        out = d.to_dict()
        out["files"] = [str(p) for p in paths]
        out.update(extra_json or {})
        return out
    return text_summary(d, paths) + (
        "" if tol is None else "\n" + tolerance_text(tol[0]))


def _refuse(reason: str) -> None:
    """A design that fails a buildability rule: one line, exit 1."""
    import sys

    print(f"kinsym design: not buildable: {reason} (--allow-unbuildable writes "
          "it anyway, marked)", file=sys.stderr)
    raise SystemExit(1)


def _sixbar_tolerance(args, d):
    """(tolerance block, sensitivity rows) of the built six-bar, or None."""
    if args.tolerance is None:
        return None
    from kinsym.tolerance import (
        monte_carlo,
        sensitivity_table,
        sixbar_mechanism,
        spec_for,
    )

    mech = sixbar_mechanism(d.sixbar, d.wheelbase, d.phi1_deg, "built six-bar")
    study = monte_carlo(mech, spec_for(mech, args.tolerance),
                        toe_set=args.toe_set, samples=args.tolerance_samples)
    block = study.to_dict()
    block["mechanism"] = "focal six-bar (built)"
    return block, sensitivity_table(study)


def _hardpoint_tolerance(args, hd):
    if args.tolerance is None or hd is None:
        return None
    from kinsym.design.mechanisms import tolerance_study
    from kinsym.tolerance import sensitivity_table

    study = tolerance_study(hd, args.tolerance, toe_set=args.toe_set,
                            samples=args.tolerance_samples)
    block = study.to_dict()
    block["mechanism"] = f"{hd.mechanism} (built)"
    return block, sensitivity_table(study)


def _least_squares(args, cert, d=None) -> dict | None:
    """The Sec. 2 least-squares optimum (global minimum of z) and its max
    structural error over the certificate's range."""
    from kinsym.fourbar import structural_error, synthesize

    res = d.synthesis if d is not None else synthesize(
        cert.rho, cert.phi1_deg, args.n, digits=None)
    g = res.global_minimum
    if g is None:
        return None
    se = structural_error(g.x, g.y, cert.rho, *cert.phi1_deg)
    return {"beta_deg": float(g.beta_deg), "a2": float(g.a2 / g.a1),
            "max_error_deg": float(se.max_deg) if se.assemblable else None}


def _check_minimax_log(args) -> None:
    from pathlib import Path

    from kinsym.errors import InputError

    if args.minimax_log is None:
        return
    parent = Path(args.minimax_log).expanduser().resolve().parent
    if not parent.is_dir():
        raise InputError(f"--minimax-log={args.minimax_log!r}: the folder {parent} "
                         "does not exist; allowed: a path in an existing folder")


def _run_mechanisms(args, mech: str) -> dict | str:
    """--mechanism trapezoid | rack-and-pinion | all, and the certified
    minimax beside any of them."""
    from kinsym.design.mechanisms import (
        MECHANISMS,
        comparison_rows,
        design_rack,
        design_trapezoid,
        parse_box,
    )
    from kinsym.design.metrics import VehicleDims
    from kinsym.design.targets import parse_target
    from kinsym.design.vehicle import check_vehicle, design_vehicle
    from kinsym.errors import InputError, NumericalError, check_interval, require_extra
    from kinsym.exports import design as X
    from kinsym.tolerance.design import cli_block

    cli_block(args)  # the tolerance flags, checked before any work
    writes = args.out is not None
    if args.dxf:
        if not writes:
            raise InputError("--dxf needs --out DIR; allowed: --dxf with --out")
        require_extra("kinsym design --dxf", "cad", "ezdxf")
    if writes:
        check_out_dir("--out", args.out)
    _check_minimax_log(args)
    wb, tr, mi, n = check_vehicle(args.wheelbase, args.track, args.max_inner, args.n)
    mu = check_interval("--mu-min", args.mu_min, 0.0, 89.0, closed=True)
    box = parse_box(args.arm_length, args.rack_offset, args.rack_joint)
    dims = VehicleDims(scrub_m=args.scrub, tyre_diameter_m=args.tyre_diameter,
                       tyre_width_m=args.tyre_width,
                       front_overhang_m=args.front_overhang).checked()
    target = parse_target(args.target, wb, tr)
    want = MECHANISMS if mech == "all" else (mech,)
    if "rack-and-pinion" in want and mi > RACK_MAX_INNER_DEG:
        raise InputError(f"--max-inner={mi!r} is out of range for the rack and "
                         f"pinion; allowed: (0, {RACK_MAX_INNER_DEG:g}) degrees")
    if args.certify_minimax and not target.is_paper:
        raise InputError(f"--certify-minimax with --target {target.spec}; allowed: "
                         "--target ackermann:100 (the certificate is defined on "
                         "the steering condition 3a)")
    if mech == "trapezoid" and not target.is_paper:
        raise InputError(f"--target={target.spec!r} with --mechanism trapezoid is "
                         "not supported; allowed: --target ackermann:100 (the "
                         "trapezoid's minimax is defined on the steering "
                         "condition 3a)")
    d = trap = rack = None
    failed: dict[str, str] = {}
    steps = len(want) + bool(args.certify_minimax) + (1 if writes else 0)
    with Progress(steps, "design", quiet=args.quiet) as bar:
        if "focal-sixbar" in want:
            bar.step("focal six-bar")
            d = design_vehicle(wb, tr, mi, n=n, refine=not args.no_refine,
                               root=args.root,
                               optimize_offsets=args.optimize_offsets,
                               target=target, dims=dims, mu_min_deg=mu,
                               prefer_buildable=True)
            if mech != "all":
                verdict = d.to_dict()["buildability"]
                if not verdict["buildable"] and not args.allow_unbuildable:
                    _refuse(verdict["reason"])
        if "trapezoid" in want or args.certify_minimax:
            bar.step("trapezoid" + (": certified minimax" if args.certify_minimax
                                    else ""))
            try:
                trap = design_trapezoid(wb, tr, mi, mu_min_deg=mu, box=box,
                                        target=target,
                                        certify=args.certify_minimax)
            except (InputError, NumericalError) as exc:
                if mech != "all":
                    raise
                failed["trapezoid"] = f"not designed: {exc}"
        if "rack-and-pinion" in want:
            bar.step("rack and pinion")
            try:
                rack = design_rack(wb, tr, mi, mu_min_deg=mu, box=box,
                                   target=target)
            except (InputError, NumericalError) as exc:
                if mech != "all":
                    raise
                failed["rack-and-pinion"] = f"not designed: {exc}"
        for hd in (trap if "trapezoid" in want else None, rack):
            if hd is not None and mech != "all" and not hd.buildable \
                    and not args.allow_unbuildable:
                _refuse(hd.buildability()["reason"])
        cert = cert_block = None
        if args.certify_minimax:
            cert = trap.certificate
            if args.minimax_log is not None:
                cert.write_log(args.minimax_log)
            cert_block = cert.to_dict(proof_log=args.minimax_log)
            cert_block["phi1_range_deg"] = list(cert.phi1_deg)
            cert_block["least_squares"] = _least_squares(args, cert, d)
        tol_six = _sixbar_tolerance(args, d) if d is not None else None
        tol_trap = _hardpoint_tolerance(args, trap) if "trapezoid" in want else None
        tol_rack = _hardpoint_tolerance(args, rack)
        rows = comparison_rows(d, trap if "trapezoid" in want else None, rack)
        for name, why in failed.items():
            rows.append({"mechanism": name, "error": why})
        md: list[str] = []
        js: dict = {}
        if mech == "all":
            md += ["## The mechanisms side by side", "", *X.comparison_lines(rows)]
            js["comparison"] = rows
        if cert_block is not None:
            md += ["## Certified minimax", "",
                   *X.certificate_lines(cert_block, cert_block["least_squares"]),
                   ""]
            js["minimax_certificate"] = cert_block
        tols = [t for t in (tol_six, tol_trap, tol_rack) if t is not None]
        for t in tols:
            md += X.tolerance_lines(*t)
        if tols:  # the mechanism asked for; the others beside it in 'all'
            js["tolerance"] = tols[0][0]
        if tol_six is not None and tol_trap is not None:
            js["trapezoid_tolerance"] = tol_trap[0]
        if tol_rack is not None and len(tols) > 1:
            js["rack_and_pinion_tolerance"] = tol_rack[0]
        paths = []
        if writes:
            bar.step("writing the files")
            paths = _write(args, mech, d, trap, rack, md, js)
    return _report(args, mech, d, trap if "trapezoid" in want else None, rack,
                   rows, js, cert_block, paths, tols)


def _write(args, mech, d, trap, rack, md, js):
    from kinsym.exports import design as X

    if mech in ("trapezoid", "rack-and-pinion"):
        hd = trap if mech == "trapezoid" else rack
        return X.write_hardpoint_design(hd, args.out, dxf=args.dxf, extra_md=md,
                                        extra_json=js)
    extra_json = dict(js)

    def more(folder):
        names = []
        for hd in (trap if mech == "all" else None, rack):
            if hd is not None:
                names += X.write_hardpoint_files(hd, folder, hd.mechanism,
                                                 dxf=args.dxf, title=False)
                extra_json[hd.mechanism.replace("-", "_")] = hd.to_dict()
        return names

    if mech == "all":
        for hd in (trap, rack):
            if hd is not None:
                extra_json[hd.mechanism.replace("-", "_")] = hd.to_dict()
    return X.write_design(d, args.out, dxf=args.dxf, extra_md=md,
                          extra_json=extra_json, more=more)


def _report(args, mech, d, trap, rack, rows, js, cert_block, paths, tols):
    from kinsym.exports import design as X

    if args.json:
        if mech == "focal-sixbar":
            out = d.to_dict()
        else:
            out = {"mechanism": mech, "input": {
                "wheelbase_m": args.wheelbase, "track_m": args.track,
                "max_inner_deg": args.max_inner, "mu_min_deg": args.mu_min,
                "target": args.target}}
            if d is not None:
                out["focal_sixbar"] = d.to_dict()
            for hd in (trap, rack):
                if hd is not None:
                    out[hd.mechanism.replace("-", "_")] = hd.to_dict()
        out.update(js)
        out["files"] = [str(p) for p in paths]
        return out
    L = []
    if mech == "all":
        L += ["mechanisms side by side:", *X.comparison_lines(rows)]
    if d is not None:
        L += [X.text_summary(d), ""]
    for hd in (trap, rack):
        if hd is not None:
            L += [X.hardpoint_text(hd), ""]
    if cert_block is not None:
        L += X.certificate_lines(cert_block, cert_block["least_squares"]) + [""]
    for t in tols:
        if t is not None:
            L.append(X.tolerance_text(t[0]))
    L += [f"wrote {p}" for p in paths]
    return "\n".join(L).rstrip("\n")
