"""``kinsym fourbar``: every critical point of the steering four-bar."""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING

from kinsym.cli.help import add_json, subcommand
from kinsym.errors import InputError

if TYPE_CHECKING:
    from kinsym.fourbar.synthesis import FourBarSynthesis

__all__ = ["register", "run", "format_table", "format_certificate", "format_minimax"]

# the unit each ranged parameter is read in (added to range errors by the CLI)
UNITS = {"phi1_deg": "in degrees", "a1": "in metres", "beta_deg": "in degrees",
         "mu_min_deg": "in degrees",
         "rho": "dimensionless (track / wheelbase)"}


def _real(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    return v


def _int(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None


def _digits(text: str) -> int | None:
    if text.lower() in ("none", "float", "float64"):
        return None
    return _int(text)


def register(sub) -> None:
    # the section: imported here, so that importing kinsym.cli stays cheap
    from kinsym.fourbar.paper import DUDITA
    from kinsym.fourbar.synthesis import DIGITS_RANGE

    p = subcommand(
        sub, "fourbar",
        help="all critical points of the steering four-bar (paper Sec. 2)",
        description="Synthesize the symmetric steering four-bar by the octic "
        "route: every real critical point of the least-squares design error, "
        "classified, polished and turned into link lengths. The number of real "
        "roots of the octic is always proven by inclusion discs; --certify "
        "prints that proof.",
    )
    p.add_argument("--rho", type=_real, required=True,
                   help="b/a, kingpin track over wheelbase (dimensionless, eq. 3b)")
    p.add_argument("--phi1", type=_real, nargs=2, metavar=("LO", "HI"),
                   default=DUDITA["phi1_deg"],
                   help="range of the wheel angle phi1 in degrees, LO < 0 < HI")
    p.add_argument("--n", type=_int, default=DUDITA["n"],
                   help="number of data points, uniform in phi1, ends included")
    p.add_argument("--digits", type=_digits, default=50,
                   help="precision in decimal digits of the high-precision "
                   "route (outward-rounded integer balls from the data, kernels "
                   f"in a private mpmath context; {DIGITS_RANGE[0]}.."
                   f"{DIGITS_RANGE[1]}), or 'none' for the float64 route; on "
                   "both the real-root count is proven by inclusion discs")
    p.add_argument("--a1", type=_real, default=1.0,
                   help="kingpin distance AD in metres; the link lengths are in "
                   "its unit")
    p.add_argument("--certify", action="store_true",
                   help="add the proof of the real-root count (inclusion discs, "
                   "always computed) to the output: a 'certificate' in JSON, "
                   "its intervals in the table")
    p.add_argument("--minimax", action="store_true",
                   help="add the certified global minimax of the maximum "
                   "steering error over a design box (a1 = 1), [lower, upper] "
                   "with the design that attains upper: a 'minimax_certificate' "
                   "in JSON")
    p.add_argument("--minimax-beta", type=_real, nargs=2, metavar=("LO", "HI"),
                   default=None, help="the box's beta range in degrees (default "
                   "-60 -5)")
    p.add_argument("--minimax-a2", type=_real, nargs=2, metavar=("LO", "HI"),
                   default=None, help="the box's arm-length range, a1 = 1 "
                   "(default 0.05 0.5)")
    p.add_argument("--mu-min", type=_real, default=None,
                   help="transmission-angle bound in degrees: the minimax "
                   "designs keep mu in [mu-min, 180 - mu-min] over the range")
    p.add_argument("--minimax-log", default=None, metavar="PATH",
                   help="write the proof log there (kinsym verify-minimax "
                   "re-checks it); the JSON then names the path instead of "
                   "holding the log")
    add_json(p)
    p.set_defaults(run=run)


def run(args) -> dict | str:
    from kinsym.fourbar.synthesis import synthesize

    if not all(math.isfinite(v) for v in (*args.phi1, args.rho, args.a1)):
        bad = [f"{n}={v!r}" for n, v in (("rho", args.rho), ("a1", args.a1),
               ("phi1[0]", args.phi1[0]), ("phi1[1]", args.phi1[1]))
               if not math.isfinite(v)]
        raise InputError(f"{', '.join(bad)} not finite; allowed: finite reals")
    used = [f for f, v in (("--minimax-beta", args.minimax_beta),
                           ("--minimax-a2", args.minimax_a2),
                           ("--mu-min", args.mu_min),
                           ("--minimax-log", args.minimax_log)) if v is not None]
    if used and not args.minimax:
        raise InputError(f"{used[0]} given without --minimax; allowed: "
                         f"{used[0]} together with --minimax")
    res = synthesize(args.rho, phi1_deg=tuple(args.phi1), n=args.n,
                     digits=args.digits, a1=args.a1)
    cert = _minimax(args) if args.minimax else None
    if args.json:
        out = res.to_dict()
        if not args.certify:
            out.pop("certificate", None)
        if cert is not None:
            out["minimax_certificate"] = cert.to_dict(
                proof_log=args.minimax_log)
        return out
    table = format_table(res)
    if args.certify and res.certificate is not None:
        table += "\n" + format_certificate(res.certificate.to_dict())
    if cert is not None:
        table += "\n" + format_minimax(cert, res, args.minimax_log)
    return table


def _minimax(args):
    """The certificate over the stated box; the log written first when asked
    (checked before any work)."""
    from pathlib import Path

    from kinsym.minimax import DEFAULT_BOX, certify_minimax

    if args.minimax_log is not None:
        parent = Path(args.minimax_log).expanduser().resolve().parent
        if not parent.is_dir():
            raise InputError(f"--minimax-log={args.minimax_log!r}: the folder "
                             f"{parent} does not exist; allowed: a path in an "
                             "existing folder")
    cert = certify_minimax(
        args.rho, tuple(args.phi1),
        beta_deg=tuple(args.minimax_beta or DEFAULT_BOX["beta_deg"]),
        a2=tuple(args.minimax_a2 or DEFAULT_BOX["a2"]), mu_min_deg=args.mu_min)
    if args.minimax_log is not None:
        cert.write_log(args.minimax_log)
    return cert


def format_minimax(cert, res, log: str | None) -> str:
    """[L, U] of the certified minimax beside the least-squares optimum's
    maximum error (deg)."""
    ls = [c for c in res.critical_points if c.kind == "minimum"
          and c.structural_error_max_deg is not None]
    best = min(ls, key=lambda c: c.structural_error_max_deg, default=None)
    box = cert.box
    lines = [f"minimax over beta in [{box['beta_deg'][0]:g}, "
             f"{box['beta_deg'][1]:g}] deg, a2 in [{box['a2'][0]:g}, "
             f"{box['a2'][1]:g}] (a1 = 1)"
             + ("" if cert.mu_min_deg is None else
                f", mu >= {cert.mu_min_deg:g} deg") + ":",
             f"  max error in [{cert.lower_deg:.6f}, {cert.upper_deg:.6f}] deg "
             f"({'closed' if cert.closed else 'not closed'}; proven), at beta = "
             f"{cert.beta_deg:.6f} deg, a2 = {cert.a2:.6f}"]
    if best is not None:
        lines.append(f"  least-squares optimum (beta = {best.beta_deg:.4f} deg, "
                     f"a2 = {best.a2 / best.a1:.4f}): max error "
                     f"{best.structural_error_max_deg:.6f} deg on the grid")
    if log is not None:
        lines.append(f"  proof log: {log} (kinsym verify-minimax {log})")
    return "\n".join(lines)


def format_certificate(cert: dict) -> str:
    """The real-root proof of the octic (16) as lines of text."""
    lines = [f"certificate: {cert['method']}; degree {cert['degree']}, "
             f"{cert['real_roots_proven']} real roots proven, "
             f"{cert['complex_roots']} non-real"]
    lines += [f"  y in [{lo:.15g}, {hi:.15g}] (multiplicity {m})"
              for lo, hi, m in cert["isolating_intervals"]]
    return "\n".join(lines)


def format_table(res: FourBarSynthesis) -> str:
    """A readable table of the critical points, lowest z first."""
    return res.table()
