"""Committed notebook outputs: the kinsym kernelspec, outputs nbval can check,
a modest size, and a staleness check (``make test``'s non-lax nbval run with
notebooks/nbval_sanitize.cfg) that fails when a committed output goes stale."""

from __future__ import annotations

import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
NOTEBOOKS = REPO / "notebooks"
SANITIZE = NOTEBOOKS / "nbval_sanitize.cfg"
SCRIPT = REPO / "scripts" / "notebooks.py"
ALL = sorted(NOTEBOOKS.glob("[0-9][0-9]-*.ipynb"))


def _script():
    spec = importlib.util.spec_from_file_location("kinsym_notebooks", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("path", ALL, ids=lambda p: p.name)
def test_notebook_is_on_the_kinsym_kernel_and_checkable(path):
    assert _script().problems(path) == []


# nbval compares every output type but image/png; a GIF is encoded
# differently on another machine (seen on a fresh clone), so its cell must not
# be compared.
UNSTABLE = ("image/gif",)


@pytest.mark.parametrize("path", ALL, ids=lambda p: p.name)
def test_cells_with_machine_dependent_outputs_are_not_compared(path):
    for cell in json.loads(path.read_text(encoding="utf-8"))["cells"]:
        mimes = {k for o in cell.get("outputs", []) for k in o.get("data", {})}
        if mimes & set(UNSTABLE):
            lines = [ln.strip() for ln in "".join(cell["source"]).splitlines()]
            assert "# NBVAL_IGNORE_OUTPUT" in lines, "".join(cell["source"])[:80]


def test_sanitize_file_replaces_only_volatile_parts():
    from nbval.plugin import get_sanitize_patterns

    pats = get_sanitize_patterns(SANITIZE.read_text())
    assert len(pats) >= 6

    def clean(s: str) -> str:
        for regex, repl in pats:
            s = re.sub(regex, repl, s)
        return s

    assert clean("<Figure size 640x400 with 2 Axes>") == \
        clean("<Figure size 1100x420 with 1 Axes>")
    assert clean("<object at 0x7f3a2c1b5d90>") == clean("<object at 0x55d0c0ffee00>")
    assert clean("max deviation 2.04e-13 deg") == clean("max deviation 8.8e-14 deg")
    assert clean("took 4.5 ms") == clean("took 12 ms")
    # results are still compared
    for a, b in (("beta = 70.9200 deg", "beta = 70.9201 deg"),
                 ("4 real roots", "3 real roots"), ("1.5e-3", "1.6e-3"),
                 ("s = 0.500 m", "s = 0.501 m")):
        assert clean(a) != clean(b)


def test_shrunk_png_is_the_same_size_picture():
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from PIL import Image

    fig, ax = plt.subplots(figsize=(3, 2), dpi=100)
    ax.plot([0, 1, 2], [0, 1, 0])
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    plt.close(fig)
    raw = buf.getvalue()
    small = _script().shrink_png(raw)
    assert len(small) <= len(raw)
    with Image.open(io.BytesIO(raw)) as a, Image.open(io.BytesIO(small)) as b:
        assert a.size == b.size


def _kinsym_kernel() -> bool:
    from jupyter_client.kernelspec import KernelSpecManager, NoSuchKernel

    try:
        KernelSpecManager().get_kernel_spec("kinsym")
    except NoSuchKernel:
        return False
    return True


def _nbval(nb: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "MPLBACKEND": "module://matplotlib_inline.backend_inline"}
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
         "--nbval", "--nbval-current-env", "--nbval-sanitize-with", str(SANITIZE),
         "--rootdir", str(nb.parent), "-c", str(nb.parent / "pytest.ini"),
         str(nb)], capture_output=True, text=True, env=env, cwd=nb.parent,
        timeout=300)


@pytest.mark.slow
def test_staleness_check_passes_fresh_outputs_and_fails_a_changed_number(tmp_path):
    """``scripts/notebooks.py`` executes; nbval (with the notebooks' conftest and
    sanitize file) passes; one printed digit changed in the committed output
    makes it fail."""
    if not _kinsym_kernel():
        pytest.skip("the kinsym kernel is not installed (make setup installs it)")
    import nbformat

    shutil.copy(NOTEBOOKS / "conftest.py", tmp_path / "conftest.py")
    (tmp_path / "pytest.ini").write_text("[pytest]\n")
    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_code_cell("import numpy as np\n"
                                  "import matplotlib.pyplot as plt"),
        nbformat.v4.new_code_cell(
            "roots = np.roots([1.0, -3.0, 1.0])\n"
            "for r in sorted(roots):\n"
            "    print(f'root y = {r:.6f}')"),
        nbformat.v4.new_code_cell("fig, ax = plt.subplots()\nax.plot([0, 1]);"),
        nbformat.v4.new_code_cell("object()"),
        nbformat.v4.new_code_cell("print(f'{np.finfo(float).eps * 0.3:.2e}')"),
    ]
    path = tmp_path / "probe.ipynb"
    nbformat.write(nb, path)
    run = subprocess.run([sys.executable, str(SCRIPT), str(path)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
    data = json.loads(path.read_text())
    assert data["metadata"]["kernelspec"]["name"] == "kinsym"
    cells = data["cells"]
    assert all(c["execution_count"] for c in cells)
    assert any("image/png" in o.get("data", {}) for o in cells[2]["outputs"])
    assert all("text/plain" not in o.get("data", {}) or
               "Line2D" not in "".join(o["data"]["text/plain"])
               for o in cells[2]["outputs"])  # ';' silenced the value

    ok = _nbval(path)
    assert ok.returncode == 0, ok.stdout[-3000:]

    text = "".join(cells[1]["outputs"][0]["text"])
    m = re.search(r"y = (\d+\.\d{6})", text)
    assert m
    last = m.group(1)[-1]
    stale = m.group(1)[:-1] + ("1" if last != "1" else "2")
    cells[1]["outputs"][0]["text"] = text.replace(m.group(1), stale, 1)
    path.write_text(json.dumps(data, indent=1) + "\n")
    bad = _nbval(path)
    assert bad.returncode != 0
    assert "Cell outputs differ" in re.sub(r"\x1b\[[0-9;]*m", "", bad.stdout)
