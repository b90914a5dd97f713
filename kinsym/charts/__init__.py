"""Design charts beyond the paper: the optimum steering four-bar of Sec. 2.3
over a grid of rho and maximum inner-wheel angle, locally or on a Dask
cluster.

>>> from kinsym.charts import design_chart
>>> d = design_chart([0.4, 0.5], [35.0, 40.0], n=20)
>>> d.shape, bool(d.valid.all())
((2, 2), True)
"""

from kinsym.charts.chart import (
    CSV_COLUMNS,
    QUANTITIES,
    REASON_TEXT,
    ChartData,
    design_chart,
    write_csv,
)
from kinsym.charts.grid import parse_spec, range_for_max_inner

__all__ = ["ChartData", "design_chart", "write_csv", "parse_spec",
           "range_for_max_inner", "QUANTITIES", "CSV_COLUMNS", "REASON_TEXT"]
