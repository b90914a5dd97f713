"""Symbolic identities of the Sec. 4 derivation."""

import sympy as sp

from kinsym.spherical import derivation as d
from kinsym.symbols import a, b, phi1, rho


def test_k_definitions_match_print():
    ks, pk = d.k_definitions(), d.printed_k()
    for n in pk:
        assert sp.simplify(ks[n] - pk[n]) == 0, n
    e = d.io_equation()
    assert e["sin_sin"] == 1 and e["other_terms"] == 0


def test_io_equation_is_closure_over_sines():
    e = d.io_equation()
    ks = d.k_definitions()
    F_alpha = e["F_k"].subs({getattr(d, n): ks[n] for n in ks})
    assert sp.simplify(F_alpha - e["F_alpha"]) == 0


def test_planar_limit_is_freudenstein():
    pl = d.planar_limit()
    assert pl["k3"] == 1
    assert sp.simplify(sp.expand_trig(pl["F0"] + pl["freudenstein"])) == 0


def test_mobility_matches_printed_conditions_and_is_convex():
    m = d.mobility()
    assert sp.expand(m["in_plus"] - m["printed_in_1"]) == 0
    assert sp.expand(m["in_minus"] - m["printed_in_2"]) == 0
    assert sp.expand(m["lead_in"] - (d.k2**2 + 1 - d.k3**2)) == 0
    # with k3 = cos(alpha1) the leading coefficient is k2^2 + sin^2(alpha1) > 0
    lead = m["lead_in"].subs(d.k3, sp.cos(d.alpha1))
    assert sp.simplify(lead - d.k2**2 - sp.sin(d.alpha1) ** 2) == 0


def test_vehicle_curvature_and_steering_condition():
    v = d.vehicle()
    assert sp.simplify(v["kappa"] * v["R"] - 1) == 0
    assert sp.simplify(v["printed_32"] - v["R"]) == 0  # erratum E-S1
    assert sp.simplify(v["printed_32"] - v["kappa"]) != 0
    # (3a): cot(phi1) - cot(phi2) = rho
    assert sp.simplify(1 / sp.tan(phi1) - v["cot_phi2"] - b / a) == 0
    assert rho.is_positive
    back = v["kappa"].subs(phi1, v["phi1_of_kappa"])
    assert sp.simplify(back - d.kappa) == 0


def test_transmission_angle_spherical_cosine_law():
    t = d.transmission()
    assert t["v_w"] == sp.cos(d.alpha4)
    # at the assembled configuration u.v = cos(alpha3): cos(mu) in [-1, 1] check
    vals = {d.alpha1: 0.7, d.alpha2: 0.3, d.alpha3: 0.9, d.alpha4: 0.5, d.Th: 1.1}
    c = float(t["cos_mu"].subs(vals))
    assert -1 <= c <= 1


def test_regressors_are_exact():
    assert d.regressors()["rest"] == 0
