"""Interactive explorer: explore() state and the widget wiring."""

from __future__ import annotations

import contextlib
import io

import matplotlib.pyplot as plt
import pytest

from kinsym.errors import InputError
from kinsym.explorer import explore
from kinsym.fourbar import synthesize


@pytest.mark.parametrize("rho, lo, hi, n", [
    (0.46, -40.0, 31.1918, 40),  # Sec. 2.4.1
    (0.6, -61.0, 41.0, 40),  # Sec. 2.4.2 (Fahey & Huston)
    (0.3, -30.0, 26.2, 12),
])
def test_explore_is_consistent(rho, lo, hi, n):
    s = explore(rho, lo, hi, n)
    try:
        ref = synthesize(rho, (lo, hi), n, digits=None)
        assert (s.rho, s.lo_deg, s.hi_deg, s.n) == (rho, lo, hi, n)
        assert s.roots == sorted(s.roots) and len(s.roots) == len(
            {round(c.y, 9) for c in ref.critical_points})
        assert len(s.table) == 3 + len(ref.critical_points)
        assert s.global_minimum_index == ref.global_minimum_index
        if s.optimum is not None:
            star = s.table[2 + s.global_minimum_index]
            assert "*" in star and f"{s.optimum.beta_deg:.3f}" in star
            assert s.optimum.beta_deg == pytest.approx(
                ref.critical_points[ref.global_minimum_index].beta_deg, abs=1e-9)
            assert {"linkage", "errors", "octic"} <= set(s.figures)
            assert len(s.figures["linkage"].axes) == 2
        else:
            assert "linkage" not in s.figures and s.note
    finally:
        s.close()
    assert s.figures == {}


def test_explore_without_optimum_says_why():
    s = explore(0.1, -85.0, 79.3809722, 40)
    try:
        assert s.global_minimum_index is None and s.optimum is None
        assert "no assemblable minimum" in s.note and "linkage" not in s.figures
        assert "octic" in s.figures
    finally:
        s.close()


def test_explore_draw_false_and_bad_input():
    s = explore(0.46, -40.0, 31.1918, 40, draw=False)
    assert s.figures == {} and len(s.roots) == 4
    with pytest.raises(InputError, match="hi"):
        explore(0.46, -40.0, 80.0, 40)


def test_make_widgets_builds_and_redraws():
    pytest.importorskip("ipywidgets", reason="ipywidgets not installed")
    from kinsym.explorer import make_widgets

    open_before = len(plt.get_fignums())
    with contextlib.redirect_stdout(io.StringIO()) as out:
        ex = make_widgets()
        assert ex.history == [(0.46, -40.0, 31.1918, 40)]
        assert ex.last_state is not None and ex.last_state.global_minimum_index == 0
        ex.sliders["rho"].value = 0.6  # observer -> explore -> redraw
        assert ex.history[-1][0] == 0.6 and ex.last_state.rho == 0.6
        # hi follows acot(rho): acot(0.6) = 59.04 deg, less the margin
        assert ex.sliders["hi"].max == pytest.approx(59.0362 - 0.01, abs=1e-3)
        ex.sliders["lo"].value = -20.0
        assert ex.last_state.lo_deg == -20.0 and ex.last_error is None
    assert "steering four-bar: rho=0.6" in out.getvalue()
    assert len(plt.get_fignums()) == open_before  # redraw closes what it shows
    assert ex.box.children[-1] is ex.output


def test_widget_callback_reports_input_error():
    pytest.importorskip("ipywidgets", reason="ipywidgets not installed")
    from kinsym.explorer import make_widgets

    with contextlib.redirect_stdout(io.StringIO()) as out:
        ex = make_widgets(n=40)
        ex.sliders["n"].value = 3  # fine
        assert ex.last_error is None and ex.last_state.n == 3
        # an input the sliders cannot produce: the callback reports, not raises
        ex.sliders["lo"].value = -1.0
        ex.sliders["hi"].value = 1.0
        assert ex.last_state.hi_deg == 1.0
    assert "input error" not in out.getvalue()
    with contextlib.redirect_stdout(io.StringIO()) as out:
        ex2 = make_widgets(rho=0.46, hi=31.1918)
        ex2.sliders["hi"].max = 89.0
        ex2.sliders["hi"].value = 80.0  # beyond acot(0.46) = 65.3 deg
    assert ex2.last_error is not None and "hi" in ex2.last_error
    assert "input error:" in out.getvalue()


@pytest.mark.parametrize("rho, lo, hi", [(0.46, -40.0, 31.1918),
                                         (0.1, -85.0, 79.3809722)])
def test_static_panel_draws_what_the_widgets_show(rho, lo, hi):
    """The explorer's panel as one picture (for a code host): sliders at the
    state's values, the table, the linkage, the errors and the octic."""
    from kinsym.explorer.panel import plot_explorer
    from kinsym.plotting.manifest import figure_manifest
    from kinsym.plotting.style import figure_problems

    s = explore(rho, lo, hi, 40, draw=False)
    fig, axes = plot_explorer(s)
    try:
        assert len(axes) == 4 and figure_problems(fig) == []
        m = figure_manifest(fig)
        texts = [t for a in m["axes"] for t in a["texts"]]
        assert any(t.startswith("steering four-bar: rho=") for t in texts)
        assert f"{hi:.4f}" in texts and "rho = b/a" in texts
        if s.optimum is None:
            assert any("no assemblable minimum" in t for t in texts)
        else:
            assert axes[0].get_title().startswith("four-bar at")
        assert axes[3].get_title().startswith("octic (16)")
    finally:
        plt.close(fig)
