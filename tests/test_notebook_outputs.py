"""Committed notebook outputs: a kernelspec every Jupyter has (python3),
outputs nbval can check, a modest size, test markers kept out of the reader's
view (cell tags), animations a code host renders, and a staleness check
(``make test``'s non-lax nbval run with notebooks/nbval_sanitize.cfg and the
comparison of notebooks/conftest.py) that fails when a committed output goes
stale and passes when the floats move by an ulp."""

from __future__ import annotations

import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from kinsym.plotting.manifest import MIME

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


@pytest.mark.parametrize("path", ALL, ids=lambda p: p.name)
def test_committed_outputs_hold_no_warning_of_the_machine_that_ran_them(path):
    """A stream written by a kinsym warning (a kernel not built there, a
    cache repaired there) or naming a path outside the repository describes
    the machine that executed the notebook, not the code: on a clean build it
    is missing and nbval fails."""
    nb = json.loads(path.read_text(encoding="utf-8"))
    for i, cell in enumerate(c for c in nb["cells"] if c["cell_type"] == "code"):
        for out in cell.get("outputs", []):
            if out.get("output_type") != "stream":
                continue
            text = "".join(out.get("text", ""))
            assert "NoCompiledKernel" not in text, (path.name, i)
            assert not re.search(r"/work/|/home/|/tmp/|site-packages", text), \
                (path.name, i, text[:200])


# nbval compares every output type but image/png; an animation's GIF bytes
# differ between machines, so its data URI is masked by the sanitize file and
# what it draws is compared through its manifest. Test markers are cell tags
# (nbval reads them from the metadata), never comments the reader sees.
TAGS = {"nbval-ignore-output", "nbval-skip", "nbval-check-output",
        "nbval-raises-exception", "raises-exception"}


@pytest.mark.parametrize("path", ALL, ids=lambda p: p.name)
def test_machine_dependent_outputs_are_masked_and_markers_are_tags(path):
    from nbval.plugin import find_comment_markers, get_sanitize_patterns

    pats = get_sanitize_patterns(SANITIZE.read_text())

    def clean(s: str) -> str:
        for regex, repl in pats:
            s = re.sub(regex, repl, s)
        return s

    for cell in json.loads(path.read_text(encoding="utf-8"))["cells"]:
        src = "".join(cell["source"])
        if cell["cell_type"] != "code":
            assert "NBVAL" not in src and "nbval" not in src.lower()
            continue
        assert not list(find_comment_markers(src)), src[:80]
        assert set(cell["metadata"].get("tags", [])) <= TAGS | {"hide-input"}
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            assert "image/gif" not in data, "an image/gif output shows as text"
            html = "".join(data.get("text/html", ""))
            if "data:image/gif" in html:
                other = re.sub(r"base64,[A-Za-z0-9+/=]+", "base64,AAAA", html)
                assert clean(html) == clean(other)  # the bytes are not compared


def test_the_widget_cell_is_skipped_by_tag():
    nb = json.loads((NOTEBOOKS / "07-explorer.ipynb").read_text(encoding="utf-8"))
    (cell,) = [c for c in nb["cells"] if "make_widgets()" in "".join(c["source"])]
    assert cell["metadata"]["tags"] == ["nbval-skip"]
    from nbval.plugin import find_metadata_tags

    assert dict(find_metadata_tags(cell["metadata"])) == {"skip": True}


@pytest.mark.parametrize("name", ["04-focal-six-bar.ipynb",
                                  "06-beyond-the-paper.ipynb"])
def test_nbconvert_html_shows_the_animation(name):
    """What nbconvert (and a code host) renders: the GIF as an <img>."""
    import nbformat
    from nbconvert import HTMLExporter

    nb = nbformat.read(NOTEBOOKS / name, as_version=4)
    html, _ = HTMLExporter(template_name="classic").from_notebook_node(nb)
    assert re.search(r'<img [^>]*src="data:image/gif;base64,[A-Za-z0-9+/]', html)
    assert "IPython.core.display.Image object" not in html
    assert "NBVAL" not in html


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
    assert clean('<img src="data:image/gif;base64,R0lGODlh+/9="/>') == \
        clean('<img src="data:image/gif;base64,R0lGODlhAAA="/>')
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


def _nbval(nb: Path | list[Path], **env_extra) -> subprocess.CompletedProcess:
    """nbval as ``make test`` runs it: on a probe notebook in its own folder
    (``nb`` a path), or on the repository's notebooks (``nb`` a list)."""
    env = {**os.environ, "MPLBACKEND": "module://matplotlib_inline.backend_inline",
           "PYTHONPATH": os.pathsep.join(
               [str(REPO), *filter(None, [os.environ.get("PYTHONPATH")])]),
           **env_extra}
    if isinstance(nb, Path):
        where = ["--rootdir", str(nb.parent), "-c", str(nb.parent / "pytest.ini"),
                 str(nb)]
        cwd = nb.parent
    else:
        where, cwd = [str(p) for p in nb], REPO
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
         "--nbval", "--nbval-current-env", "--nbval-sanitize-with", str(SANITIZE),
         *where], capture_output=True, text=True, env=env, cwd=cwd, timeout=900)


@pytest.mark.slow
def test_staleness_check_passes_fresh_outputs_and_fails_a_changed_number(tmp_path):
    """``scripts/notebooks.py`` executes (on this environment, kernelspec
    python3); nbval (with the notebooks' conftest and sanitize file) passes; a
    printed number moved by one unit in its last place still passes (the
    stated tolerance); moved by five units, or a changed word, fails."""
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
        nbformat.v4.new_code_cell(
            "from kinsym.plotting.fourbar import plot_fourbar\n"
            "plot_fourbar(1.2293, 1.9231, 0.0);"),
        nbformat.v4.new_code_cell("object()"),
        nbformat.v4.new_code_cell("print(f'{np.finfo(float).eps * 0.3:.2e}')"),
    ]
    path = tmp_path / "probe.ipynb"
    nbformat.write(nb, path)
    run = subprocess.run([sys.executable, str(SCRIPT), str(path)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
    data = json.loads(path.read_text())
    assert data["metadata"]["kernelspec"] == {
        "display_name": "Python 3", "language": "python", "name": "python3"}
    cells = data["cells"]
    assert all(c["execution_count"] for c in cells)
    assert any("image/png" in o.get("data", {}) and MIME in o["data"]
               for o in cells[2]["outputs"])
    assert all("text/plain" not in o.get("data", {}) or
               "Line2D" not in "".join(o["data"]["text/plain"])
               for o in cells[2]["outputs"])  # ';' silenced the value

    ok = _nbval(path)
    assert ok.returncode == 0, ok.stdout[-3000:]

    text = "".join(cells[1]["outputs"][0]["text"])
    m = re.search(r"y = (\d+\.\d{6})", text)
    assert m

    def moved(units: int) -> str:
        v = round(float(m.group(1)) + units * 1e-6, 6)
        return text.replace(m.group(1), f"{v:.6f}", 1)

    def check(new_text: str) -> subprocess.CompletedProcess:
        cells[1]["outputs"][0]["text"] = new_text
        path.write_text(json.dumps(data, indent=1) + "\n")
        return _nbval(path)

    one = check(moved(1))
    assert one.returncode == 0, one.stdout[-3000:]
    for stale in (moved(5), text.replace("root y", "root x", 1)):
        bad = check(stale)
        assert bad.returncode != 0
        assert "Cell outputs differ" in re.sub(r"\x1b\[[0-9;]*m", "", bad.stdout)
    cells[1]["outputs"][0]["text"] = text

    # a committed picture whose label is no longer what the code draws
    (fig_out,) = [o for o in cells[2]["outputs"] if MIME in o.get("data", {})]
    axes = fig_out["data"][MIME]["axes"]
    axes[0]["xlabel"] = axes[0]["xlabel"].replace("[", "(")
    path.write_text(json.dumps(data, indent=1) + "\n")
    bad = _nbval(path)
    assert bad.returncode != 0
    assert "no longer matches what the code draws" in bad.stdout


# one ulp on every numpy and math sin/cos result: what moving to a CPU with
# other SIMD paths (AVX-512 against AVX2) does to the floats
NUDGE = """
import math
import numpy as np


def _nudged(f, after):
    def g(*args, **kwargs):
        return after(f(*args, **kwargs))
    g.__name__, g.__doc__ = f.__name__, f.__doc__
    return g


for _name in ("sin", "cos"):
    setattr(np, _name, _nudged(getattr(np, _name),
                               lambda r: np.nextafter(r, np.inf)))
    setattr(math, _name, _nudged(getattr(math, _name),
                                 lambda r: math.nextafter(r, math.inf)))
print("nudged")
"""


@pytest.mark.slow
def test_committed_outputs_hold_when_sin_and_cos_move_by_one_ulp(tmp_path):
    """The notebooks whose outputs once depended on the last bits (Sec. 4's
    optimizer, the certificate's root intervals, a -0.00) pass the output check
    in a kernel whose sin and cos are all one ulp off; a probe notebook shows
    that the floats did move."""
    import nbformat

    startup = tmp_path / "ipython" / "profile_default" / "startup"
    startup.mkdir(parents=True)
    (startup / "00-nudge.py").write_text(NUDGE)
    probe_dir = tmp_path / "probe"
    probe_dir.mkdir()
    shutil.copy(NOTEBOOKS / "conftest.py", probe_dir / "conftest.py")
    (probe_dir / "pytest.ini").write_text("[pytest]\n")
    nb = nbformat.v4.new_notebook()
    cell = nbformat.v4.new_code_cell("import numpy as np\nprint(np.sin(0.5).hex())")
    cell.execution_count = 1
    cell.outputs = [nbformat.v4.new_output("stream", name="stdout",
                                           text=float(np.sin(0.5)).hex() + "\n")]
    nb.cells = [cell]
    nbformat.write(nb, probe_dir / "probe.ipynb")
    env = {"IPYTHONDIR": str(tmp_path / "ipython")}
    moved_run = _nbval(probe_dir / "probe.ipynb", **env)
    assert moved_run.returncode != 0, "the nudge did not reach the kernel"
    names = ["05-spherical-drive.ipynb", "06-beyond-the-paper.ipynb"]
    run = _nbval([NOTEBOOKS / n for n in names], **env)
    assert run.returncode == 0, run.stdout[-4000:]
