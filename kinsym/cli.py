"""``kinsym`` command line: one subcommand per capability.

Bad input prints one line on stderr and exits 2, never a traceback.
Each subcommand lives beside its capability and registers itself here.
"""

from __future__ import annotations

import argparse
import importlib
import json
import math
import os
import re
import sys
from collections.abc import Sequence

from kinsym.errors import InputError, NumericalError

# name -> module exposing register(subparsers) and run(args) -> dict | str
SUBCOMMANDS = {
    "fourbar": "kinsym.fourbar.cli",
    "focal": "kinsym.focal.cli",
    "spherical": "kinsym.spherical.cli",
    "design": "kinsym.design.cli",
    "chart": "kinsym.charts.cli",
    "reproduce": "kinsym.report.cli",
}


class _Parser(argparse.ArgumentParser):
    """argparse that reports usage errors as one line and exit code 2."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # read -1e-3 as a number, not as an option (argparse only knows -1, -.5)
        self._negative_number_matcher = re.compile(
            r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|nan)$", re.IGNORECASE)

    def error(self, message: str):  # noqa: D401
        one_line = " ".join(message.split())  # arguments may hold newlines
        self.exit(2, f"kinsym: error: {one_line}\n")


def _modules(only: str | None = None) -> dict:
    mods = {}
    for name, path in SUBCOMMANDS.items():
        if only is not None and name != only:
            continue
        try:
            mods[name] = importlib.import_module(path)
        except ModuleNotFoundError as exc:
            # skip only a subcommand whose package is absent, never hide a
            # real import failure inside an existing module
            if not (exc.name and (path == exc.name or path.startswith(exc.name + "."))):
                raise
    return mods


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The full parser, or (``only``) one subcommand's: a broken or slow module
    of another subcommand then cannot affect it."""
    parser = _Parser(
        prog="kinsym",
        description="Kinematic synthesis of steering mechanisms (Yao & Angeles).",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for mod in _modules(only).values():
        mod.register(sub)
    return parser


def _check_no_nan(obj, where: str = "result") -> None:
    """Refuse to print NaN or inf anywhere in a result."""
    if isinstance(obj, float) and not math.isfinite(obj):
        raise NumericalError(f"{where} is not finite ({obj}); refusing to print it")
    if isinstance(obj, dict):
        for k, v in obj.items():
            _check_no_nan(v, f"{where}.{k}")
    elif isinstance(obj, (list, tuple)):
        for i, v in enumerate(obj):
            _check_no_nan(v, f"{where}[{i}]")


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    only = argv[0] if argv and argv[0] in SUBCOMMANDS else None
    parser = build_parser(only)
    args = parser.parse_args(argv)
    try:
        out = args.run(args)
        if isinstance(out, dict):
            _check_no_nan(out)
            out = json.dumps(out, indent=2)
        elif re.search(r"(?<![A-Za-z_])(nan|inf)(?![A-Za-z_])", str(out), re.I):
            raise NumericalError("the result holds a non-finite number; refusing "
                                 "to print it")
    except InputError as exc:
        print(f"kinsym {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except NumericalError as exc:
        print(f"kinsym {args.command}: numerical error: {exc}", file=sys.stderr)
        return 2
    except Exception as exc:  # a bug, not bad input: still one line, exit 1
        msg = str(exc).splitlines()[0] if str(exc) else ""
        print(f"kinsym {args.command}: internal error: {type(exc).__name__}: {msg} "
              "(please report)", file=sys.stderr)
        return 1
    try:
        print(out)
        sys.stdout.flush()
    except BrokenPipeError:  # e.g. piped into head: not an error
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
