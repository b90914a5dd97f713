"""An independent reference for the octic's real-root count: a Sturm
sequence in exact rationals on the exact octic of high-precision moments."""

from __future__ import annotations

import flint

from kinsym.fourbar import certify
from kinsym.fourbar.data import moments_mpctx, phi_mpctx
from kinsym.fourbar.kernels import mp_context

FOLD = 0.5176549492678945  # rho of a fold on Dudita's range (two points merge)


def sturm_count(r) -> int:
    """Distinct real roots of the exact polynomial r (highest first) by a
    Sturm sequence in exact rationals (independent of root isolation)."""
    p = flint.fmpq_poly(list(reversed(r)))
    seq = [p, p.derivative()]
    while seq[-1].degree() > 0:
        seq.append(-(seq[-2] % seq[-1]))
    seq = [s for s in seq if s != 0]
    lead = [s[s.degree()] for s in seq]

    def changes(signs):
        signs = [v for v in signs if v != 0]
        return sum(1 for a, b in zip(signs, signs[1:], strict=False)
                   if (a > 0) != (b > 0))

    at_minus = changes([v if s.degree() % 2 == 0 else -v
                        for s, v in zip(seq, lead, strict=True)])
    return at_minus - changes(lead)


def reference_count(rho, phi1_deg, n, dps=400) -> int:
    """Sturm count of the exact octic of the moments at ``dps`` digits."""
    with mp_context(dps) as ctx:
        p1, p2 = phi_mpctx(ctx, rho, *phi1_deg, n)
        M = moments_mpctx(ctx, p1, p2)
    return sturm_count(certify.exact_octic(M))
