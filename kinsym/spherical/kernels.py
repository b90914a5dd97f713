"""Every numeric kernel of Sec. 4, lambdified once from :func:`derivation`.

Argument order: unknown or angle first, then parameters; angles in rad,
lengths in m; k = (k1, k2, k3, k4) and alphas = (alpha1, ..., alpha4) tuples.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

from kinsym.derived import kernel
from kinsym.spherical.derivation import Ga, Th, derivation, k1, k2, k3, k4, kappa
from kinsym.spherical.derive_io import ALPHAS, KS, alpha1, unit_vectors
from kinsym.spherical.derive_transmission import t_a, t_b
from kinsym.symbols import a, b, phi1

__all__ = ["SphericalKernels", "kernels"]


@dataclass(frozen=True)
class SphericalKernels:
    """``R``, ``kappa``, ``cot_phi2`` (phi1, a, b); ``phi1_of_kappa`` (kappa,
    a, b); ``k_of_alpha(*alphas)`` -> k; ``out(Th, k)`` -> [A, B, C] and
    ``inp(Ga, k)`` -> [A', B', C'] (eq. 34 collected); ``F((Th, Ga), k)``;
    ``mobility(k)`` -> g_in(1), g_in(-1), g_out(1), g_out(-1);
    ``cos_mu(Th, alphas)``; ``quality((t_a, t_b), alphas)``;
    ``inverse((k1, k2, k4), alpha1)`` -> [alpha2, alpha4, cos(alpha3)];
    ``regressors((Th, Ga), k3)`` -> [phi1, phi2, phi4, b0];
    ``axes((Th, Ga), alphas)`` -> [eT, eW, u, v]."""

    R: Callable
    kappa: Callable
    cot_phi2: Callable
    phi1_of_kappa: Callable
    k_of_alpha: Callable
    out: Callable
    inp: Callable
    F: Callable
    mobility: Callable
    cos_mu: Callable
    quality: Callable
    inverse: Callable
    regressors: Callable
    axes: Callable


@cache
def kernels() -> SphericalKernels:
    D = derivation()
    v, pos, inv, t = D.vehicle, D.position, D.inversion, D.transmission
    uv = unit_vectors()
    return SphericalKernels(
        kernel((phi1, a, b), v.R),
        kernel((phi1, a, b), v.kappa),
        kernel((phi1, a, b), v.cot_phi2),
        kernel((kappa, a, b), v.phi1_of_kappa),
        kernel(ALPHAS, list(D.io.k)),
        kernel((Th, KS), [pos.A, pos.B, pos.C]),
        kernel((Ga, KS), [pos.Ai, pos.Bi, pos.Ci]),
        kernel(((Th, Ga), KS), D.io.F),
        kernel((KS,), list(D.mobility.ends)),
        kernel((Th, ALPHAS), t.cos_mu),
        kernel(((t_a, t_b), ALPHAS), t.quality),
        kernel(((k1, k2, k4), alpha1), [inv.alpha2, inv.alpha4, inv.cos_alpha3]),
        kernel(((Th, Ga), k3), [*D.regressors.phi, D.regressors.b0]),
        kernel(((Th, Ga), ALPHAS), [uv[n] for n in ("eT", "eW", "u", "v")]),
    )
