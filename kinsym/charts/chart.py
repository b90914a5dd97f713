"""Design charts: the global optimum over a (rho, max inner angle) grid.

Each grid cell is one synthesis problem of Sec. 2.3 (n points uniform in
phi1 over the cell's range, see :mod:`kinsym.charts.grid` for the range
convention), solved by :func:`kinsym.fourbar.batch.synthesize_batch`. A cell
without a valid optimum is masked with a reason; its value is never shown.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from kinsym.charts.grid import check_values, phi1_limit_deg, range_for_max_inner
from kinsym.design.limits import N_RANGE as DESIGN_N_RANGE
from kinsym.errors import InputError, check_int, collect
from kinsym.fourbar import BATCH_REASONS, synthesize_chunks

__all__ = ["ChartData", "design_chart", "QUANTITIES", "REASON_SLUGS", "N_RANGE",
           "CSV_COLUMNS", "write_csv"]

# data points per cell: design's lower bound (a cell is valid exactly where
# kinsym design succeeds); the upper one bounds a chart's cost
N_RANGE = (DESIGN_N_RANGE[0], 1000)
# quantity -> (ChartData field, label with unit)
QUANTITIES = {
    "beta": ("beta_deg", "optimum beta (deg), eq. (17)"),
    "a2": ("a2", "a2/a1 = a4/a1, eq. (18)"),
    "max_err": ("error_max_deg", "max |structural error| (deg)"),
    "rms_err": ("error_rms_deg", "rms structural error (deg)"),
}
RANGE_INVALID = "range_invalid"
# the batch's status codes in order (ok, no minimum, ..., undecided) -> slug
REASON_SLUGS = dict(zip(sorted(BATCH_REASONS), (
    "ok", "no_minimum", "no_acceptable_minimum", "certify_failed",
    "root_count_mismatch", "non_finite", "count_undecided"), strict=True))
REASON_TEXT = {REASON_SLUGS[k]: v for k, v in BATCH_REASONS.items()} | {
    RANGE_INVALID: "phi1 range not admissible: hi >= acot(rho) or lo <= -90 deg"}
CSV_COLUMNS = ("rho", "max_inner_deg", "lo_deg", "hi_deg", "valid", "reason",
               "beta_deg", "a2", "a3", "rms_err_deg", "max_err_deg", "n_real",
               "n_minima")


@dataclass(frozen=True)
class ChartData:
    """A design chart; 2-D arrays are indexed [i_rho, j_max_inner].

    Value fields are masked arrays (masked where ``valid`` is False, data 0.0,
    never NaN); ``reason`` holds a slug of REASON_TEXT per cell. Lengths are
    in the unit of a1; angles in degrees.
    """

    rho: np.ndarray  # (R,)
    max_inner_deg: np.ndarray  # (M,)
    n: int
    lo_deg: np.ndarray  # (R, M) = -max_inner
    hi_deg: np.ndarray  # (R, M): phi2(hi) = max_inner, eq. (3a)
    valid: np.ndarray  # (R, M) bool
    reason: np.ndarray  # (R, M) str
    beta_deg: np.ma.MaskedArray
    a2: np.ma.MaskedArray
    a3: np.ma.MaskedArray  # signed coupler (negative: crossed)
    error_rms_deg: np.ma.MaskedArray
    error_max_deg: np.ma.MaskedArray
    n_real: np.ndarray  # (R, M) int: distinct real roots of the octic (16)
    n_minima: np.ndarray  # (R, M) int
    ill_conditioned: np.ndarray  # (R, M) bool: kind may hinge on float64 rounding

    @property
    def shape(self) -> tuple[int, int]:
        return self.valid.shape

    def quantity(self, name: str) -> np.ma.MaskedArray:
        if name not in QUANTITIES:
            raise InputError(f"quantity={name!r} is unknown; allowed: "
                             f"{', '.join(QUANTITIES)}")
        return getattr(self, QUANTITIES[name][0])

    def label(self, name: str) -> str:
        """The axis label of quantity ``name``, with its unit and equation."""
        self.quantity(name)  # raises InputError for unknown names
        return QUANTITIES[name][1]

    def masked_counts(self) -> dict[str, int]:
        slugs, counts = np.unique(self.reason[~self.valid], return_counts=True)
        return {str(s): int(c) for s, c in zip(slugs, counts, strict=True)}

    def rows(self):
        """One dict per grid point, rho-major, with CSV_COLUMNS keys; masked
        values are empty strings."""
        R, M = self.shape
        for i in range(R):
            for j in range(M):
                ok = bool(self.valid[i, j])

                def val(a, i=i, j=j, ok=ok):
                    return repr(float(a.data[i, j])) if ok else ""

                yield {"rho": repr(float(self.rho[i])),
                       "max_inner_deg": repr(float(self.max_inner_deg[j])),
                       "lo_deg": repr(float(self.lo_deg[i, j])),
                       "hi_deg": repr(float(self.hi_deg[i, j])),
                       "valid": int(ok), "reason": self.reason[i, j],
                       "beta_deg": val(self.beta_deg), "a2": val(self.a2),
                       "a3": val(self.a3), "rms_err_deg": val(self.error_rms_deg),
                       "max_err_deg": val(self.error_max_deg),
                       "n_real": int(self.n_real[i, j]),
                       "n_minima": int(self.n_minima[i, j])}


def design_chart(rho_values, max_inner_values, n: int = 40, *,
                 workers: int | None = 1, client=None, chunk: int | None = None,
                 progress=None) -> ChartData:
    """The assemblable global optimum (eq. 10a) on every (rho, m) grid point.

    Parameters
    ----------
    rho_values : b/a values (eq. 3b), strictly increasing, each in
        :data:`kinsym.design.vehicle.RHO_RANGE` ([1e-6, 10], design's rule).
    max_inner_values : maximum inner-wheel angles m in degrees, strictly
        increasing, each in (0, 89). The cell's range is lo = -m, hi with
        phi2(hi) = m (see :mod:`kinsym.charts.grid`).
    n : data points per cell, uniform in phi1, ends included (5..1000).
    workers : threads for synthesize_batch (None = all cores), local runs.
    client : None (run here), a Dask ``distributed.Client`` or a scheduler
        address ``tcp://HOST:PORT``: the cells' chunks are mapped onto it
        (:mod:`kinsym.fourbar.distributed`; needs ``kinsym[dask]``).
    chunk : cells per chunk (default: about 50 chunks, at least 256 cells).
    progress : object with ``update(k)`` told of each finished chunk.

    A valid cell is one where ``kinsym design`` succeeds for any vehicle of
    that rho and maximum inner angle: the four-bar stage is the one that can
    refuse in the default chain mode (tested over a grid of vehicles).

    Returns
    -------
    ChartData, cell (i, j) equal to ``synthesize(rho[i], (lo, hi), n,
    digits=None)``'s global minimum where valid.
    """
    (r, mm), n = collect([(check_values, rho_values, max_inner_values),
                          (check_int, "n", n, *N_RANGE)])
    R, M = np.meshgrid(r, mm, indexing="ij")
    lo, hi = range_for_max_inner(R, M)
    ok_range = (lo > -90) & (hi > 0) & (hi < phi1_limit_deg(R))
    shape = R.shape
    reason = np.full(shape, RANGE_INVALID, dtype=object)
    vals = {f: np.zeros(shape) for f in ("beta_deg", "a2", "a3", "error_rms_deg",
                                         "error_max_deg")}
    n_real, n_min = np.zeros(shape, dtype=int), np.zeros(shape, dtype=int)
    ill = np.zeros(shape, dtype=bool)
    if ok_range.any():
        cells = int(ok_range.sum())
        size = chunk if chunk is not None else max(256, -(-cells // 50))
        res = synthesize_chunks(R[ok_range], lo[ok_range], hi[ok_range], n,
                                client=client, chunk=size, progress=progress,
                                workers=workers)
        reason[ok_range] = [REASON_SLUGS[int(c)] for c in res.reason]
        for f in vals:
            vals[f][ok_range] = np.ma.getdata(getattr(res, f))
        n_real[ok_range], n_min[ok_range] = res.n_real, res.n_minima
        ill[ok_range] = res.ill_conditioned
    valid = reason == "ok"
    masked = {f: np.ma.MaskedArray(np.where(valid, v, 0.0), mask=~valid)
              for f, v in vals.items()}
    return ChartData(rho=r, max_inner_deg=mm, n=n, lo_deg=lo, hi_deg=hi,
                     valid=valid, reason=reason.astype(str), n_real=n_real,
                     n_minima=n_min, ill_conditioned=ill, **masked)


def write_csv(data: ChartData, path: str | Path) -> Path:
    """DIR/chart.csv: one row per grid point, columns CSV_COLUMNS."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=CSV_COLUMNS)
        w.writeheader()
        w.writerows(data.rows())
    return path
