"""The certified minimax of the rack-and-pinion (small instances): the Arb
error against kinsym.rack's simulation, the box bounds against sampled
designs, the upper bound against a dense re-simulation, and the proof log's
checker against altered logs."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from kinsym.errors import InputError
from kinsym.minimax import ProofFailure, certify_rack_minimax, verify_log
from kinsym.minimax import rack_bounds as RB
from kinsym.minimax.rack import search_box
from kinsym.minimax.verify import to_rad
from kinsym.rack import DEFAULT_BOX, ackermann, critical_points, simulate
from kinsym.rack.lsq import problem

RATIO = 0.46  # Dudita's t / wheelbase
MAX = 40.0


def _g(alpha_deg, lam, h):
    a = math.radians(alpha_deg)
    return (lam * math.cos(a), lam * math.sin(a), 1.0, h)


@pytest.fixture(scope="module")
def start():
    """A least-squares critical point of kinsym.rack, as a natural design."""
    crit = critical_points(problem(ackermann(RATIO), MAX))
    c = min((c for c in crit.points if not c.trivial), key=lambda c: c.phi)
    return c.natural(0.1)


@pytest.fixture(scope="module")
def cert(start):
    return certify_rack_minimax(1.6, 1.6 / RATIO, start=start, max_boxes=24)


def test_arb_error_encloses_the_simulated_error(cert):
    from flint import arb

    k = RB.rack_arb_kernels()
    d = cert.design
    x = RB.design_x(to_rad(arb(d["alpha_deg"])), arb(d["lam"]), arb(d["h"]))
    sg = RB.straight_signs(k, x)
    di = np.radians([0.0, 7.0, 23.5, 40.0])
    m = simulate(_g(d["alpha_deg"], d["lam"], d["h"]), di, ackermann(RATIO)(di))
    for j, dd in enumerate(di):
        for turn, e in (("left", m.error_left), ("right", m.error_right)):
            got = RB.error_at(k, turn, arb(float(dd)), x, sg[turn], arb(RATIO))
            assert abs(float(got[0].mid()) - e[j]) < 1e-12


def test_upper_bound_is_the_resimulated_maximum(cert):
    m = cert.resimulated_max_deg(20001)
    assert m <= cert.upper_deg
    assert cert.upper_deg - m <= 1e-6


def test_a_stopped_search_says_so_and_its_log_reproves(cert):
    assert not cert.closed and cert.stopped == "max_boxes"
    assert 0 <= cert.lower_deg <= cert.upper_deg
    v = verify_log(cert.log())
    assert (v.lower_deg, v.upper_deg) == (cert.lower_deg, cert.upper_deg)
    assert v.mechanism == "rack-and-pinion"
    assert cert.to_dict()["closed"] is False


def test_box_bound_is_below_sampled_errors(cert):
    """A box about the incumbent: its bound over the witness angles, with
    any weights, never exceeds max_j |e_j| at designs sampled in it."""
    k = RB.rack_arb_kernels()
    d = cert.design
    box = ((d["alpha_deg"] - 0.2, d["alpha_deg"] + 0.2),
           (d["lam"] - 1e-3, d["lam"] + 1e-3), (d["h"] - 1e-3, d["h"] + 1e-3))
    wit = [("left", 40.0), ("right", 40.0), ("left", 20.0)]
    di = np.radians([40.0, 20.0])
    grid = [(a, lam, h) for a in np.linspace(*box[0], 4)
            for lam in np.linspace(*box[1], 4) for h in np.linspace(*box[2], 4)]
    worst = []
    for v in grid:
        m = simulate(_g(*v), di, ackermann(RATIO)(di))
        worst.append(max(abs(m.error_left[0]), abs(m.error_right[0]),
                         abs(m.error_left[1])))
    rng = np.random.default_rng(2)
    for w in ([1.0, 0.0, 0.0], *rng.normal(size=(3, 3)).tolist()):
        lb = RB.box_lower_bound(k, wit, w, box, RATIO)
        assert lb is None or float(lb) <= min(worst) + 1e-15


def test_excluded_boxes_hold_no_packaged_design(cert):
    from kinsym.rack.optimum import family_scales

    rng = np.random.default_rng(3)
    for b in cert.boxes:
        if b.get("excluded") != "packaging":
            continue
        for _ in range(20):
            v = [rng.uniform(*b[n]) for n in ("alpha_deg", "lam", "h")]
            assert family_scales(np.array(_g(*v)), DEFAULT_BOX) is None


def test_checker_rejects_altered_logs(cert):
    log = cert.log()
    bad = []
    doc = copy.deepcopy(log)
    i = next(i for i, b in enumerate(doc["boxes"]) if "lower_deg" in b)
    doc["boxes"][i]["lower_deg"] = cert.upper_deg  # one box's bound altered
    doc["claim"]["lower_deg"] = 0.0
    bad.append(doc)
    doc = copy.deepcopy(log)
    doc["boxes"].pop()  # coverage
    bad.append(doc)
    doc = copy.deepcopy(log)
    doc["claim"]["upper_deg"] = cert.upper_deg * (1 - 1e-3)
    bad.append(doc)
    doc = copy.deepcopy(log)
    doc["design"]["cells_left_deg"].pop(1)
    doc["design"]["cells_left_deg"][1] = doc["design"]["cells_left_deg"][-1]
    bad.append(doc)
    for d in bad:
        with pytest.raises(ProofFailure):
            verify_log(d)


def test_search_box_holds_the_packaging_box():
    sb = search_box(DEFAULT_BOX)
    p0, p1 = DEFAULT_BOX.p
    assert sb["lam"] == (DEFAULT_BOX.arm[0] / p1, DEFAULT_BOX.arm[1] / p0)


@pytest.mark.parametrize("kw, name", [
    ({"track_m": -1.0}, "track_m"),
    ({"max_inner_deg": 95.0}, "max_inner_deg"),
    ({"mu_min_deg": -5.0}, "mu_min_deg"),
    ({"start": (1.0, 2.0)}, "start"),
    ({"box": "box"}, "box"),
])
def test_bad_input_names_the_parameter(kw, name):
    args = {"track_m": 1.6, "wheelbase_m": 1.6 / RATIO, **kw}
    with pytest.raises(InputError, match=name):
        certify_rack_minimax(**args)
