"""The help format every ``kinsym`` subcommand shares, and the options that
several of them register alike (``--json``, ``--quiet``, ``--out``)."""

from __future__ import annotations

import argparse

__all__ = ["HelpFormatter", "add_json", "add_out", "add_quiet", "subcommand"]

#: what every all-or-nothing --out says (kinsym.export.atomic_folder)
ALL_OR_NOTHING = ("written all or nothing: the files appear together, or the "
                  "folder is left as it was")


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Show a default only where there is one to show (never "None"/"False")."""

    def _get_help_string(self, action):
        if action.required or action.default in (None, False, argparse.SUPPRESS):
            return action.help
        return super()._get_help_string(action)


def subcommand(sub, name: str, help: str, description: str) -> argparse.ArgumentParser:
    """The parser of subcommand ``name``, in the shared :class:`HelpFormatter`."""
    return sub.add_parser(name, help=help, description=description,
                          formatter_class=HelpFormatter)


def add_json(p: argparse.ArgumentParser, help: str = "print JSON") -> None:
    """``--json``: the answer as JSON on stdout instead of the text."""
    p.add_argument("--json", action="store_true", help=help)


def add_quiet(p: argparse.ArgumentParser) -> None:
    """``--quiet``: no progress bar (:mod:`kinsym.progress` shows one only on
    a terminal)."""
    p.add_argument("--quiet", action="store_true",
                   help="no progress bar (it is shown only on a terminal)")


def add_out(p: argparse.ArgumentParser, what: str, default: str | None = None,
            atomic: bool = True) -> None:
    """``--out DIR``: the folder ``what`` is written to; ``atomic`` adds that
    it is written all or nothing (checked before any work by the command)."""
    text = f"{what} ({ALL_OR_NOTHING})" if atomic else what
    p.add_argument("--out", default=default, metavar="DIR", help=text)
