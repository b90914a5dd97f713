"""Sec. 4 derivation: validated on the fresh and cached paths, and compared
with the printed eqs. (31), (32), (34) and mobility conditions (references)."""

import dataclasses

import _derivation_paths as paths
import pytest
import sympy as sp

from kinsym.spherical import derivation as d
from kinsym.spherical import derive_io, derive_vehicle
from kinsym.symbols import a, b, phi1, rho


@pytest.fixture(scope="module")
def fresh():
    return paths.fresh(d)


def test_cached_path_validates_and_equals_fresh(fresh, tmp_path, monkeypatch):
    paths.check_cached_path(d, "spherical", fresh, tmp_path, monkeypatch)


def test_a_broken_identity_is_named(fresh):
    io = dataclasses.replace(fresh.io, F=fresh.io.F + d.k1 * sp.cos(d.Ga))
    with pytest.raises(ArithmeticError, match=r"IOEquation\.F\(k\(alpha\)\)"):
        io.validate()
    veh = dataclasses.replace(fresh.vehicle, cot_phi2=fresh.vehicle.cot_phi2 + 1)
    assert "VehicleRotation.steering condition (eq. 2)" in veh.failures()


def test_io_equation_is_the_printed_34(fresh):
    assert sp.expand(fresh.io.F - derive_io.printed_34()) == 0


def test_k_definitions_match_print():
    ks = dict(zip(("k1", "k2", "k3", "k4"), d.derivation().io.k, strict=True))
    pk = d.printed_k()
    for n in pk:
        assert sp.simplify(ks[n] - pk[n]) == 0, n


def test_planar_limit_is_freudenstein():
    io = d.derivation().io
    assert io.planar_k[2] == 1
    assert sp.simplify(sp.expand_trig(io.F0 + derive_io.planar_freudenstein())) == 0


def test_mobility_matches_printed_conditions_and_is_convex():
    m = d.derivation().mobility
    printed_in_1, printed_in_2 = derive_io.printed_mobility()
    in_plus, in_minus, _, _ = m.ends
    assert sp.expand(in_plus - printed_in_1) == 0
    assert sp.expand(in_minus - printed_in_2) == 0
    assert sp.expand(m.lead_in - (d.k2**2 + 1 - d.k3**2)) == 0
    # with k3 = cos(alpha1) the leading coefficient is k2^2 + sin^2(alpha1) > 0
    lead = m.lead_in.subs(d.k3, sp.cos(d.alpha1))
    assert sp.simplify(lead - d.k2**2 - sp.sin(d.alpha1) ** 2) == 0


def test_vehicle_curvature_and_steering_condition():
    v = d.derivation().vehicle
    assert sp.simplify(v.kappa * v.R - 1) == 0
    assert sp.simplify(derive_vehicle.printed_31() - v.R) == 0
    assert sp.simplify(derive_vehicle.printed_32() - v.R) == 0  # erratum E-S1
    assert sp.simplify(derive_vehicle.printed_32() - v.kappa) != 0
    # (3a): cot(phi1) - cot(phi2) = rho
    assert sp.simplify(1 / sp.tan(phi1) - v.cot_phi2 - b / a) == 0
    assert rho.is_positive


def test_transmission_angle_spherical_cosine_law(fresh):
    t = fresh.transmission
    assert t.v_w == sp.cos(d.alpha4)
    # at the assembled configuration u.v = cos(alpha3): cos(mu) in [-1, 1] check
    vals = {d.alpha1: 0.7, d.alpha2: 0.3, d.alpha3: 0.9, d.alpha4: 0.5, d.Th: 1.1}
    c = float(t.cos_mu.subs(vals))
    assert -1 <= c <= 1


def test_inversion_branch_is_in_0_pi(fresh):
    inv = fresh.inversion
    for k4v in (-3.0, -0.1, 0.1, 3.0):
        al2 = float(inv.alpha2.subs({d.alpha1: 0.8, d.k4: k4v}))
        assert 0 < al2 < float(sp.pi)


def test_lagrange_identity_behind_cos_mu():
    """(v x u).(v x w) = u.w - (v.w)(u.v) for the derived unit vectors: the
    lemma that turns the transmission angle into the cos(mu) that the
    Transmission step's residual holds its field to (it reads no field, so it
    is proved here, once, rather than on every load)."""
    from kinsym.derived import is_zero
    from kinsym.spherical.derive_io import unit_vectors

    uv = unit_vectors()
    u, v, w = uv["u"], uv["v"], uv["eW"]

    def dot(p, q):
        return (p.T * q)[0]

    lagrange = (v.cross(u)).dot(v.cross(w)) - (dot(u, w) - dot(v, w) * dot(u, v))
    assert is_zero(lagrange)  # |v| = 1 enters: sin^2 + cos^2 = 1
