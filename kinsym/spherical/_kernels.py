"""Lambdified kernels of the Sec. 4 derivation (built once, cached).

Argument order is (unknown/angle first, then parameters); angles in radians.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from kinsym.spherical import derivation as d
from kinsym.symbols import a, b, phi1


def _lam(args, expr):
    return sp.lambdify(args, expr, modules="numpy", cse=True)


@cache
def vehicle():
    v = d.vehicle()
    return {
        "R": _lam((phi1, a, b), v["R"]),
        "kappa": _lam((phi1, a, b), v["kappa"]),
        "phi1_of_kappa": _lam((d.kappa, a, b), v["phi1_of_kappa"]),
        "cot_phi2": _lam((phi1, a, b), v["cot_phi2"]),
    }


@cache
def k_of_alpha():
    ks = d.k_definitions()
    args = (d.alpha1, d.alpha2, d.alpha3, d.alpha4)
    return _lam(args, [ks[n] for n in ("k1", "k2", "k3", "k4")])


@cache
def position():
    pc = d.position_coefficients()
    ks = (d.k1, d.k2, d.k3, d.k4)
    return {
        "out": _lam((d.Th, ks), [pc["A"], pc["B"], pc["C"]]),
        "in": _lam((d.Ga, ks), [pc["Ai"], pc["Bi"], pc["Ci"]]),
        "F": _lam(((d.Th, d.Ga), ks), d.io_equation()["F_k"]),
    }


@cache
def mobility():
    m = d.mobility()
    ks = (d.k1, d.k2, d.k3, d.k4)
    return _lam((ks,), [m["in_plus"], m["in_minus"], m["out_plus"], m["out_minus"]])


@cache
def transmission():
    t = d.transmission()
    al = (d.alpha1, d.alpha2, d.alpha3, d.alpha4)
    return {
        "cos_mu": _lam((d.Th, al), t["cos_mu"]),
        "quality": _lam(((t["t_a"], t["t_b"]), al), t["quality"]),
    }


@cache
def inverse_k():
    inv = d.inverse_k()
    return _lam(((d.k1, d.k2, d.k4), d.alpha1),
                [inv["alpha2"], inv["alpha4"], inv["cos_alpha3_k"]])


@cache
def regressors():
    r = d.regressors()
    return _lam(((d.Th, d.Ga), d.k3), [*r["phi"], r["b0"]])
