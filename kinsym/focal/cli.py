"""``kinsym focal``: the focal six-bar equivalent of a four-bar (Sec. 3)."""

from __future__ import annotations

import json
import sys

from kinsym.errors import InputError
from kinsym.focal.api import focal, fourbar_from_json, summarize
from kinsym.focal.synthesis import PAPER_EXAMPLE, STEERING_RANGE_DEG, synthesize

__all__ = ["register", "run"]


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "focal", help="focal six-bar equivalent of a four-bar (Sec. 3)",
        description="Synthesize the focal six-bar APFSDQF (eqs. 19a-20), simulate "
        "it against the four-bar and report transmission quality (eq. 30).")
    e = PAPER_EXAMPLE
    p.add_argument("--a", type=float, default=e["a"], help="AB length (m)")
    p.add_argument("--b", type=float, default=e["b"], help="DC length (m)")
    p.add_argument("--c", type=float, default=e["c"], help="BC length |a3| (m)")
    p.add_argument("--d", type=float, default=e["d"], help="AD length (m)")
    p.add_argument("--s", type=float, default=e["s"], help="AS, pivot S on AD (m)")
    p.add_argument("--beta", type=float, default=None,
                   help="straight-ahead angle beta (deg); default eq. (6) if a = b")
    p.add_argument("--open", action="store_true",
                   help="uncrossed four-bar (a3 = +c); default crossed (a3 = -c)")
    p.add_argument("--root", choices=["short", "long"], default="short",
                   help="lambda root: short = larger lambda (paper), long = smaller")
    p.add_argument("--phi1", type=float, nargs=2, metavar=("LO", "HI"),
                   default=list(STEERING_RANGE_DEG),
                   help="steering range of phi1 (deg)")
    p.add_argument("--from-fourbar", metavar="FILE", default=None,
                   help="JSON of 'kinsym fourbar --json' (FILE or '-' for stdin)")
    p.add_argument("--index", type=int, default=None,
                   help="critical point index in that JSON (dimensionless); "
                   "default its global_minimum")
    p.add_argument("--json", action="store_true", help="print JSON (no units change)")
    p.set_defaults(run=run)


def _text(out: dict) -> str:
    L = [f"focal six-bar, s = {out['s']:.4f} m",
         "lambda roots: " + ", ".join(f"{x:.4f}" for x in out["lambda"])
         + f"  (chosen {out['lambda_chosen']:.4f})"]
    L.append("m n p q r (m): " + " ".join(f"{out[k]:.4f}" for k in "mnpqr"))
    tq = out["transmission_quality"]
    L.append(f"Q_l = {tq['Q_l']:.4f}, Q_r = {tq['Q_r']:.4f}")
    L.append(f"max IO deviation vs four-bar: {out['max_io_deviation_deg']:.2e} deg")
    return "\n".join(L)


def run(args) -> dict | str:
    if args.index is not None and args.from_fourbar is None:
        raise InputError(f"--index={args.index} needs --from-fourbar; allowed: both")
    if args.from_fourbar is not None:
        try:
            if args.from_fourbar == "-":
                obj = json.load(sys.stdin)
            else:
                with open(args.from_fourbar) as fh:
                    obj = json.load(fh)
        except OSError as exc:
            raise InputError(f"--from-fourbar={args.from_fourbar!r}: {exc.strerror}; "
                             "allowed: a readable JSON file or '-'") from None
        except json.JSONDecodeError as exc:
            raise InputError(f"--from-fourbar={args.from_fourbar!r} is not JSON "
                             f"({exc.msg}); allowed: 'kinsym fourbar --json' output"
                             ) from None
        fb = fourbar_from_json(obj, args.index)
        rng = obj.get("phi1_deg", args.phi1) if isinstance(obj, dict) else args.phi1
        out = summarize(synthesize(fb, args.s, root=args.root), tuple(rng))
        out["source"] = {"index": args.index if args.index is not None
                         else obj.get("global_minimum")}
    else:
        out = focal(args.a, args.b, args.c, args.d, args.s, beta_deg=args.beta,
                    crossed=not args.open, root=args.root, phi1_deg=tuple(args.phi1))
    return out if args.json else _text(out)
