"""An independent position analysis of hardpoint steering linkages, written
from the conventions alone (no kinsym code): ground plane in metres, x lateral
(positive right), y forward, kingpins K_L = (-t/2, 0) and K_R = (t/2, 0); a
steer angle is positive for a left turn; the steering error is the outer
wheel's angle minus 100 % Ackermann's outer angle for the same inner angle
(cot d_o - cot d_i = t / wheelbase); the transmission angle is the angle
between tie rod and steering arm at the arm's ball joint, folded to
min(mu, 180 - mu). Each joint is found by intersecting two circles and
continued from straight ahead by nearness."""

from __future__ import annotations

import math

import numpy as np


def _rot(p, k, a):
    c, s = math.cos(a), math.sin(a)
    return (k[0] + c * (p[0] - k[0]) - s * (p[1] - k[1]),
            k[1] + s * (p[0] - k[0]) + c * (p[1] - k[1]))


def _circles(c0, r0, c1, r1):
    dx, dy = c1[0] - c0[0], c1[1] - c0[1]
    d = math.hypot(dx, dy)
    a = (r0 * r0 - r1 * r1 + d * d) / (2 * d)
    h2 = r0 * r0 - a * a
    if h2 < 0:
        raise ValueError("the linkage does not assemble")
    h = math.sqrt(h2)
    mx, my = c0[0] + a * dx / d, c0[1] + a * dy / d
    return [(mx + h * dy / d, my - h * dx / d), (mx - h * dy / d, my + h * dx / d)]


def _turned(p, k, p0):
    a = (math.atan2(p[1] - k[1], p[0] - k[0])
         - math.atan2(p0[1] - k[1], p0[0] - k[0]))
    return math.atan2(math.sin(a), math.cos(a))


def _mu(other, a, k):
    u = (other[0] - a[0], other[1] - a[1])
    v = (k[0] - a[0], k[1] - a[1])
    c = (u[0] * v[0] + u[1] * v[1]) / (math.hypot(*u) * math.hypot(*v))
    m = math.degrees(math.acos(max(-1.0, min(1.0, c))))
    return min(m, 180.0 - m)


def simulate(hp: dict, wheelbase: float, max_inner_deg: float, n: int = 4001
             ) -> tuple[float, float, float | None]:
    """(max |steering error| deg, least folded transmission angle deg, rack
    stroke m or None) of a trapezoid (K_L, K_R, A_L, A_R) or a rack and
    pinion (plus R_L, R_R on a rack that translates along x), both turns."""
    rack = "R_L" in hp
    t = hp["K_R"][0] - hp["K_L"][0]
    worst, mu_min, stroke = 0.0, 90.0, 0.0
    for side in ("left", "right"):
        # a right turn is a left turn of the mirror image x -> -x
        def m(key, side=side):
            if side == "left":
                return tuple(hp[key])
            other = {"L": "R", "R": "L"}[key[-1]]
            x, y = hp[key[:-1] + other]
            return (-x, y)

        kL, kR, aL, aR = m("K_L"), m("K_R"), m("A_L"), m("A_R")
        if rack:
            rL, rR = m("R_L"), m("R_R")
            tie_l, tie_r = math.dist(aL, rL), math.dist(aR, rR)
        tie, arm_r = math.dist(aL, aR), math.dist(aR, kR)
        prev, s = aR, 0.0
        for di in np.linspace(0.0, math.radians(max_inner_deg), n):
            a_l = _rot(aL, kL, di)
            if rack:
                dy = a_l[1] - rL[1]
                root = math.sqrt(tie_l * tie_l - dy * dy)
                s = min((a_l[0] - rL[0] - root, a_l[0] - rL[0] + root),
                        key=lambda v, s=s: abs(v - s))
                centre, r = (rR[0] + s, rR[1]), tie_r
            else:
                centre, r = a_l, tie
            p = min(_circles(kR, arm_r, centre, r), key=lambda q: math.dist(q, prev))
            prev = p
            ack = math.atan2(math.sin(di), math.cos(di) + t / wheelbase * math.sin(di))
            worst = max(worst, abs(math.degrees(_turned(p, kR, aR) - ack)))
            if rack:
                mus = (_mu((rL[0] + s, rL[1]), a_l, kL), _mu(centre, p, kR))
            else:
                mus = (_mu(p, a_l, kL), _mu(a_l, p, kR))
            mu_min = min(mu_min, *mus)
        stroke += abs(s)
    return worst, mu_min, (stroke if rack else None)
