"""``make notebooks``: execute the notebooks in place, in this environment.

Every ``notebooks/NN-*.ipynb`` is run top to bottom (kernel cwd = its folder)
on an IPython kernel of the Python running this script (as nbval's
``--nbval-current-env`` does) and written back with its outputs, so a code
host shows the tables and the figures. Each notebook names the kernel every
Jupyter has, ``python3`` ("Python 3"); opened from this environment's Jupyter
(``make lab``) that is this environment. Figures are inline PNGs at the house
style's modest size (``figure.dpi`` 100), each with its manifest
(:mod:`kinsym.plotting.manifest`); a notebook over ``--max-kb`` fails the run.

    python scripts/notebooks.py                 # execute all, in place
    python scripts/notebooks.py notebooks/02-*.ipynb
    python scripts/notebooks.py --kernelspec-only   # metadata only, no run
    python scripts/notebooks.py --check         # kernelspec, counts, sizes

``make test`` then checks with nbval (non-lax, sanitized by
``notebooks/nbval_sanitize.cfg``) that the committed text outputs are what the
current code prints. Exit codes: 0 ok, 1 a notebook failed, 2 bad arguments.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
NOTEBOOKS = REPO / "notebooks"
KERNEL = "python3"
KERNELSPEC = {"display_name": "Python 3", "language": "python", "name": KERNEL}
INLINE = "module://matplotlib_inline.backend_inline"
MAX_KB = 400  # per notebook, outputs included
CELL_TIMEOUT = 600  # s
_MARKER = re.compile(r"^#\s*(?:NBVAL|PYTEST_VALIDATE)_[A-Z_]+$")


def find(paths: list[str]) -> list[Path]:
    """The notebooks named (default: every NN-*.ipynb in notebooks/)."""
    if not paths:
        from kinsym.report.reproduce import find_notebooks

        return find_notebooks(NOTEBOOKS)
    out = []
    for p in map(Path, paths):
        if p.suffix != ".ipynb" or not p.is_file():
            raise BadInput(f"notebooks.py: notebook={str(p)!r} is not an .ipynb "
                           "file; allowed: paths of existing notebooks")
        out.append(p)
    return out


class BadInput(ValueError):
    """A bad command-line argument: one line on stderr, exit code 2."""


def read(path: Path):
    import nbformat

    return nbformat.read(path, as_version=4)


def write(nb, path: Path) -> None:
    """nbformat's layout (indent 1) plus the final newline the repo keeps."""
    import nbformat

    text = nbformat.writes(nb) + "\n"
    path.write_text(text, encoding="utf-8")


def set_kernelspec(nb) -> bool:
    """Point ``nb`` at the python3 kernel; True if anything changed."""
    before = dict(nb.metadata.get("kernelspec", {}))
    nb.metadata["kernelspec"] = dict(KERNELSPEC)
    nb.metadata.setdefault("language_info", {"name": "python"})
    return before != KERNELSPEC


def _before_write(nb) -> None:
    set_kernelspec(nb)  # nbclient writes the kernel's own spec back
    _drop_widget_views(nb)
    _shrink_images(nb)


def execute(path: Path, *, timeout: int = CELL_TIMEOUT):
    """Run ``path`` on a python3 kernel (jupyter_client starts it on this very
    interpreter) and write it back with outputs, through kinsym's one runner
    (:func:`kinsym.report.reproduce.run_notebook`). Returns its NotebookRun; a
    failed run leaves the notebook as it was."""
    from kinsym.report.reproduce import run_notebook

    return run_notebook(path, path, None, in_place=True, kernel=KERNEL,
                        timeout=timeout,
                        env={"MPLBACKEND": INLINE, "KINSYM_SAVE_FIGS": None,
                             "PYTHONHASHSEED": os.environ.get("PYTHONHASHSEED",
                                                              "0"),
                             # this environment's python3 spec over a user one
                             "JUPYTER_PREFER_ENV_PATH": "1"},
                        record_timing=False, before_write=_before_write,
                        write=write, progress=lambda *a, **k: None)


def shrink_png(raw: bytes) -> bytes:
    """The same picture as a 256-colour palette PNG when that is smaller (plots
    have few colours; about half the bytes, no visible change)."""
    import io

    from PIL import Image

    with Image.open(io.BytesIO(raw)) as im:
        im.load()
        dpi = im.info.get("dpi")
        if im.mode == "RGBA" and im.getchannel("A").getextrema()[0] < 255:
            pal = im.quantize(colors=256, method=Image.Quantize.FASTOCTREE,
                              dither=Image.Dither.NONE)
        else:
            pal = im.convert("RGB").quantize(colors=256, dither=Image.Dither.NONE,
                                             method=Image.Quantize.MEDIANCUT)
        buf = io.BytesIO()
        pal.save(buf, "PNG", optimize=True, **({"dpi": dpi} if dpi else {}))
    return buf.getvalue() if buf.tell() < len(raw) else raw


def _shrink_images(nb) -> None:
    import base64

    for cell in nb.cells:
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if "image/png" in data:
                raw = base64.b64decode(data["image/png"])
                data["image/png"] = base64.b64encode(shrink_png(raw)).decode()


def _drop_widget_views(nb) -> None:
    """Widget views cannot render without a live kernel, so a code host would
    show an error: drop them and the stored widget state (the Output widget's
    frames would double the file), keep the cells' other outputs."""
    view = "application/vnd.jupyter.widget-view+json"
    nb.metadata.pop("widgets", None)
    for cell in nb.cells:
        if cell.cell_type == "code":
            cell.outputs = [o for o in cell.outputs
                            if view not in o.get("data", {})]


def problems(path: Path, max_kb: float = MAX_KB) -> list[str]:
    """What would break the staleness check or bloat the repository."""
    nb = read(path)
    out = []
    if nb.metadata.get("kernelspec", {}).get("name") != KERNEL:
        out.append(f"{path.name}: kernelspec is not {KERNEL!r} (fix: python "
                   "scripts/notebooks.py --kernelspec-only)")
    code = [c for c in nb.cells if c.cell_type == "code"]
    for i, c in enumerate(code):
        marks = [ln.strip() for ln in c.source.splitlines()
                 if _MARKER.match(ln.strip())]
        if marks:
            out.append(f"{path.name}: code cell {i} shows the test marker "
                       f"{marks[0]!r} to the reader (use the cell tag "
                       f"{marks[0].lstrip('# ').lower().replace('_', '-')!r})")
        if any("image/gif" in o.get("data", {}) for o in c.get("outputs", [])):
            out.append(f"{path.name}: code cell {i} has an image/gif output, "
                       "which nbconvert and code hosts do not render (display "
                       "kinsym.plotting.animation.Animation instead)")
    for i, c in enumerate(code):
        if c.outputs and c.execution_count is None:
            out.append(f"{path.name}: code cell {i} has outputs but no "
                       "execution_count (nbval fails such a cell; fix: make "
                       "notebooks)")
    counts = [c.execution_count for c in code if c.execution_count is not None]
    if counts and len(counts) != len(code):
        out.append(f"{path.name}: {len(code) - len(counts)} of {len(code)} code "
                   "cells unexecuted in an executed notebook (fix: make notebooks)")
    kb = path.stat().st_size / 1024
    if kb > max_kb:
        out.append(f"{path.name}: {kb:.0f} KB > {max_kb:.0f} KB (smaller figures)")
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="notebooks.py", description=__doc__.split(
        "\n\n")[0])
    ap.add_argument("notebooks", nargs="*", help="default: notebooks/NN-*.ipynb")
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--kernelspec-only", action="store_true",
                      help="only set the kernelspec, run nothing")
    mode.add_argument("--check", action="store_true",
                      help="only check kernelspec, execution counts and sizes")
    ap.add_argument("--max-kb", type=float, default=MAX_KB,
                    help=f"largest allowed notebook in KB (default {MAX_KB})")
    ap.add_argument("--timeout", type=int, default=CELL_TIMEOUT,
                    help=f"seconds per cell (default {CELL_TIMEOUT})")
    args = ap.parse_args(argv)
    if args.max_kb <= 0 or args.timeout <= 0:
        ap.error(f"--max-kb={args.max_kb} / --timeout={args.timeout}: both must "
                 "be > 0")
    try:
        paths = find(args.notebooks)
    except BadInput as exc:
        print(exc, file=sys.stderr)
        return 2
    if args.kernelspec_only:
        for p in paths:
            nb = read(p)
            if set_kernelspec(nb):
                write(nb, p)
                print(f"{p.name}: kernelspec -> {KERNEL}")
        return 0
    if not args.check:
        # the kernel inherits (execute's env): inline figures, a fixed hash
        # seed, and no figure files written into the repository
        failed = 0
        for p in paths:
            run = execute(p, timeout=args.timeout)
            if not run.ok:  # one line per failing notebook, then go on
                failed += 1
                print(f"FAILED {run.error}")
                continue
            print(f"{p.name}: executed in {run.seconds:.1f} s, "
                  f"{p.stat().st_size / 1024:.0f} KB")
        if failed:
            return 1
    found = [m for p in paths for m in problems(p, args.max_kb)]
    for m in found:
        print(m)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
