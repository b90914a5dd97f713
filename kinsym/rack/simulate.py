"""Position analysis of the symmetric rack-and-pinion from the derived loops.

A design is x = (a_x, a_y, p, h) in units of the track t (left arm and left
rack joint relative to K_L, :mod:`kinsym.rack.derive`).  A left turn drives
the left (inner) wheel: the left loop, quadratic in s, gives the rack travel
on the root through s = 0 straight ahead; the right loop, linear in
(cos, sin) of the right wheel, gives the outer angle on the branch through 0.
A right turn is the same with the sides swapped.  The steering error is the
outer angle minus the target's, the transmission angle the one between tie
rod and arm at A, folded to min(mu, 180 deg - mu); the left arm over both
turns sees every angle the right arm sees (mirror symmetry).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinsym.rack.kernels import kernels

__all__ = ["Motion", "errors_many", "simulate", "simulate_many"]


@dataclass(frozen=True)
class Motion:
    """Over the inner angles ``inner`` (rad): rack travel of the left and the
    right turn (units of t), the outer angles (signed, rad), the errors
    (rad), the folded transmission angles at the left arm (rad) and whether
    the linkage assembles everywhere."""

    inner: np.ndarray
    s_left: np.ndarray
    s_right: np.ndarray
    outer_left: np.ndarray
    outer_right: np.ndarray
    error_left: np.ndarray
    error_right: np.ndarray
    mu: np.ndarray
    assembles: bool

    @property
    def max_error(self) -> float:
        if not self.assembles:
            return float("inf")
        return float(max(np.abs(self.error_left).max(),
                         np.abs(self.error_right).max()))


def _small_root(b, c):
    """The root of s^2 + b s + c through s = 0 (c = 0), without cancellation."""
    disc = b * b - 4 * c
    with np.errstate(all="ignore"):
        s = -2 * c / (b + np.copysign(np.sqrt(disc), b))
    return np.where(disc >= 0, s, np.nan)


def _angle(P, Q, R):
    """The solution of P cos d + Q sin d + R = 0 through d = 0 straight ahead
    (where R + P = 0): in t = tan(d/2), (R - P) t^2 + 2 Q t + (R + P) = 0,
    whose small root stays on that branch while Q keeps its sign (the two
    roots swap only through Q = 0, a dead point)."""
    disc = Q * Q + P * P - R * R
    with np.errstate(all="ignore"):
        t = -(R + P) / (Q + np.copysign(np.sqrt(disc), Q))
    return np.where(disc >= 0, 2 * np.arctan(t), np.nan)


def simulate(x, inner: np.ndarray, outer_target: np.ndarray) -> Motion:
    """Both turns of design ``x`` over ``inner`` (rad, >= 0) against the
    target outer angles ``outer_target`` (rad, same shape)."""
    K = kernels()
    x = tuple(float(v) for v in x)
    di = np.asarray(inner, float)
    ci, si = np.cos(di), np.sin(di)
    # left turn: left wheel at +di
    b, c = K.left_in_s(ci, si, *x)
    sl = _small_root(np.asarray(b, float), np.asarray(c, float))
    dr = _angle(*(np.asarray(v, float) + 0 * di for v in K.right_trig(sl, *x)))
    # right turn: right wheel at -di
    b, c = K.right_in_s(ci, -si, *x)
    sr = _small_root(np.asarray(b, float), np.asarray(c, float))
    dl = _angle(*(np.asarray(v, float) + 0 * di for v in K.left_trig(sr, *x)))
    do = np.asarray(outer_target, float)
    mus = []
    for d, s in ((di, sl), (dl, sr)):
        dot, cross = K.arm(np.cos(d), np.sin(d), s, *x)
        mus.append(np.arctan2(np.abs(cross), np.abs(dot)) + 0 * di)
    mu = np.concatenate(mus)
    # one branch throughout: no dead point (Q = 0) inside the travel
    q0 = [np.sign(np.asarray(K.right_trig(sl, *x)[1]) + 0 * di),
          np.sign(np.asarray(K.left_trig(sr, *x)[1]) + 0 * di)]
    ok = bool(all(np.all(q == q[0]) and q[0] != 0 for q in q0)
              and np.all(np.isfinite(sl)) and np.all(np.isfinite(sr))
              and np.all(np.isfinite(dr)) and np.all(np.isfinite(dl))
              and np.all(np.isfinite(mu)))
    return Motion(di, sl, sr, dr, dl, dr - do, dl + do, mu, ok)


def _rows(v, shape):
    return np.broadcast_to(np.asarray(v, float), shape)


def errors_many(X, inner: np.ndarray, outer_target: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Both turns of the N designs in the rows of ``X`` (N, 4) at once, as
    :func:`simulate` does for one: the signed errors [left turn, right
    turn] (N, 2n), the folded transmission angles (N, 2n) (rad) and whether
    each design assembles over the travel (N,)."""
    K = kernels()
    X = np.asarray(X, float)
    if X.ndim != 2 or X.shape[1] != 4:
        raise ValueError(f"X has shape {X.shape}; allowed: (N, 4)")
    x = [X[:, i:i + 1] for i in range(4)]
    di = np.asarray(inner, float)[None, :]
    shape = (len(X), di.shape[1])
    ci, si = np.cos(di), np.sin(di)
    do = np.asarray(outer_target, float)[None, :]
    with np.errstate(all="ignore"):
        b, c = (_rows(v, shape) for v in K.left_in_s(ci, si, *x))
        sl = _small_root(b, c)
        Pr = [_rows(v, shape) for v in K.right_trig(sl, *x)]
        dr = _angle(*Pr)
        b, c = (_rows(v, shape) for v in K.right_in_s(ci, -si, *x))
        sr = _small_root(b, c)
        Pl = [_rows(v, shape) for v in K.left_trig(sr, *x)]
        dl = _angle(*Pl)
        mus = []
        for d, s in ((np.broadcast_to(di, shape), sl), (dl, sr)):
            dot, cross = (_rows(v, shape) for v in K.arm(np.cos(d), np.sin(d),
                                                         s, *x))
            mus.append(np.arctan2(np.abs(cross), np.abs(dot)))
        mu = np.concatenate(mus, axis=1)
        err = np.concatenate([dr - do, dl + do], axis=1)
    ok = np.ones(len(X), bool)
    for q in (np.sign(Pr[1]), np.sign(Pl[1])):
        ok &= np.all(q == q[:, :1], axis=1) & (q[:, 0] != 0)
    for a in (sl, sr, dr, dl, mu):
        ok &= np.all(np.isfinite(a), axis=1)
    return err, mu, ok


def simulate_many(X, inner: np.ndarray, outer_target: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(max |error| (N,), min folded mu (N,), assembles (N,)) in rad of the
    designs in the rows of ``X`` (N, 4), with (inf, 0) where a design does
    not assemble over the travel (the values of
    :func:`kinsym.rack.optimum.objective`, one design at a time)."""
    err, mu, ok = errors_many(np.atleast_2d(np.asarray(X, float)), inner,
                              outer_target)
    with np.errstate(all="ignore"):
        emax = np.where(ok, np.abs(err).max(axis=1), np.inf)
        mmin = np.where(ok, mu.min(axis=1), 0.0)
    return emax, mmin, ok
