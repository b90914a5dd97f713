"""``kinsym fourbar``: every critical point of the steering four-bar."""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING

from kinsym.cli.help import HelpFormatter
from kinsym.errors import InputError

if TYPE_CHECKING:
    from kinsym.fourbar.synthesis import FourBarSynthesis

__all__ = ["register", "run", "format_table", "format_certificate"]

# the unit each ranged parameter is read in (added to range errors by the CLI)
UNITS = {"phi1_deg": "in degrees", "a1": "in metres",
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

    p = sub.add_parser(
        "fourbar",
        help="all critical points of the steering four-bar (paper Sec. 2)",
        description="Synthesize the symmetric steering four-bar by the octic "
        "route: every real critical point of the least-squares design error, "
        "classified, polished and turned into link lengths. The number of real "
        "roots of the octic is always proven by inclusion discs; --certify "
        "prints that proof.",
        formatter_class=HelpFormatter,
    )
    p.add_argument("--rho", type=_real, required=True,
                   help="b/a, kingpin track over wheelbase (dimensionless, eq. 3b)")
    p.add_argument("--phi1", type=_real, nargs=2, metavar=("LO", "HI"),
                   default=DUDITA["phi1_deg"],
                   help="range of the wheel angle phi1 in degrees, LO < 0 < HI")
    p.add_argument("--n", type=_int, default=DUDITA["n"],
                   help="number of data points, uniform in phi1, ends included")
    p.add_argument("--digits", type=_digits, default=50,
                   help=f"precision of the whole pipeline in decimal digits (Arb) "
                   f"({DIGITS_RANGE[0]}..{DIGITS_RANGE[1]}), or 'none' for the "
                   "float64 fast path")
    p.add_argument("--a1", type=_real, default=1.0,
                   help="kingpin distance AD in metres; the link lengths are in "
                   "its unit")
    p.add_argument("--certify", action="store_true",
                   help="add the proof of the real-root count (inclusion discs, "
                   "always computed) to the output: a 'certificate' in JSON, "
                   "its intervals in the table")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run)


def run(args) -> dict | str:
    from kinsym.fourbar.synthesis import synthesize

    if not all(math.isfinite(v) for v in (*args.phi1, args.rho, args.a1)):
        bad = [f"{n}={v!r}" for n, v in (("rho", args.rho), ("a1", args.a1),
               ("phi1[0]", args.phi1[0]), ("phi1[1]", args.phi1[1]))
               if not math.isfinite(v)]
        raise InputError(f"{', '.join(bad)} not finite; allowed: finite reals")
    res = synthesize(args.rho, phi1_deg=tuple(args.phi1), n=args.n,
                     digits=args.digits, a1=args.a1)
    if args.json:
        out = res.to_dict()
        if not args.certify:
            out.pop("certificate", None)
        return out
    table = format_table(res)
    if args.certify and res.certificate is not None:
        table += "\n" + format_certificate(res.certificate.to_dict())
    return table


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
