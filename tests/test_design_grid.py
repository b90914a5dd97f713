"""``design`` across real vehicles, and ``chart``'s validity == ``design``
succeeds.

Every vehicle of wheelbase 1.5-6 m, kingpin track 0.8-2.2 m and maximum inner
angle 30-60 deg gets a design or a refusal that names the stage, the quantity
and what to change.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from kinsym.charts import design_chart
from kinsym.design import STAGES, DesignRefusal, design_vehicle
from kinsym.design.built import built_dict

WHEELBASE = (1.5, 2.6, 6.0)  # m
TRACK = (0.8, 2.2)  # m
MAX_INNER = (30.0, 45.0, 60.0)  # deg


def _finite(obj) -> bool:
    if isinstance(obj, float):
        return math.isfinite(obj)
    if isinstance(obj, dict):
        return all(_finite(v) for v in obj.values())
    if isinstance(obj, (list, tuple)):
        return all(_finite(v) for v in obj)
    return True


@pytest.mark.parametrize("wb, tr, mi", list(itertools.product(WHEELBASE, TRACK,
                                                              MAX_INNER)))
def test_every_vehicle_gets_a_design_or_a_named_refusal(wb, tr, mi):
    try:
        d = design_vehicle(wb, tr, mi)
    except DesignRefusal as exc:
        assert exc.stage in STAGES
        assert exc.quantity and exc.fix
        assert "--" in exc.fix  # a flag or an input to change
        return
    # a result: what gets built, all finite, with the inner wheel at its lock
    b = built_dict(d)["built"]
    assert _finite(b)
    assert d.sixbar is not None and d.spherical is not None
    assert max(b["ackermann_curve"]["inner_deg"]) == pytest.approx(mi, abs=0.5)
    assert all(v > 0 for v in b["link_lengths_mm"].values())
    assert b["link_lengths_mm"]["AD (track)"] == pytest.approx(1000 * tr)


# rho = track / wheelbase; the last two angles are past what a four-bar
# minimum of z can follow for small rho (masked cells of the chart)
RHO = (0.1, 0.46, 1.4)
ANGLES = (30.0, 60.0, 84.0, 88.0)


@pytest.fixture(scope="module")
def chart():
    return design_chart(RHO, ANGLES, n=40)


def test_chart_has_both_kinds_of_cells(chart):
    assert chart.valid.any() and not chart.valid.all()


@pytest.mark.parametrize("i, j", list(itertools.product(range(len(RHO)),
                                                        range(len(ANGLES)))))
def test_chart_validity_is_design_success(chart, i, j):
    track = 1.0
    wheelbase = track / RHO[i]
    try:
        design_vehicle(wheelbase, track, ANGLES[j], n=40)
        ok = True
    except DesignRefusal as exc:
        ok = False
        assert exc.stage in STAGES
    assert ok == bool(chart.valid[i, j]), (RHO[i], ANGLES[j],
                                           chart.reason[i, j])


def test_chart_cell_is_designs_fourbar_optimum(chart):
    # the valid cell and the design's four-bar stage solve the same problem
    i, j = 1, 0
    d = design_vehicle(1.0 / RHO[i], 1.0, ANGLES[j], refine=False, spherical=False)
    best = min(d.candidates, key=lambda c: d.synthesis.critical_points[
        int(c.label.split("#")[1])].z)
    assert best.beta_deg == pytest.approx(float(chart.beta_deg[i, j]), abs=1e-6)
    assert np.isclose(best.a2, float(chart.a2[i, j]), rtol=1e-8)


def test_chain_builds_the_six_bar_when_no_drive_follows_it():
    # rho = 0.46 at 84 deg: neither root's Table-2 drive assembles
    d = design_vehicle(1.0 / 0.46, 1.0, 84.0)
    assert d.spherical is None and d.sixbar is not None
    assert d.drive_note.startswith("drive stage:") and "to change:" in d.drive_note
    assert any(w.startswith("no spherical drive") for w in built_dict(d)["built"][
        "warnings"])
