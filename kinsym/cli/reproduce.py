"""``kinsym reproduce``: run every notebook and write build/REPORT.md (.html)."""

from __future__ import annotations

import sys

from kinsym.cli.help import add_out, subcommand
from kinsym.errors import require_extra
from kinsym.export import check_out_dir

__all__ = ["register", "run"]


def register(subparsers) -> None:
    p = subcommand(
        subparsers, "reproduce",
        help="execute the notebooks and write the reproduction report",
        description="Execute notebooks/NN-*.ipynb in order (copies in OUT/notebooks, "
        "figures in OUT/figures) and write OUT/REPORT.md and OUT/REPORT.html: every "
        "paper number side by side with kinsym's, errata, differences and their "
        "explanations, then the executed notebooks as its chapters. Exit code 1 "
        "if a notebook fails.")
    add_out(p, "output folder for notebooks/, figures/ and REPORT.md (a path)",
            default="build", atomic=False)
    p.add_argument("--notebooks", default="notebooks", metavar="DIR",
                   help="folder with the NN-*.ipynb notebooks (a path)")
    p.add_argument("--report-only", action="store_true",
                   help="skip notebook execution; build the report from OUT/"
                   "notebooks of an earlier run, else from the committed "
                   "(executed) notebooks (no units)")
    p.set_defaults(run=run)


# what kinsym reproduce imports beyond the required packages (kinsym[notebooks])
NOTEBOOK_MODULES = ("nbformat", "nbclient", "ipykernel")
REPORT_MODULES = ("nbformat", "nbconvert", "markdown")


def run(args) -> str:
    needed = REPORT_MODULES if args.report_only else (*NOTEBOOK_MODULES,
                                                      *REPORT_MODULES)
    require_extra("kinsym reproduce", "notebooks", *needed)  # one line, exit 2
    check_out_dir("--out", args.out)
    from kinsym.report.reproduce import reproduce

    res = reproduce(args.out, args.notebooks, report_only=args.report_only,
                    progress=lambda *a, **k: print(*a, **k, file=sys.stderr))
    if not res.ok:  # the summary is the whole answer; the exit code says it failed
        print(res.summary())
        raise SystemExit(1)
    return res.summary()
