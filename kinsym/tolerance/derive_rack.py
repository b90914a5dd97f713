"""The rack and pinion as built: its loops and the steering error's partials
in every hardpoint coordinate (sympy).

Frame and signs of :mod:`kinsym.tolerance.derive` (and of
:mod:`kinsym.rack`): metres, x lateral (positive right), y forward, kingpins
K_L, K_R, steering-arm ball joints A_L, A_R turning with their wheels, inner
tie-rod joints R_L, R_R on the rack, which translates by s along x. Here
every coordinate is free (a built rack is not exactly symmetric), and each
tie rod keeps its own length as made::

        R_L(s) o========= rack (+s along x) =========o R_R(s)
              /  tie rod L_L              tie rod L_R \\
        A_L o                                           o A_R
            | arm                                   arm |
        K_L o                                           o K_R    (y = 0)

    loops g1 = |A_L(dL) - R_L - (s, 0)|^2 - L_L^2 = 0     (rack travel s)
          g2 = |A_R(dR) - R_R - (s, 0)|^2 - L_R^2 = 0     (right wheel dR)

The left wheel's angle dL is the input over both turns (as for the
trapezoid), the wanted dR the one whose axis meets the left one's on the rear
axle (eq. 3a at the kingpins as made) and e = dR - dR_ideal. The system is
triangular (g1 has no dR), so the implicit function theorem gives ds/dp =
-g1_p / g1_s and de/dp = -(g2_p + g2_s ds/dp) / g2_dR - d ideal/dp. Toe set
at assembly: both tie rods re-chosen with the rack centred and both wheels
straight ahead, L = |A - R| on each side.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from functools import cache

import sympy as sp

from kinsym.derived import Derivation, load
from kinsym.tolerance import derive as _base
from kinsym.tolerance.derive import (
    _AtPoints,
    _ideal,
    _on_rear_axle,
    _rot,
    _syms,
    dL,
    dR,
)

__all__ = ["RACK_HARDPOINTS", "Rack", "derive_rack", "rack", "s_rack",
           "symbols"]

s_rack = sp.Symbol("s_rack", real=True)  # rack travel along x (m)

#: the rack's dimensions: every hardpoint coordinate and both tie rods
RACK_HARDPOINTS = ("K_L.x", "K_L.y", "K_R.x", "K_R.y", "A_L.x", "A_L.y",
                   "A_R.x", "A_R.y", "R_L.x", "R_L.y", "R_R.x", "R_R.y",
                   "tie_rod_L", "tie_rod_R")
_RH = _syms(RACK_HARDPOINTS)


def symbols() -> tuple[sp.Symbol, ...]:
    """The sympy symbols of :data:`RACK_HARDPOINTS` (same order)."""
    return _RH


def _toe_lengths():
    KLx, KLy, KRx, KRy, ALx, ALy, ARx, ARy, RLx, RLy, RRx, RRy, _, _ = _RH
    return (sp.sqrt((ALx - RLx) ** 2 + (ALy - RLy) ** 2),
            sp.sqrt((ARx - RRx) ** 2 + (ARy - RRy) ** 2))


def _loops() -> tuple[sp.Expr, sp.Expr]:
    """g1, g2 from the vectors of the module docstring (unexpanded: their
    partials are cheap, for the check of loaded ones)."""
    KLx, KLy, KRx, KRy, ALx, ALy, ARx, ARy, RLx, RLy, RRx, RRy, LL, LR = _RH
    KL, KR = sp.Matrix([KLx, KLy]), sp.Matrix([KRx, KRy])
    AL, AR = sp.Matrix([ALx, ALy]), sp.Matrix([ARx, ARy])
    shift = sp.Matrix([s_rack, 0])
    u1 = KL + _rot(AL - KL, dL) - sp.Matrix([RLx, RLy]) - shift
    u2 = KR + _rot(AR - KR, dR) - sp.Matrix([RRx, RRy]) - shift
    return u1.dot(u1) - LL**2, u2.dot(u2) - LR**2


@dataclass(frozen=True)
class Rack(Derivation):
    """The rack's loops and the steering error's partials.

    ``g1``, ``g2`` the loops (unknowns s, dR), their slopes ``g1_s``,
    ``g2_s``, ``g2_dR``; ``ideal`` the wanted dR (eq. 3a as made); ``ds_hp``
    ds/dp and ``e_hp`` de/dp for p in :data:`RACK_HARDPOINTS` (tie rods as
    made); ``toe_lengths`` the tie rods re-chosen at straight ahead (rack
    centred) and ``toe_hp`` de/dp with them (the tie rods' own entries 0).
    """

    SYMBOLS = (dL, dR, s_rack, _base.wheelbase, *_RH)

    g1: sp.Expr
    g2: sp.Expr
    g1_s: sp.Expr
    g2_s: sp.Expr
    g2_dR: sp.Expr
    ideal: sp.Expr
    ds_hp: tuple[sp.Expr, ...]
    e_hp: tuple[sp.Expr, ...]
    toe_lengths: tuple[sp.Expr, ...]
    toe_hp: tuple[sp.Expr, ...]

    def residuals(self):
        KL, KR = sp.Matrix(_RH[0:2]), sp.Matrix(_RH[2:4])
        LL, LR = _RH[12:14]
        tl, tr = self.toe_lengths
        l1, l2 = _loops()
        aux = {"g1": self.g1, "g2": self.g2, "l1": l1, "l2": l2,
               "g1_s": self.g1_s, "g2_s": self.g2_s, "g2_dR": self.g2_dR,
               "dg1/ds": sp.diff(l1, s_rack), "dg2/ds": sp.diff(l2, s_rack),
               "dg2/dR": sp.diff(l2, dR),
               "tl": tl, "tr": tr,
               "lengths": sum(sp.diff(x, v) ** 2 for x in (tl, tr) for v in (LL, LR)),
               "axes": _on_rear_axle(self.ideal, KL, KR)}
        for i, v in enumerate(_RH):
            aux |= {f"s{i}": self.ds_hp[i], f"e{i}": self.e_hp[i],
                    f"toe{i}": self.toe_hp[i], f"g1{i}": sp.diff(l1, v),
                    f"g2{i}": sp.diff(l2, v), f"i{i}": sp.diff(self.ideal, v),
                    f"tl{i}": sp.diff(tl, v), f"tr{i}": sp.diff(tr, v)}
        P = _AtPoints(aux, self.SYMBOLS, type(self).__name__)

        def toe(at, extra=None):  # the point with both toe-set tie rods
            w = P.values(at)
            return P.values({**at, LL: w["tl"], LR: w["tr"], **(extra or {})})

        out = {"g1, g2 are the loops from the vectors": lambda v, at: (
                   (w := v())["g1"] - w["l1"]) ** 2 + (w["g2"] - w["l2"]) ** 2,
               "g1_s is dg1/ds": lambda v, at: (w := v())["g1_s"] - w["dg1/ds"],
               "g2_s is dg2/ds": lambda v, at: (w := v())["g2_s"] - w["dg2/ds"],
               "g2_dR is dg2/ddR": lambda v, at: (w := v())["g2_dR"] - w["dg2/dR"],
               # of the field itself: g1 at a shifted dR
               "the left loop has no dR": lambda v, at: (
                   v()["g1"] - P.values({**at, dR: at[dR] + 1})["g1"])}
        for i in range(len(_RH)):
            n = RACK_HARDPOINTS[i]
            out[f"implicit slope of s in {n}"] = (
                lambda v, at, i=i: (w := v())[f"s{i}"] * w["g1_s"] + w[f"g1{i}"])
            out[f"implicit slope of dR in {n}"] = (
                lambda v, at, i=i: (w := v())[f"g2{i}"] + w["g2_s"] * w[f"s{i}"]
                + w["g2_dR"] * (w[f"e{i}"] + w[f"i{i}"]))
        centred = {dL: 0, dR: 0, s_rack: 0}
        out["left loop closes straight ahead with its toe-set tie rod"] = (
            lambda v, at: toe(at, centred)["g1"])
        out["right loop closes straight ahead with its toe-set tie rod"] = (
            lambda v, at: toe(at, centred)["g2"])
        out["toe-set tie rods are lengths"] = lambda v, at: v()["lengths"]
        for i in range(12):
            out[f"toe-set slope in {RACK_HARDPOINTS[i]}"] = (
                lambda v, at, i=i: (w := v())[f"toe{i}"] - (t := toe(at))[f"e{i}"]
                - t["e12"] * w[f"tl{i}"] - t["e13"] * w[f"tr{i}"])
        out["toe-set slopes in the tie rods (re-chosen)"] = (
            lambda v, at: (w := v())["toe12"] ** 2 + w["toe13"] ** 2)
        out["ideal axes meet on the rear axle"] = lambda v, at: v()["axes"]
        return {k: P.check(f) for k, f in out.items()}


def derive_rack() -> Rack:
    """Steps: 1. the arm ends turned with their wheels, the rack joints
    translated by s; 2. the loops g1 (left tie rod), g2 (right tie rod);
    3. the wanted dR; 4. implicit differentiation of the triangular system;
    5. toe set: both tie rods |A - R| at straight ahead, the chain rule."""
    KL, KR = sp.Matrix(_RH[0:2]), sp.Matrix(_RH[2:4])
    LL, LR = _RH[12:14]
    g1, g2 = (sp.expand(e) for e in _loops())
    g1_s, g2_s, g2_dR = (sp.diff(g1, s_rack), sp.diff(g2, s_rack),
                         sp.diff(g2, dR))
    ideal = _ideal(KL, KR)
    ds = tuple(-sp.diff(g1, v) / g1_s for v in _RH)
    e_hp = tuple(-(sp.diff(g2, v) + g2_s * ds[i]) / g2_dR - sp.diff(ideal, v)
                 for i, v in enumerate(_RH))
    tl, tr = _toe_lengths()
    toe_hp = tuple((e_hp[i] + e_hp[12] * sp.diff(tl, v)
                    + e_hp[13] * sp.diff(tr, v)).subs({LL: tl, LR: tr})
                   for i, v in enumerate(_RH[:12])) + (sp.Integer(0),) * 2
    return Rack(g1, g2, g1_s, g2_s, g2_dR, ideal, ds, e_hp, (tl, tr), toe_hp)


@cache
def rack() -> Rack:
    """The validated rack derivation (``tolerance-rack``: shipped, or from
    the disk cache and spot-checked, else derived and proven)."""
    return load(Rack, "tolerance-rack", derive_rack,
                (_base, sys.modules[__name__]))
