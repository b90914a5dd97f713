"""Offsets with no crank solution: a correct answer, flagged, with
the mobility conditions agreeing with a full-rotation simulation."""

from __future__ import annotations

import math

from kinsym.cli import main
from kinsym.spherical import full_rotation, synthesize


def test_offsets_without_a_crank_are_flagged(capsys):
    res = synthesize(170.0, 170.0)
    d = res.to_dict()
    assert d["input_is_crank"] is False and d["output_is_crank"] is False
    assert full_rotation(res.linkage.k, "input") is False
    assert all(math.isfinite(v) for v in (d["max_error_deg"], d["rms_error_deg"],
                                           d["transmission_quality"]))
    assert main(["spherical", "--theta0", "170", "--gamma0", "170", "--json"]) == 0
    out = capsys.readouterr().out
    assert '"input_is_crank": false' in out and "nan" not in out.lower()
