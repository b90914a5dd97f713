"""Figure manifests: what a picture says and draws, compared instead of pixels.

- docs/figures.json holds the manifest of every README picture in docs/; each
  is redrawn from the same inputs and compared, so a committed picture that no
  longer matches what the code draws fails here;
- the comparison ignores float noise (a few ulps) and catches a changed label
  or a moved curve;
- in IPython every displayed figure carries its manifest; an animation shows
  as an inline <img> with its first frame's manifest.
"""

from __future__ import annotations

import base64
import copy
import importlib.util
import io
import json
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from kinsym.plotting.manifest import (  # noqa: E402
    KIND,
    MIME,
    figure_manifest,
    manifest_problems,
)

REPO = Path(__file__).resolve().parents[1]
DOCS = REPO / "docs"


def _script():
    spec = importlib.util.spec_from_file_location(
        "kinsym_docs_figures", REPO / "scripts" / "docs_figures.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _figure(y, label="structural error [deg]", legend="#0 minimum, beta = 70.92"):
    fig, ax = plt.subplots()
    x = np.linspace(-40, 31.1918, 1001)
    ax.plot(x, y, label=legend)
    ax.set_xlabel("phi1 [deg]")
    ax.set_ylabel(label)
    ax.set_title("structural error, rho = 0.46")
    ax.legend()
    m = figure_manifest(fig)
    plt.close(fig)
    return m


def test_manifest_ignores_ulps_and_sees_labels_and_data():
    x = np.linspace(-40, 31.1918, 1001)
    y = 0.01 * np.sin(np.radians(4 * x)) * np.cos(np.radians(x))
    base = _figure(y)
    assert base["kind"] == KIND
    nudged = y.copy()
    for _ in range(4):  # 4 ulps, more than two CPUs' sin/cos differ by
        nudged = np.nextafter(nudged, np.inf)
    assert manifest_problems(base, _figure(nudged)) == []
    assert manifest_problems(base, _figure(y, legend="#0 minimum, beta = 70.93")) \
        == []  # a printed decimal may move by one unit in its last place
    assert manifest_problems(base, _figure(y, label="structural error (deg)"))
    assert manifest_problems(base, _figure(y, legend="#1 minimum, beta = 70.92"))
    assert manifest_problems(base, _figure(1.02 * y))  # the curve moved
    assert manifest_problems(base, _figure(y[::-1]))


def test_manifest_records_meshes_contours_and_colorbars():
    from kinsym.charts import design_chart
    from kinsym.plotting.charts import plot_design_chart

    chart = design_chart(np.linspace(0.3, 0.8, 6), np.linspace(30.0, 50.0, 5), n=20)
    fig, _ = plot_design_chart(chart, "max_err")
    m = figure_manifest(fig)
    plt.close(fig)
    main, bar = m["axes"]
    assert bar.get("colorbar") and bar["ylabel"] == main["title"].split(",")[0]
    kinds = {next(iter(c)) for c in main["collections"]}
    assert {"mesh", "contour"} <= kinds
    json.dumps(m)  # JSON-ready


def test_committed_docs_pictures_match_what_the_code_draws():
    """docs/figures.json against a fresh drawing of every README picture; a
    mismatch means: run 'make figures'."""
    script = _script()
    committed = json.loads((DOCS / script.MANIFEST).read_text(encoding="utf-8"))
    assert set(committed) == set(script.FIGURES)
    on_disk = {p.name for p in DOCS.iterdir() if p.suffix in (".png", ".gif")}
    assert on_disk == set(script.FIGURES), "every picture in docs/ is drawn here"
    fresh = script.manifests()
    problems = {name: manifest_problems(committed[name]["manifest"], fresh[name])
                for name in script.FIGURES}
    assert all(not p for p in problems.values()), \
        {k: v[:5] for k, v in problems.items() if v}


def test_a_stale_picture_is_caught():
    committed = json.loads((DOCS / "figures.json").read_text(encoding="utf-8"))
    m = committed["design.png"]["manifest"]
    stale = copy.deepcopy(m)
    ax = next(a for a in stale["axes"] if "[mm]" in a["xlabel"])
    ax["xlabel"] = ax["xlabel"].replace("[mm]", "(mm)")
    assert any("xlabel" in p for p in manifest_problems(m, stale))
    stale = copy.deepcopy(m)
    stale["axes"][3]["legend"][0] = stale["axes"][3]["legend"][0].replace(
        "#0", "#1")
    assert manifest_problems(m, stale)


def test_docs_pictures_are_readable_and_small():
    from PIL import Image

    for name in ("design.png", "chart.png", "explorer.png"):
        with Image.open(DOCS / name) as im:
            assert round(im.info["dpi"][0]) >= 100, name
            assert im.width >= 600, name
        assert (DOCS / name).stat().st_size < 200_000, name
    assert (DOCS / "design.gif").stat().st_size < 400_000


def _tiny_gif(path: Path) -> Path:
    from PIL import Image

    frames = [Image.new("P", (8, 8), c) for c in (0, 1)]
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=100)
    return path


def test_animation_shows_as_inline_html_with_its_manifest(tmp_path):
    from kinsym.plotting.animation import Animation

    a = Animation(_tiny_gif(tmp_path / "probe.gif"), {"kind": KIND, "axes": []},
                  frames=2)
    bundle = a._repr_mimebundle_()
    assert bundle["text/html"].startswith('<img src="data:image/gif;base64,')
    data = bundle["text/html"].split("base64,")[1].split('"')[0]
    assert base64.b64decode(data) == (tmp_path / "probe.gif").read_bytes()
    assert bundle["text/plain"] == "animation probe.gif, 2 frames"
    assert bundle[MIME]["kind"] == KIND
    assert "image/gif" not in bundle  # nbconvert and code hosts would not show it


def test_linkage_animation_writes_the_gif_and_keeps_the_first_frame(tmp_path):
    from kinsym.focal import STEERING_RANGE_DEG, paper_example
    from kinsym.plotting.design import animate_linkage, linkage_animation

    sb = paper_example()
    path = tmp_path / "sub" / "motion.gif"
    anim = linkage_animation(sb, STEERING_RANGE_DEG, path, frames=3, dpi=20)
    assert anim.path == path and path.stat().st_size > 0 and anim.frames == 3
    sup = anim.manifest["suptitle"]
    assert "phi1 =   0.00 deg" in sup and "-0.00" not in sup
    assert [a["title"] for a in anim.manifest["axes"]] == [
        "four-bar: theoretical equivalent", "focal six-bar: built"]
    assert animate_linkage(sb, STEERING_RANGE_DEG, tmp_path / "b.gif", frames=2,
                           dpi=20) == tmp_path / "b.gif"


def test_displayed_figures_carry_their_manifest_in_ipython():
    pytest.importorskip("IPython")
    from IPython.core.interactiveshell import InteractiveShell

    from kinsym.plotting.manifest import register_ipython
    from kinsym.plotting.style import new_axes

    shell = InteractiveShell.instance()
    try:
        assert register_ipython()
        fig, ax = new_axes()
        ax.plot([0, 1], [0, math.pi], label="line")
        ax.set_xlabel("x [m]")
        data, _ = shell.display_formatter.format(fig)
        plt.close(fig)
        assert data[MIME]["axes"][0]["xlabel"] == "x [m]"
        assert data[MIME] == json.loads(json.dumps(data[MIME]))
    finally:
        InteractiveShell.clear_instance()


def test_notebook_figures_carry_manifests():
    """Every committed figure output of a notebook carries its manifest, which
    the notebooks' output check compares (notebooks/conftest.py)."""
    for path in sorted((REPO / "notebooks").glob("[0-9][0-9]-*.ipynb")):
        nb = json.loads(path.read_text(encoding="utf-8"))
        for cell in nb["cells"]:
            for out in cell.get("outputs", []):
                data = out.get("data", {})
                if "image/png" in data or "data:image/gif" in "".join(
                        data.get("text/html", "")):
                    assert MIME in data, (path.name, "".join(cell["source"])[:60])
                    assert data[MIME]["kind"] == KIND


def test_manifest_is_small_enough_to_commit():
    fig, ax = plt.subplots()
    for k in range(8):
        ax.plot(np.linspace(0, 1, 5000), np.linspace(0, 1, 5000) ** k)
    text = json.dumps(figure_manifest(fig))
    plt.close(fig)
    assert len(text) < 8_000
    buf = io.StringIO(text)
    assert json.load(buf)["kind"] == KIND
