"""The house style, checked on every figure the plotting modules make: every
axes labelled, no overlapping or cut-off text, one colour per critical point,
200 dpi PNG plus SVG."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from kinsym.plotting import style  # noqa: E402


@pytest.fixture(scope="module")
def dudita():
    from kinsym.fourbar import synthesize

    return synthesize(0.46, phi1_deg=(-40, 31.1918), n=40, digits=None)


@pytest.fixture(scope="module")
def sixbar():
    from kinsym.focal import paper_example

    return paper_example()


@pytest.fixture(scope="module")
def drive():
    from kinsym import spherical as ks

    pairs = ks.io_pairs()
    return pairs, ks.synthesize(50, -80, pairs=pairs)


NAMES = ["fig01_steering_condition", "fig03_fourbar", "structural_errors",
         "fig02_octic", "design_error_landscape", "focal_linkage", "focal_extremes",
         "focal_general", "focal_strip", "focal_quality", "focal_io_deviation",
         "fig12_phi1_vs_kappa", "fig14_gamma_vs_theta", "fig15_error",
         "spherical_3d", "refine_errors"]


def _make(name, res, sb, drive):
    """The figure ``name`` as the report and the notebooks draw it."""
    from kinsym.focal import equilateral_example, io_check, quality_curve
    from kinsym.plotting import focal as F
    from kinsym.plotting import fourbar as B
    from kinsym.plotting import refine as R
    from kinsym.plotting import spherical as S

    pairs, t2 = drive
    if name == "fig01_steering_condition":
        return B.plot_steering_geometry(0.46, 25.0)[0]
    if name == "fig03_fourbar":  # as notebook 01 draws it
        fig, axes = plt.subplots(1, 2, figsize=(11, 4))
        B.plot_fourbar(1.2293, 1.9231, 0.0, ax=axes[0])
        B.plot_fourbar(1.2293, 1.9231, 25.0, ax=axes[1])
        return fig
    if name == "structural_errors":
        return B.plot_structural_errors(res)[0]
    if name == "fig02_octic":
        return B.plot_octic(res)[0]
    if name == "design_error_landscape":
        return B.plot_design_error(res)[0]
    if name == "focal_linkage":
        return F.plot_focal_linkage(sb, name=None)[0]
    if name == "focal_extremes":
        return F.plot_focal_extremes(sb, name=None)[0]
    if name == "focal_general":
        return F.plot_general_focal(equilateral_example(sb), name=None)[0]
    if name == "focal_strip":
        return F.plot_focal_strip(sb, name=None)[0]
    if name == "focal_quality":
        curve = quality_curve(sb.fourbar, np.linspace(0.05, 0.95, 13))
        return F.plot_quality_curve(curve, name=None)[0]
    if name == "focal_io_deviation":
        return F.plot_io_deviation(io_check(sb), name=None)[0]
    if name == "fig12_phi1_vs_kappa":
        return S.plot_curvature(name=None)[0]
    if name == "fig14_gamma_vs_theta":
        return S.plot_io(pairs, name=None)[0]
    if name == "fig15_error":
        return S.plot_error(t2, name=None, label="Table 2")[0]
    if name == "spherical_3d":
        L = t2.linkage
        return S.plot_linkage_3d(L, L.theta0 + np.radians([-40.0, 0.0, 40.0]),
                                 name=None)[0]
    cp = res.critical_points[res.global_minimum_index]
    return R.plot_refined_errors(0.46, (-40.0, 31.1918), [
        ("design optimum", cp.x, cp.y), ("nearby", cp.x * 1.01, cp.y)],
        name=None)[0]


@pytest.mark.parametrize("name", NAMES)
def test_every_axes_labelled_and_no_text_collides(name, dudita, sixbar, drive):
    fig = _make(name, dudita, sixbar, drive)
    try:
        assert style.figure_problems(fig) == []
        titles = [ax.get_title() for ax in fig.axes if ax.axison
                  and ax.get_label() != "<colorbar>"]
        assert all(t.strip() for t in titles), titles
    finally:
        plt.close(fig)


def test_figure_problems_sees_what_a_reader_would():
    fig, (a, b) = plt.subplots(1, 2, figsize=(4, 2))
    a.plot([0, 1], [0, 1])
    a.set_xlabel("x [m]")
    a.set_title("a very long title that runs into its neighbour " * 2)
    b.set_title("second title that also runs over " * 2)
    b.set_xlabel("x [m]")
    b.set_ylabel("y [m]")
    a.annotate("cut off", (1, 1), xytext=(40, 0), textcoords="offset points")
    problems = style.figure_problems(fig)
    plt.close(fig)
    assert any("no y label" in p for p in problems)
    assert any("overlaps" in p for p in problems)
    assert any("cut off" in p and "outside its axes" in p for p in problems)


def test_figure_problems_sees_crowded_tick_labels():
    fig, ax = plt.subplots(figsize=(2.0, 2.0))
    ax.set_xticks(np.linspace(0, 1, 15))
    ax.set_xticklabels([f"{v:.3f}" for v in np.linspace(0, 1, 15)])
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    problems = style.figure_problems(fig)
    plt.close(fig)
    assert any("overlaps" in p for p in problems)


def test_fit_title_wraps_then_shrinks_to_the_axes_width():
    fig, axes = plt.subplots(1, 2, figsize=(6, 3))
    text = ", ".join(f"quantity{i} = {i}.000 deg" for i in range(6))
    t = style.fit_title(axes[0], text)
    r = fig.canvas.get_renderer()
    assert "\n" in t.get_text()
    assert t.get_window_extent(r).width <= axes[0].get_window_extent(r).width
    assert t.get_text().replace("\n", ", ") == text  # nothing dropped
    short = style.fit_title(axes[1], "short")
    assert short.get_text() == "short"
    plt.close(fig)


def test_one_colour_per_critical_point_index(dudita):
    from kinsym.plotting.fourbar import plot_design_error, plot_structural_errors

    n = len(dudita.critical_points)
    sub = [i for i, c in enumerate(dudita.critical_points) if c.usable][1:]
    fig, ax = plot_structural_errors(dudita, indices=sub)
    got = [matplotlib.colors.to_hex(line.get_color()) for line in ax.get_lines()
           if line.get_label().startswith("#")]
    assert got == [style.cp_color(i).lower() for i in sub]
    plt.close(fig)
    fig, ax = plot_design_error(dudita)
    marks = [matplotlib.colors.to_hex(line.get_color()) for line in ax.get_lines()
             if line.get_label().startswith("#")]
    assert marks == [style.cp_color(i).lower() for i in range(n)]
    plt.close(fig)


def test_symbols_and_units_written_one_way():
    assert style.label("phi1", "deg") == r"$\varphi_1$ [deg]"
    assert style.label("theta", "deg") == r"$\vartheta$ [deg]"
    assert style.label("gamma", "deg") == r"$\gamma$ [deg]"
    assert style.label("structural error", "deg") == "structural error [deg]"


def test_io_deviation_is_a_log_plot_with_the_float64_floor(sixbar):
    from kinsym.focal import io_check
    from kinsym.plotting.focal import plot_io_deviation

    chk = io_check(sixbar)
    fig, ax = plot_io_deviation(chk, name=None)
    assert ax.get_yscale() == "log"
    floors = [line for line in ax.get_lines() if "float64" in line.get_label()]
    assert len(floors) == 1
    level = floors[0].get_ydata()[0]
    assert 0 < level < 1e-12
    lo, hi = ax.get_ylim()
    assert lo < level < hi and hi > chk.max_io_deviation_deg  # data and floor shown
    plt.close(fig)


def test_octic_roots_visible_on_a_signed_log_axis(dudita):
    from kinsym.plotting.fourbar import plot_octic

    fig, ax = plot_octic(dudita)
    assert ax.get_yscale() == "symlog"
    (curve,) = [line for line in ax.get_lines() if line.get_label() == "octic (16)"]
    t, v = curve.get_xdata(), curve.get_ydata()
    ys = sorted(c.y for c in dudita.critical_points)
    lin = ax.yaxis.get_transform().linthresh
    for a, b in zip(ys[:-1], ys[1:], strict=True):  # each bump leaves the linear band
        assert np.abs(v[(t > a) & (t < b)]).max() > 5 * lin
    plt.close(fig)


def test_save_writes_200_dpi_png_and_svg(tmp_path, monkeypatch):
    from PIL import Image

    monkeypatch.setenv("KINSYM_SAVE_FIGS", "1")
    monkeypatch.setenv("KINSYM_FIG_DIR", str(tmp_path))
    fig, ax = style.new_axes(figsize=(3.0, 2.0))
    ax.plot([0, 1], [0, 1])
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    paths = style.save(fig, "probe")
    plt.close(fig)
    assert [p.suffix for p in paths] == [".png", ".svg"]
    with Image.open(paths[0]) as im:
        dpi = im.info["dpi"]
        assert round(dpi[0]) == style.PNG_DPI
        assert im.width > 2.0 * style.PNG_DPI  # tight bbox trims only margins
    assert paths[1].read_text().lstrip().startswith("<?xml")


def test_save_is_off_unless_asked(tmp_path, monkeypatch):
    monkeypatch.delenv("KINSYM_SAVE_FIGS", raising=False)
    monkeypatch.setenv("KINSYM_FIG_DIR", str(tmp_path))
    fig, _ = style.new_axes()
    assert style.save(fig, "probe") == []
    plt.close(fig)
    assert not list(tmp_path.iterdir())


@pytest.fixture(scope="module")
def charts():
    from kinsym.charts import design_chart

    narrow = design_chart(np.linspace(0.3, 0.8, 11), np.linspace(30.0, 50.0, 11))
    wide = design_chart(np.linspace(0.1, 2.0, 20), np.linspace(20.0, 60.0, 21))
    return narrow, wide


@pytest.mark.parametrize("which", [0, 1])
@pytest.mark.parametrize("quantity", ["max_err", "beta", "a2", "rms_err"])
def test_design_chart_is_readable(charts, which, quantity):
    """Labelled, no contour label piled on another, a colour scale that does
    not saturate: log for a quantity spanning decades, else 2-98 percentile."""
    from matplotlib.colors import LogNorm

    from kinsym.plotting.charts import plot_design_chart

    chart = charts[which]
    fig, ax = plot_design_chart(chart, quantity)
    try:
        assert style.figure_problems(fig) == []
        mesh = ax.collections[0]
        v = np.ma.compressed(chart.quantity(quantity))
        if v.min() > 0 and v.max() / v.min() > 30:
            assert isinstance(mesh.norm, LogNorm)
        else:
            lo, hi = np.percentile(v, [2, 98])
            assert mesh.norm.vmin == pytest.approx(lo) and \
                mesh.norm.vmax == pytest.approx(hi)
        labels = [t for t in ax.texts if t.get_visible()]
        assert 1 <= len(labels) <= 20
    finally:
        plt.close(fig)


def test_wide_error_chart_is_logarithmic(charts):
    from matplotlib.colors import LogNorm

    from kinsym.plotting.charts import plot_design_chart

    fig, ax = plot_design_chart(charts[1], "max_err")
    assert isinstance(ax.collections[0].norm, LogNorm)
    plt.close(fig)
