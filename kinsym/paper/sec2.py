"""Sec. 2.4 audited: every kinsym number the printed example is compared with.

``audit()`` solves Dudita's and Fahey & Huston's examples at 50 digits, the
moments implied by the printed (12)-(13), the e_rms readings and the range
checks, once per process.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from functools import cache

import numpy as np

from kinsym.fourbar import paper
from kinsym.fourbar.derive_normality import coefficient_forms
from kinsym.fourbar.synthesis import FourBarSynthesis
from kinsym.symbols import MOMENT_NAMES

__all__ = ["Sec2Audit", "audit"]


@dataclass(frozen=True)
class Sec2Audit:
    """kinsym's side of Sec. 2.4 (lengths in a1, angles in deg).

    ``res``, ``cps``: Dudita's example (n = 40, 50 digits) and its critical
    points in the paper's order (decreasing y). ``M_corr``/``M_print`` and
    their residuals: the moments implied by the corrected / printed (12)-(13);
    ``pts_corr``: the points they give. ``fh``, ``fh_max``: Fahey & Huston's
    example and the max structural error of each critical point over
    Sec. 2.4.2's range. ``erms``: the e_rms readings of kinsym's roots 1-3
    (None where not assemblable); ``erms_paper_xy`` those of the printed
    roots; ``erms_candidate_printed``/``_range``: the candidate reading for
    Table 1's dimensions as printed and its rounding range. ``own_coeffs``:
    kinsym's normality coefficients, keyed like ``paper.PRINTED``.
    """

    res: FourBarSynthesis
    cps: list
    M_corr: np.ndarray
    resid_corr: np.ndarray
    M_print: np.ndarray
    resid_print: np.ndarray
    pts_corr: list[dict]
    fh: FourBarSynthesis
    fh_max: list[float]
    erms: list
    erms_paper_xy: list[dict]
    erms_candidate_printed: list[float]
    erms_candidate_range: list[tuple[float, float]]
    fh_readings: list[dict]
    own_coeffs: dict
    hi_for_rho: float
    rho_for_3089: float
    printed_octic_roots: list[float]
    gram_print: np.ndarray
    gram_corr: np.ndarray

    def as_dict(self) -> dict:
        """The same results keyed by field name (shallow)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


@cache
def audit() -> Sec2Audit:
    """Every kinsym number that Sec. 2.4 is compared against (cached)."""
    d = paper.DUDITA
    res = paper.dudita(digits=50)
    corr = paper.printed_coefficients(corrected=True)
    M_corr, resid_corr = paper.implied_moments(corr)
    M_print, resid_print = paper.implied_moments()
    fh = paper.fahey_huston(digits=50)
    fh_lo, fh_hi = paper.FAHEY_HUSTON["max_err_range"]
    cps = sorted(res.critical_points, key=lambda c: -c.y)  # paper orders by y
    forms = coefficient_forms()
    t1 = paper.TABLE1[:3]
    return Sec2Audit(
        res=res, cps=cps, M_corr=M_corr, resid_corr=resid_corr, M_print=M_print,
        resid_print=resid_print, pts_corr=paper.points_from_moments(M_corr), fh=fh,
        fh_max=[paper.max_error_over(c.x, c.y, 0.6, fh_lo, fh_hi)
                for c in fh.critical_points],
        erms=[paper.erms_definitions(c.x, c.y, d["rho"], *d["phi1_deg"], d["n"])
              if c.usable else None for c in cps],
        erms_paper_xy=[paper.erms_definitions(x, y, d["rho"], *d["phi1_deg"],
                                              d["n"])
                       for x, y in zip(paper.PRINTED_X[:3], paper.PRINTED_Y[:3],
                                       strict=True)],
        erms_candidate_printed=[paper.erms_sum_of_squares(t) for t in t1],
        erms_candidate_range=[paper.erms_rounding_range(t) for t in t1],
        fh_readings=paper.fahey_huston_readings(),
        # kinsym's normality coefficients for its data set, keyed like PRINTED
        own_coeffs={k: sum(w * res.moments[MOMENT_NAMES.index(m)]
                           for m, w in f.items()) for k, f in forms.items()},
        hi_for_rho=paper.range_end_for_rho(d["rho"]),
        rho_for_3089=paper.rho_for_range_end(d["printed_hi_sec241"]),
        printed_octic_roots=paper.printed_octic_real_roots(),
        gram_print=paper.gram_eigenvalues(M_print),
        gram_corr=paper.gram_eigenvalues(M_corr))
