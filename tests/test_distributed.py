"""Chunked and Dask-distributed batch synthesis and charts."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from kinsym.charts import design_chart
from kinsym.errors import InputError
from kinsym.fourbar.batch import synthesize_batch
from kinsym.fourbar.distributed import (
    chunk_bounds,
    concat_results,
    connect,
    synthesize_chunks,
)

RHO = np.linspace(0.2, 1.4, 7)
MAX_INNER = np.linspace(30.0, 60.0, 5)


def _same(a, b, rtol: float = 0.0) -> None:
    """Field by field: masks, counts and codes exactly; float values to rtol
    (a chunk's vectorized Newton may stop one rounding apart, ~1e-14)."""
    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if not isinstance(x, np.ndarray):
            assert x == y, f.name
            continue
        np.testing.assert_array_equal(np.ma.getmaskarray(x), np.ma.getmaskarray(y),
                                      err_msg=f.name)
        dx, dy = np.ma.getdata(x), np.ma.getdata(y)
        if dx.dtype.kind == "f":
            np.testing.assert_allclose(dx, dy, rtol=rtol, atol=rtol * 1e-3,
                                       err_msg=f.name)
        else:
            np.testing.assert_array_equal(dx, dy, err_msg=f.name)


def test_chunk_bounds_cover_in_order():
    assert chunk_bounds(7, 3) == [(0, 3), (3, 6), (6, 7)]
    assert chunk_bounds(0, 3) == []
    with pytest.raises(InputError, match="chunk"):
        chunk_bounds(5, 0)


def test_local_chunks_equal_one_batch():
    rho = np.array([0.3, 0.46, 0.6, 0.9, 1.2])
    whole = synthesize_batch(rho, -40.0, 25.0, 30)
    _same(synthesize_chunks(rho, -40.0, 25.0, 30, chunk=2), whole, rtol=1e-10)


def test_concat_keeps_per_case_fields():
    a = synthesize_batch([0.46], -40.0, 30.0, 20)
    b = synthesize_batch([0.46], -40.0, 30.0, 25)
    both = concat_results([a, b])
    assert list(both.n) == [20, 25]
    assert both.x[1] == b.x[0] and both.x[0] == a.x[0]
    with pytest.raises(InputError, match="empty"):
        concat_results([])


@pytest.mark.parametrize("addr", ["localhost:8786", "tcp://", "http://h:1", "", 5])
def test_bad_scheduler_address(addr):
    with pytest.raises(InputError, match="scheduler"):
        connect(addr)


def test_unreachable_scheduler_is_one_line_error():
    pytest.importorskip("distributed")
    with pytest.raises(InputError, match="cannot be reached"):
        connect("tcp://127.0.0.1:9", timeout=1.0)


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1,
                                  host="127.0.0.1", dashboard_address=None,
                                  processes=True) as lc, \
            distributed.Client(lc) as client:
        yield client


def test_chart_on_local_cluster_equals_local_chart(cluster):
    assert len(cluster.scheduler_info()["workers"]) == 2
    remote = design_chart(RHO, MAX_INNER, n=30, client=cluster, chunk=6)
    # the same chunks here: every cell identical, bit for bit
    _same(remote, design_chart(RHO, MAX_INNER, n=30, chunk=6))
    # one local batch: same cells up to the last bits
    _same(remote, design_chart(RHO, MAX_INNER, n=30, chunk=10**6), rtol=1e-9)
    assert remote.valid.sum() > 0


def test_batch_on_cluster_by_address(cluster):
    addr = cluster.scheduler.address
    rho = np.linspace(0.3, 0.9, 9)
    _same(synthesize_chunks(rho, -35.0, 25.0, 20, client=addr, chunk=4),
          synthesize_batch(rho, -35.0, 25.0, 20), rtol=1e-10)


def test_without_dask_everything_runs_locally(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)  # import fails
    with pytest.raises(InputError, match=r"kinsym\[dask\]"):
        connect("tcp://127.0.0.1:8786")
    assert design_chart([0.46], [40.0], n=20).valid.all()


def test_chart_cli_with_scheduler_equals_local(cluster, tmp_path, capsys):
    from kinsym.cli import main

    args = ["chart", "--rho", "0.3:0.6:3", "--max-inner", "30:50:3", "--n", "20",
            "--json"]
    assert main([*args, "--out", str(tmp_path / "local")]) == 0
    assert main([*args, "--out", str(tmp_path / "dask"), "--scheduler",
                 cluster.scheduler.address]) == 0
    capsys.readouterr()
    local = (tmp_path / "local" / "chart.csv").read_text().splitlines()
    remote = (tmp_path / "dask" / "chart.csv").read_text().splitlines()
    assert len(local) == 10 and local[0] == remote[0]
    for a, b in zip(local[1:], remote[1:], strict=True):
        x, y = a.split(","), b.split(",")
        assert x[:6] == y[:6]  # grid, range, validity, reason
        for u, v in zip(x[6:], y[6:], strict=True):
            assert float(u or 0) == pytest.approx(float(v or 0), rel=1e-9, abs=1e-12)


def test_chart_cli_bad_scheduler_exits_2(capsys):
    from kinsym.cli import main

    rc = main(["chart", "--rho", "0.4", "--max-inner", "40", "--scheduler",
               "127.0.0.1:8786"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "scheduler" in err[0]
