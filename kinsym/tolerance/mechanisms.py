"""The built linkages as numbers: hardpoints, the batch position analysis and
the derived sensitivities (kernels of :mod:`kinsym.tolerance.derive`).

Frame and signs as in :mod:`kinsym.tolerance.derive`: metres, x lateral
(positive right), y forward, K_L = (-t/2, 0), K_R = (t/2, 0); a wheel angle
is positive for a left turn. kinsym's Sec. 2-3 frame (A at the origin, phi1 > 0
a right turn) maps by x -> x - t/2 and delta_L = -phi1, delta_R = -phi2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from kinsym.angles import wrap
from kinsym.derived import kernel
from kinsym.errors import InputError, check_interval, check_positive
from kinsym.linkage import dyad_angle
from kinsym.tolerance import derive as D
from kinsym.tolerance import derive_rack as DR

__all__ = ["Mechanism", "trapezoid_from_point", "trapezoid_hardpoints",
           "sixbar_mechanism", "rack_mechanism", "KINDS", "CHUNK"]

#: the linkages a :class:`Mechanism` can be
KINDS = ("trapezoid", "sixbar", "rack")

CHUNK = 4096  # samples per block of the batch (bounds memory at ~10 MB/array)


@cache
def _trapezoid_kernels():
    d = D.trapezoid()
    args = (D.dR, D.dL, D.wheelbase, *D.symbols_of(D.TRAPEZOID_HARDPOINTS))
    links = D.symbols_of(D.TRAPEZOID_LINKS)
    return {"ideal": kernel((D.dL, D.wheelbase, *args[3:]), d.ideal),
            "e_hp": kernel(args, list(d.e_hp)),
            "toe_hp": kernel(args[:-1], list(d.toe_hp)),
            "hp_of_links": kernel(links, list(d.hp_of_links)),
            "jac": kernel(links, list(d.hp_jacobian))}


@cache
def _sixbar_kernels():
    d = D.sixbar()
    hp = D.symbols_of(D.SIXBAR_HARDPOINTS)
    links = D.symbols_of(D.SIXBAR_LINKS)
    args = (D.dR, D.tF, D.dL, D.wheelbase, *hp)
    return {"ideal": kernel((D.dL, D.wheelbase, *hp), d.ideal),
            "e_hp": kernel(args, list(d.e_hp)),
            "toe_q": kernel((D.tF, *hp), list(d.toe_q_hp)),
            "hp_of_links": kernel(links, list(d.hp_of_links)),
            "jac": kernel(links, list(d.hp_jacobian))}


@cache
def _rack_kernels():
    d = DR.rack()
    hp = DR.symbols()
    args = (D.dR, DR.s_rack, D.dL, D.wheelbase, *hp)
    return {"ideal": kernel((D.dL, D.wheelbase, *hp), d.ideal),
            "e_hp": kernel(args, list(d.e_hp)),
            "toe_hp": kernel(args[:-2], list(d.toe_hp))}


def _rotate(vx, vy, c, s):
    return c * vx - s * vy, s * vx + c * vy


def _branch(theta_at_zero: tuple, target) -> np.ndarray:
    """The dyad sign (+1/-1 per sample) whose straight-ahead solution is
    nearest ``target`` (the nominal angle): the assembly branch."""
    tp, tm = theta_at_zero
    return np.where(np.abs(wrap(tp - target)) <= np.abs(wrap(tm - target)), 1, -1)


@dataclass(frozen=True)
class Mechanism:
    """A built steering linkage: its dimensions (hardpoint basis, m) and how
    it moves.

    ``kind`` "trapezoid", "sixbar" or "rack"; ``nominal`` the hardpoint
    basis (:data:`~kinsym.tolerance.derive.TRAPEZOID_HARDPOINTS`,
    ``SIXBAR_...`` or :data:`~kinsym.tolerance.derive_rack.RACK_HARDPOINTS`),
    ``links`` the link basis (lengths m, angles rad; the rack's is its
    hardpoint basis); ``wheelbase`` (m) sets
    the wanted outer angle; ``range_deg`` the left wheel's angles (deg,
    positive left) over which the error counts.
    """

    kind: str
    nominal: tuple[float, ...]
    links: tuple[float, ...]
    wheelbase: float
    range_deg: tuple[float, float]
    label: str = ""

    def __post_init__(self):
        if self.kind not in KINDS:
            raise InputError(f"kind={self.kind!r} is not allowed; allowed: {KINDS}")
        if len(self.nominal) != len(self.names):
            raise InputError(f"nominal has {len(self.nominal)} dimensions; "
                             f"allowed: {len(self.names)} ({self.kind})")

    @property
    def names(self) -> tuple[str, ...]:
        return {"trapezoid": D.TRAPEZOID_HARDPOINTS, "sixbar": D.SIXBAR_HARDPOINTS,
                "rack": DR.RACK_HARDPOINTS}[self.kind]

    @property
    def link_names(self) -> tuple[str, ...]:
        return {"trapezoid": D.TRAPEZOID_LINKS, "sixbar": D.SIXBAR_LINKS,
                "rack": DR.RACK_HARDPOINTS}[self.kind]

    @property
    def adjustable(self) -> str:
        """The tie rod re-chosen when toe is set at assembly (the rack's
        right one for its adjustment; toe set re-chooses both)."""
        return {"trapezoid": "tie_rod", "sixbar": "QF (q)",
                "rack": "tie_rod_R"}[self.kind]

    def _k(self):
        return {"trapezoid": _trapezoid_kernels, "sixbar": _sixbar_kernels,
                "rack": _rack_kernels}[self.kind]()

    def grid(self, n: int = 201) -> np.ndarray:
        """n left-wheel angles (rad) uniform over the range, ends included."""
        return np.radians(np.linspace(*self.range_deg, n))

    def hardpoints_of_links(self, links: np.ndarray) -> np.ndarray:
        """(N, P) hardpoint basis of (N, Q) link-basis rows."""
        links = np.atleast_2d(np.asarray(links, dtype=float))
        if self.kind == "rack":
            return links.copy()
        out = self._k()["hp_of_links"](*links.T)
        return np.stack([np.broadcast_to(np.asarray(v, float), links.shape[:1])
                         for v in out], axis=1)

    def link_jacobian(self) -> np.ndarray:
        """(P, Q) d hardpoint / d link at the nominal link basis."""
        if self.kind == "rack":
            return np.eye(len(self.names))
        jac = np.array(self._k()["jac"](*self.links), dtype=float)
        return jac.reshape(len(self.names), len(self.link_names))

    # ---------------------------------------------------------------- motion

    def solve(self, params, delta_l, toe_set: bool = False):
        """Right-wheel angle (rad) of every sample at every left angle.

        ``params`` (N, P) hardpoint rows; ``delta_l`` (G,) rad. With
        ``toe_set`` the adjustable tie rod of each row is replaced by the
        length that puts both wheels at zero straight ahead. Returns
        ``(delta_r (N, G), ok (N,), params)`` with the rows actually solved
        (the toe-set length in them); ``ok`` is False for a row that does not
        assemble somewhere on the range (its angles there are those of the
        nearest dead centre, never NaN).
        """
        if self.kind == "rack":
            dr, ok, p, _ = self._solve_rack(params, delta_l, toe_set)
            return dr, ok, p
        p = np.array(np.atleast_2d(params), dtype=float)
        g = np.asarray(delta_l, dtype=float)[None, :]
        c, s = np.cos(g), np.sin(g)
        if self.kind == "trapezoid":
            KLx, KLy, KRx, KRy, ALx, ALy, ARx, ARy = (p[:, i, None] for i in range(8))
            if toe_set:
                p[:, 8] = np.hypot(ALx - ARx, ALy - ARy)[:, 0]
            L = p[:, 8, None]
            aR = np.hypot(ARx - KRx, ARy - KRy)
            t0 = np.arctan2(ARy - KRy, ARx - KRx)
            vx, vy = _rotate(ALx - KLx, ALy - KLy, c, s)
            X, Y = KLx + vx, KLy + vy
            eps = _branch(tuple(dyad_angle(KRx, KRy, ALx, ALy, aR, L, e)[0]
                                for e in (1, -1)), self._nominal_angle("R"))
            th, ok = dyad_angle(KRx, KRy, X, Y, aR, L, eps)
            return wrap(th - t0), np.all(ok, axis=1), p
        Ax, Ay, Sx, Sy, Dx, Dy, Px, Py, Qx, Qy, r, pp = (p[:, i, None]
                                                         for i in range(12))
        eF = _branch(tuple(dyad_angle(Sx, Sy, Px, Py, r, pp, e)[0]
                           for e in (1, -1)), self._nominal_angle("F"))
        if toe_set:
            tF0, _ = dyad_angle(Sx, Sy, Px, Py, r, pp, eF)
            p[:, 12] = np.hypot(Qx - Sx - r * np.cos(tF0),
                                Qy - Sy - r * np.sin(tF0))[:, 0]
        q = p[:, 12, None]
        vx, vy = _rotate(Px - Ax, Py - Ay, c, s)
        tF, okl = dyad_angle(Sx, Sy, Ax + vx, Ay + vy, r, pp, eF)
        Fx, Fy = Sx + r * np.cos(tF), Sy + r * np.sin(tF)
        n = np.hypot(Qx - Dx, Qy - Dy)
        t0 = np.arctan2(Qy - Dy, Qx - Dx)
        F0x, F0y = Sx + r * np.cos(self._nominal_angle("F")), \
            Sy + r * np.sin(self._nominal_angle("F"))
        eQ = _branch(tuple(dyad_angle(Dx, Dy, F0x, F0y, n, q, e)[0]
                           for e in (1, -1)), self._nominal_angle("R"))
        th, okr = dyad_angle(Dx, Dy, Fx, Fy, n, q, eQ)
        return wrap(th - t0), np.all(okl & okr, axis=1), p

    def _solve_rack(self, params, delta_l, toe_set: bool):
        """:meth:`solve` of the rack, with the rack travel s (N, G) (m): the
        left loop is a quadratic in s, on the root whose sign of A_L.x -
        R_L.x is the nominal one (the tie rod's side); the right wheel from
        the dyad K_R A_R R_R(s) on its straight-ahead branch."""
        p = np.array(np.atleast_2d(params), dtype=float)
        g = np.asarray(delta_l, dtype=float)[None, :]
        c, s = np.cos(g), np.sin(g)
        (KLx, KLy, KRx, KRy, ALx, ALy, ARx, ARy,
         RLx, RLy, RRx, RRy) = (p[:, i, None] for i in range(12))
        if toe_set:
            p[:, 12] = np.hypot(ALx - RLx, ALy - RLy)[:, 0]
            p[:, 13] = np.hypot(ARx - RRx, ARy - RRy)[:, 0]
        LL, LR = p[:, 12, None], p[:, 13, None]
        vx, vy = _rotate(ALx - KLx, ALy - KLy, c, s)
        X, Y = KLx + vx, KLy + vy
        disc = LL * LL - (Y - RLy) ** 2
        okl = disc >= 0
        side = math.copysign(1.0, self.nominal[4] - self.nominal[8])
        tr = X - RLx - side * np.sqrt(np.maximum(disc, 0.0))
        aR = np.hypot(ARx - KRx, ARy - KRy)
        t0 = np.arctan2(ARy - KRy, ARx - KRx)
        eps = _branch(tuple(dyad_angle(KRx, KRy, RRx, RRy, aR, LR, e)[0]
                            for e in (1, -1)), self._nominal_angle("R"))
        th, okr = dyad_angle(KRx, KRy, RRx + tr, RRy + 0 * tr, aR, LR, eps)
        return wrap(th - t0), np.all(okl & okr, axis=1), p, tr

    def _nominal_angle(self, which: str) -> float:
        v = self.nominal
        if self.kind == "rack":
            return math.atan2(v[7] - v[3], v[6] - v[2])  # right arm
        if self.kind == "trapezoid":
            return math.atan2(v[7] - v[3], v[6] - v[2])  # right arm
        if which == "R":
            return math.atan2(v[9] - v[5], v[8] - v[4])  # DQ
        return float(_straight_f(self.nominal))  # SF

    def ideal(self, params, delta_l) -> np.ndarray:
        """(N, G) wanted right-wheel angle (eq. 3a at the kingpins as made)."""
        p = np.atleast_2d(np.asarray(params, dtype=float))
        g = np.asarray(delta_l, dtype=float)[None, :]
        cols = [p[:, i, None] for i in range(p.shape[1])]
        return np.asarray(self._k()["ideal"](g, self.wheelbase, *cols), float) \
            + 0 * g + 0 * cols[0]

    def error(self, params, delta_l, toe_set: bool = False):
        """(N, G) steering error e = delta_R - delta_R ideal (rad), ok (N,)."""
        dr, ok, p = self.solve(params, delta_l, toe_set)
        return wrap(dr - self.ideal(p, delta_l)), ok

    # ---------------------------------------------------------- sensitivities

    def sensitivities(self, delta_l, toe_set: bool = False,
                      basis: str = "hardpoints") -> np.ndarray:
        """(G, P) partials de/dp (rad per m, or per rad for an angle) at the
        nominal, from the derived kernels (implicit differentiation of the
        loops). ``basis`` "hardpoints" or "links" (chain rule through the
        derived link-basis Jacobian)."""
        if basis not in ("hardpoints", "links"):
            raise InputError(f"basis={basis!r} is not allowed; allowed: "
                             "'hardpoints' or 'links'")
        g = np.atleast_1d(np.asarray(delta_l, dtype=float))
        nom = np.array(self.nominal)
        dr, _, p = self.solve(nom[None, :], g, toe_set)
        p, dr = p[0], dr[0]
        k = self._k()
        if self.kind == "rack":
            tr = self._solve_rack(nom[None, :], g, toe_set)[3][0]
            args = (dr, tr, g, self.wheelbase, *(p[:12] if toe_set else p))
            rows = k["toe_hp" if toe_set else "e_hp"](*args)
            J = np.stack([np.broadcast_to(np.asarray(v, float), g.shape)
                          for v in rows], axis=1)
        elif self.kind == "trapezoid":
            if toe_set:
                rows = k["toe_hp"](dr, g, self.wheelbase, *p[:8])
            else:
                rows = k["e_hp"](dr, g, self.wheelbase, *p)
            J = np.stack([np.broadcast_to(np.asarray(v, float), g.shape)
                          for v in rows], axis=1)
        else:
            tF = self._theta_f(p, g)
            rows = k["e_hp"](dr, tF, g, self.wheelbase, *p)
            J = np.stack([np.broadcast_to(np.asarray(v, float), g.shape)
                          for v in rows], axis=1)
            if toe_set:
                tF0 = self._theta_f(p, np.zeros(1))[0]
                dq = np.array([float(v) for v in k["toe_q"](tF0, *p)])
                J = J + J[:, 12:13] * dq[None, :]
                J[:, 12] = 0.0  # q is re-chosen: its own tolerance drops out
        if basis == "links":
            J = J @ self.link_jacobian()
        return J

    def _theta_f(self, p, g) -> np.ndarray:
        Ax, Ay, Sx, Sy, _, _, Px, Py, _, _, r, pp, _ = p
        c, s = np.cos(g), np.sin(g)
        vx, vy = _rotate(Px - Ax, Py - Ay, c, s)
        eF = _branch(tuple(dyad_angle(Sx, Sy, Px, Py, r, pp, e)[0]
                           for e in (1, -1)), self._nominal_angle("F"))
        return np.asarray(dyad_angle(Sx, Sy, Ax + vx, Ay + vy, r, pp, eF)[0], float)


def _straight_f(v) -> float:
    """Angle of SF at straight ahead: F on both tie-rod circles (p about P,
    q about Q) and at r from S; the one of the two circle intersections
    (P, p), (S, r) that is nearest distance q from Q."""
    Ax, Ay, Sx, Sy, Dx, Dy, Px, Py, Qx, Qy, r, p, q = v
    best = None
    for e in (1, -1):
        th, _ = dyad_angle(Sx, Sy, Px, Py, r, p, e)
        th = float(th)
        miss = abs(math.hypot(Qx - Sx - r * math.cos(th),
                              Qy - Sy - r * math.sin(th)) - q)
        if best is None or miss < best[0]:
            best = (miss, th)
    return best[1]


def trapezoid_hardpoints(cp, track: float) -> dict[str, list[float]]:
    """K_L, K_R, A_L, A_R (m, [x, y]) of a Sec. 2 four-bar ``cp`` (anything
    with ``a1, a2, a3, a4, beta_deg``, lengths in a1) built at kingpin track
    ``track`` (m): A_L = B (AB = a2 at sigma1 = pi/2 - beta, eq. 7), A_R = C
    on the straight-ahead branch of :class:`kinsym.linkage.FourBar`, scaled
    by track / a1 and shifted by -track/2."""
    from kinsym.linkage import FourBar

    check_positive("track", track)
    fb = FourBar.from_links(cp.a1, cp.a2, cp.a3, cp.a4, math.radians(cp.beta_deg))
    B = fb.a * complex(math.cos(fb.sigma1_0), math.sin(fb.sigma1_0))
    C = fb.d + fb.b * complex(math.cos(fb.sigma2_0), math.sin(fb.sigma2_0))
    k, h = track / fb.d, track / 2
    return {"K_L": [-h, 0.0], "K_R": [h, 0.0],
            "A_L": [B.real * k - h, B.imag * k],
            "A_R": [C.real * k - h, C.imag * k]}


def trapezoid_from_point(cp, track: float, wheelbase: float,
                         phi1_deg: tuple[float, float], label: str = ""
                         ) -> Mechanism:
    """The trapezoid of a Sec. 2 critical point (:func:`trapezoid_hardpoints`)
    built at ``track`` (m), for the wanted angles of ``wheelbase`` (m),
    over kinsym's phi1 range ``phi1_deg`` (deg, positive right; the left
    wheel's range here is its mirror)."""
    check_positive("track", track)
    check_positive("wheelbase", wheelbase)
    lo, hi = phi1_deg
    check_interval("phi1_lo", lo, -89.0, hi)
    hp = trapezoid_hardpoints(cp, track)
    v = (*hp["K_L"], *hp["K_R"], *hp["A_L"], *hp["A_R"])
    L = math.hypot(v[4] - v[6], v[5] - v[7])
    aL, aR = math.hypot(v[4] - v[0], v[5]), math.hypot(v[6] - v[2], v[7])
    bL = math.atan2(v[4] - v[0], v[5])
    bR = math.atan2(-(v[6] - v[2]), v[7])
    return Mechanism("trapezoid", (*v, L), (track, aL, aR, bL, bR, L), wheelbase,
                     (-hi, -lo), label)


def sixbar_mechanism(sb, wheelbase: float, phi1_deg: tuple[float, float],
                     label: str = "") -> Mechanism:
    """The focal six-bar ``sb`` (:class:`kinsym.focal.FocalSixBar`, m) as
    hardpoints: A, S, D on the axle line, P, Q the arm ends straight ahead
    (:func:`kinsym.focal.reference`), r, p, q the links SF, PF, QF."""
    from kinsym.focal import reference

    check_positive("wheelbase", wheelbase)
    ref = reference(sb)
    h = sb.d / 2
    v = (-h, 0.0, sb.s - h, 0.0, h, 0.0, ref.P.real - h, ref.P.imag,
         ref.Q.real - h, ref.Q.imag, sb.r, sb.p, sb.q)
    bL = math.atan2(v[6] - v[0], v[7])
    bR = math.atan2(-(v[8] - v[4]), v[9])
    links = (sb.d, sb.s, sb.m, sb.n, sb.r, sb.p, sb.q, bL, bR)
    lo, hi = phi1_deg
    return Mechanism("sixbar", v, links, wheelbase, (-hi, -lo), label)


def _outer_ackermann(inner: float, track: float, wheelbase: float) -> float:
    """The outer wheel's angle (rad) of 100 % Ackermann for ``inner`` (rad):
    cot d_o - cot d_i = t / wheelbase (eq. 3a with the kingpins on the axle)."""
    return math.atan2(math.sin(inner) * wheelbase,
                      wheelbase * math.cos(inner) + track * math.sin(inner))


def rack_mechanism(rp, x=None, label: str = "") -> Mechanism:
    """The rack and pinion of a :class:`kinsym.rack.RackAndPinion` result
    ``rp`` as built: its six hardpoints (``rp.hardpoints_m``, or those of the
    design ``x`` = (a_x, a_y, p, h) in units of the track, e.g. one of
    ``rp.local_optima``, by :func:`kinsym.rack.hardpoints`) and both tie rods
    |A - R| straight ahead, for the wanted angles of ``rp.wheelbase_m`` over
    inner angles 0..``rp.max_inner_deg`` in both turns: the left wheel from
    the right turn's outer angle (Ackermann's at full inner lock) to the left
    turn's full lock. The error counted is the right wheel's against eq. 3a
    for the left wheel's angle, in both turns (the study's one convention)."""
    from kinsym.rack import hardpoints

    track, wb = float(rp.track_m), float(rp.wheelbase_m)
    check_positive("track_m", track)
    check_positive("wheelbase_m", wb)
    mx = check_interval("max_inner_deg", float(rp.max_inner_deg), 0.0, 80.0)
    hp = rp.hardpoints_m if x is None else hardpoints(tuple(x), track)
    v = tuple(float(c) for k in ("K_L", "K_R", "A_L", "A_R", "R_L", "R_R")
              for c in hp[k])
    if not all(math.isfinite(c) for c in v):
        raise InputError(f"hardpoints={hp!r} are not finite; allowed: finite m")
    ties = (math.hypot(v[4] - v[8], v[5] - v[9]),
            math.hypot(v[6] - v[10], v[7] - v[11]))
    nominal = (*v, *ties)
    lo = -math.degrees(_outer_ackermann(math.radians(mx), track, wb))
    return Mechanism("rack", nominal, nominal, wb, (lo, mx), label)
