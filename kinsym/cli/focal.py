"""``kinsym focal``: the focal six-bar equivalent of a four-bar (Sec. 3)."""

from __future__ import annotations

import math

from kinsym.cli.help import add_json, subcommand
from kinsym.errors import InputError
from kinsym.jsoninput import LongNumber, read_json

__all__ = ["register", "run"]

# the unit each ranged parameter is read in (added to range errors by the CLI)
UNITS = {"beta_deg": "in degrees", "phi1_deg": "in degrees", "phi1": "in degrees",
         **{k: "in metres" for k in "abcds"}}


def register(subparsers) -> None:
    p = subcommand(
        subparsers, "focal", help="focal six-bar equivalent of a four-bar (Sec. 3)",
        description="Synthesize the focal six-bar APFSDQF (eqs. 19a-20), simulate "
        "it against the four-bar and report transmission quality (eq. 30).")
    from kinsym.focal.synthesis import PAPER_EXAMPLE, STEERING_RANGE_DEG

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
                   default=None,
                   help="steering range of phi1 (deg); default: input.phi1_deg of "
                   "--from-fourbar, else " + " ".join(map(str, STEERING_RANGE_DEG)))
    p.add_argument("--from-fourbar", metavar="FILE", default=None,
                   help="JSON of 'kinsym fourbar --json' (FILE or '-' for stdin); "
                   "reads input.phi1_deg, input.rho, input.n and critical_points")
    p.add_argument("--index", type=int, default=None,
                   help="critical point index in that JSON (dimensionless); "
                   "default its global_minimum")
    add_json(p, "print JSON (no units change)")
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


_SCHEMA = "allowed: the output of 'kinsym fourbar --json'"
LENGTH_RANGE = (1e-6, 1e6)  # link lengths read from a document (m)


def _path(parts: tuple) -> str:
    out = ""
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else p)
    return out


def _at(doc, *parts):
    """doc[parts...], with an error naming the first missing or wrong step."""
    node = doc
    for i, p in enumerate(parts):
        where = _path(parts[:i]) or "the document"
        if isinstance(p, int):
            if not isinstance(node, list):
                raise InputError(f"{where} is {_kind(node)}, not a list; {_SCHEMA}")
            if not 0 <= p < len(node):
                raise InputError(f"{_path(parts[:i + 1])} does not exist ({where} "
                                 f"has {len(node)} entries); {_SCHEMA}")
        else:
            if not isinstance(node, dict):
                raise InputError(f"{where} is {_kind(node)}, not an object; "
                                 f"{_SCHEMA}")
            if p not in node:
                raise InputError(f"{_path(parts[:i + 1])} is missing; {_SCHEMA}")
        node = node[p]
    return node


def _kind(v) -> str:
    if isinstance(v, LongNumber):
        return repr(v)
    return {dict: "an object", list: "a list", str: "a string", bool: "a boolean",
            type(None): "null"}.get(type(v), "a number")


def _show(v) -> str:
    """A value for a message: short, one line, never the whole document."""
    if isinstance(v, LongNumber) or (isinstance(v, dict) and v):
        return _kind(v)
    if isinstance(v, list) and (len(v) > 4 or any(isinstance(e, (dict, list))
                                                  for e in v)):
        return f"a list of {len(v)} entries"
    text = repr(v)
    return text if len(text) <= 80 else text[:77] + "..."


def _real(doc, *parts) -> float:
    v = _at(doc, *parts)
    if isinstance(v, bool) or not isinstance(v, (int, float)) \
            or not math.isfinite(float(v)):
        raise InputError(f"{_path(parts)}={_show(v)} is not a finite number; "
                         f"{_SCHEMA}")
    return float(v)


def _from_fourbar(args) -> tuple[object, tuple[float, float], dict]:
    """The four-bar, the steering range and the provenance from the document.

    The steering range is ``input.phi1_deg`` (``--phi1`` overrides it; a
    document without ``input`` gets ``--phi1`` or the paper's range). The
    four-bar is ``critical_points[--index]``, default ``global_minimum``.
    """
    from kinsym.focal.api import fourbar_from_json
    from kinsym.focal.synthesis import STEERING_RANGE_DEG

    doc = read_json(args.from_fourbar)
    source: dict = {}
    if not isinstance(doc, dict) or "input" in doc:  # the four-bar's own record
        lo, hi = (_real(doc, "input", "phi1_deg", i) for i in (0, 1))
        if len(_at(doc, "input", "phi1_deg")) != 2 or not -90 < lo < hi < 90:
            raise InputError(f"input.phi1_deg={_show(_at(doc, 'input', 'phi1_deg'))} "
                             "is not a range [lo, hi] with -90 < lo < hi < 90; "
                             f"{_SCHEMA}")
        rho = _real(doc, "input", "rho")
        n = _at(doc, "input", "n")
        if rho <= 0:
            raise InputError(f"input.rho={rho!r} is not positive; {_SCHEMA}")
        if isinstance(n, bool) or not isinstance(n, int) or n < 2:
            raise InputError(f"input.n={_show(n)} is not an integer >= 2; {_SCHEMA}")
        source = {"rho": rho, "n": n, "phi1_deg": [lo, hi]}
    pts = _at(doc, "critical_points")
    if not isinstance(pts, list) or not pts:
        raise InputError(f"critical_points={_show(pts)} holds no critical point; "
                         f"{_SCHEMA}")
    if args.index is None:
        k = _at(doc, "global_minimum")
        if k is None:
            raise InputError("global_minimum=null: the four-bar has no assemblable "
                             "minimum; allowed: choose a point with --index")
        if isinstance(k, bool) or not isinstance(k, int) or not 0 <= k < len(pts):
            raise InputError(f"global_minimum={_show(k)} is not an index of "
                             f"critical_points (0..{len(pts) - 1}); {_SCHEMA}")
    else:
        k = args.index
        if not 0 <= k < len(pts):
            raise InputError(f"--index={k} is out of range; allowed: an integer in "
                             f"[0, {len(pts) - 1}] (critical_points has "
                             f"{len(pts)} entries)")
    cp = {key: _real(doc, "critical_points", k, key)
          for key in ("a1", "a2", "a3", "a4", "beta_deg")}
    for key in ("a1", "a2", "a3", "a4"):  # the four-bar's own bound on a1
        if not LENGTH_RANGE[0] <= abs(cp[key]) <= LENGTH_RANGE[1]:
            raise InputError(f"critical_points[{k}].{key}={cp[key]!r} is out of "
                             f"range; allowed: {LENGTH_RANGE[0]:g} <= |{key}| <= "
                             f"{LENGTH_RANGE[1]:g} (m)")
    try:
        fb = fourbar_from_json({"critical_points": [cp]}, 0)
    except InputError as exc:
        raise InputError(f"critical_points[{k}]: {exc}") from None
    if args.phi1 is not None:
        rng = tuple(args.phi1)
    else:
        rng = tuple(source.get("phi1_deg", STEERING_RANGE_DEG))
    return fb, rng, {"index": k, **source}


def run(args) -> dict | str:
    from kinsym.focal.api import focal, summarize
    from kinsym.focal.synthesis import STEERING_RANGE_DEG, synthesize

    if args.index is not None and args.from_fourbar is None:
        raise InputError(f"--index={args.index} needs --from-fourbar; allowed: both")
    if args.from_fourbar is not None:
        fb, rng, source = _from_fourbar(args)
        out = summarize(synthesize(fb, args.s, root=args.root), rng)
        out["source"] = source
    else:
        rng = STEERING_RANGE_DEG if args.phi1 is None else tuple(args.phi1)
        out = focal(args.a, args.b, args.c, args.d, args.s, beta_deg=args.beta,
                    crossed=not args.open, root=args.root, phi1_deg=rng)
    return out if args.json else _text(out)
