"""Transmission angle and quality of the spherical four-bar, derived (cf. eq. 30).

The transmission angle mu is the angle at the coupler-output joint V between
the planes (V, U) and (V, W): cos(mu) = (v x u).(v x w)/(|v x u| |v x w|).
Lagrange's identity, the closure u . v = cos(alpha3) and v . w = cos(alpha4)
give cos(mu) = (u.w - cos(alpha3) cos(alpha4))/(sin(alpha3) sin(alpha4)), and
the Sutherland-Roth index is |sin(mu)|.  The transmission quality is the mean
of sin^2(mu) over an input interval [t_a, t_b], integrated in closed form.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from kinsym.derived import Derivation
from kinsym.spherical.derive_io import Th, alpha1, alpha2, alpha3, alpha4, unit_vectors

__all__ = ["t_a", "t_b", "Transmission", "derive"]

t_a, t_b = sp.symbols("t_a t_b", real=True)


def _dot(p, q) -> sp.Expr:
    return sp.expand((p.T * q)[0])


@dataclass(frozen=True)
class Transmission(Derivation):
    """``u_w`` = u.e_W, ``v_w`` = v.e_W, ``cos_mu`` (in Th and the alphas) and
    ``quality`` = mean of sin^2(mu) over Th in [t_a, t_b]."""

    SYMBOLS = (Th, alpha1, alpha2, alpha3, alpha4, t_a, t_b)

    u_w: sp.Expr
    v_w: sp.Expr
    cos_mu: sp.Expr
    quality: sp.Expr

    def residuals(self):
        uv = unit_vectors()
        u, v, w = uv["u"], uv["v"], uv["eW"]
        integral = sp.cancel(self.quality * (t_b - t_a))
        return {
            "u.w": self.u_w - _dot(u, w),
            "v.w": self.v_w - _dot(v, w),
            "cos(mu)": self.cos_mu * sp.sin(alpha3) * sp.sin(alpha4)
            - (self.u_w - sp.cos(alpha3) * self.v_w),
            "d/dt_b of the integral": sp.diff(integral, t_b)
            - (1 - self.cos_mu**2).subs(Th, t_b),
            "integral from t_a to t_a": integral.subs(t_b, t_a),
        }


def derive() -> Transmission:
    uv = unit_vectors()
    u_w = sp.simplify(_dot(uv["u"], uv["eW"]))
    v_w = sp.simplify(_dot(uv["v"], uv["eW"]))
    cos_mu = (u_w - sp.cos(alpha3) * v_w) / (sp.sin(alpha3) * sp.sin(alpha4))
    q = sp.simplify(sp.integrate(1 - cos_mu**2, (Th, t_a, t_b)) / (t_b - t_a))
    return Transmission(u_w, v_w, cos_mu, q)
