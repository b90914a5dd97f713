"""Chunked and Dask-distributed batch synthesis and charts.

The cluster is what a user starts: a real ``dask scheduler`` and two ``dask
worker --nthreads 1`` processes on 127.0.0.1 (free ports; each worker named
by its address, as on a real cluster), started and stopped here. The test
process never has a default Dask client, so code that leans on one fails
here as it would for a user.
"""

from __future__ import annotations

import dataclasses
import os
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest

from kinsym.charts import design_chart
from kinsym.errors import ClusterError, InputError
from kinsym.fourbar.batch import synthesize_batch
from kinsym.fourbar.distributed import (
    chunk_bounds,
    concat_results,
    connect,
    synthesize_chunks,
)
from tests.conftest import REPO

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


DASK = [sys.executable, "-m", "dask"]
START_TIMEOUT = 60.0  # s for the scheduler and the workers to come up


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _env(**extra) -> dict:
    env = {**os.environ, "PYTHONPATH": str(REPO), "MPLBACKEND": "Agg", **extra}
    env.pop("DASK_SCHEDULER_ADDRESS", None)
    return env


class RealCluster:
    """``dask scheduler`` plus ``dask worker`` processes (no nanny: the
    process that is killed is the worker itself)."""

    def __init__(self, workers: int = 2, **scheduler_env):
        port = _free_port()
        self.address = f"tcp://127.0.0.1:{port}"
        self.procs: list[subprocess.Popen] = []
        self.scheduler = self._start(
            [*DASK, "scheduler", "--host", "127.0.0.1", "--port", str(port),
             "--no-dashboard"], _env(**scheduler_env))
        self.workers = [self._start(
            [*DASK, "worker", self.address, "--nthreads", "1", "--no-nanny",
             "--host", "127.0.0.1", "--no-dashboard"], _env())
            for _ in range(workers)]
        self.client = self.connect()
        self.client.wait_for_workers(workers, timeout=START_TIMEOUT)

    def _start(self, argv, env) -> subprocess.Popen:
        p = subprocess.Popen(argv, env=env, cwd=REPO, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, start_new_session=True)
        self.procs.append(p)
        return p

    def connect(self):
        from distributed import Client

        deadline = time.monotonic() + START_TIMEOUT
        while True:
            try:
                return Client(self.address, timeout=5, set_as_default=False)
            except OSError:
                if time.monotonic() > deadline:
                    raise

    def worker_addresses(self) -> list[str]:
        return sorted(self.client.scheduler_info()["workers"])

    def pid_of(self, address: str) -> int:
        return self.client.run(os.getpid, workers=[address])[address]

    def close(self) -> None:
        try:
            self.client.close()
        finally:
            for p in reversed(self.procs):
                if p.poll() is None:
                    p.terminate()
            for p in self.procs:
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()


@pytest.fixture(scope="module")
def cluster():
    pytest.importorskip("distributed")
    c = RealCluster(2)
    try:
        # warm: every worker imports kinsym once, outside the measured sweeps
        c.client.run(lambda: __import__("kinsym.fourbar.batch").__name__)
        yield c
    finally:
        c.close()


@pytest.mark.cluster
def test_no_default_client_in_the_test_process(cluster):
    from distributed.client import _get_global_client

    assert _get_global_client() is None


@pytest.mark.cluster
def test_workers_are_named_by_their_address(cluster):
    info = cluster.client.scheduler_info()["workers"]
    assert len(info) == 2
    assert all(w["name"] == addr for addr, w in info.items())


def _chunk_workers(client, since: float) -> dict[str, str]:
    """chunk key -> address of the worker that ran it, from the scheduler's
    task stream."""
    stream = client.get_task_stream(start=since)
    return {t["key"]: t["worker"] for t in stream
            if str(t["key"]).startswith("kinsym-chunk-")}


@pytest.mark.cluster
def test_chart_on_the_cluster_equals_local_and_uses_both_workers(cluster):
    client = cluster.client
    client.get_task_stream()  # the scheduler records tasks from here on
    t0 = time.time()
    remote = design_chart(RHO, MAX_INNER, n=30, client=client, chunk=3)
    ran = _chunk_workers(client, t0)
    assert len(ran) == -(-RHO.size * MAX_INNER.size // 3)  # every chunk, once
    assert set(ran.values()) == set(cluster.worker_addresses())
    # the same chunks here: every cell identical, bit for bit
    _same(remote, design_chart(RHO, MAX_INNER, n=30, chunk=3))
    # one local batch: same cells up to the last bits
    _same(remote, design_chart(RHO, MAX_INNER, n=30, chunk=10**6), rtol=1e-9)
    assert remote.valid.sum() > 0


@pytest.mark.cluster
def test_options_reach_synthesize_batch_on_the_cluster(cluster):
    rho = np.linspace(0.3, 0.9, 9)
    remote = synthesize_chunks(rho, -35.0, 25.0, 20, client=cluster.client,
                               chunk=4, n_eval=101, workers=2)
    local = synthesize_batch(rho, -35.0, 25.0, 20, n_eval=101)
    _same(remote, local, rtol=1e-10)
    default = synthesize_batch(rho, -35.0, 25.0, 20)
    assert not np.allclose(remote.error_max_deg, default.error_max_deg,
                           rtol=1e-12, atol=0)  # n_eval=101 was used there


@pytest.mark.cluster
def test_batch_on_cluster_by_address(cluster):
    rho = np.linspace(0.3, 0.9, 9)
    _same(synthesize_chunks(rho, -35.0, 25.0, 20, client=cluster.address,
                            chunk=4),
          synthesize_batch(rho, -35.0, 25.0, 20), rtol=1e-10)


def test_without_dask_everything_runs_locally(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import fails
    with pytest.raises(InputError, match=r"kinsym\[dask\]"):
        connect("tcp://127.0.0.1:8786")
    assert design_chart([0.46], [40.0], n=20).valid.all()


def _kinsym(args, timeout=300):
    return subprocess.run([sys.executable, "-m", "kinsym", *args],
                          capture_output=True, text=True, env=_env(), cwd=REPO,
                          timeout=timeout)


@pytest.mark.cluster
def test_chart_cli_with_scheduler_equals_local(cluster, tmp_path):
    from kinsym.charts import parse_spec, write_csv

    t0 = time.time()
    res = _kinsym(["chart", "--rho", "0.3:0.6:4", "--max-inner", "30:50:3", "--n",
                   "20", "--json", "--quiet", "--out", str(tmp_path / "dask"),
                   "--scheduler", cluster.address])
    assert res.returncode == 0 and res.stderr == "", res.stderr
    ran = _chunk_workers(cluster.client, t0)
    assert ran and set(ran.values()) <= set(cluster.worker_addresses())
    here = design_chart(parse_spec("rho", "0.3:0.6:4"),
                        parse_spec("max_inner", "30:50:3"), n=20)
    local = write_csv(here, tmp_path / "local.csv").read_text().splitlines()
    remote = (tmp_path / "dask" / "chart.csv").read_text().splitlines()
    assert len(local) == 13 and local[0] == remote[0]
    for a, b in zip(local[1:], remote[1:], strict=True):
        x, y = a.split(","), b.split(",")
        assert x[:6] == y[:6]  # grid, range, validity, reason
        for u, v in zip(x[6:], y[6:], strict=True):
            assert float(u or 0) == pytest.approx(float(v or 0), rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("addr, words", [
    ("127.0.0.1:8786", "not an address"),
    ("tls://127.0.0.1:8786", "TLS"),
])
def test_chart_cli_bad_scheduler_is_one_line(addr, words, tmp_path):
    res = _kinsym(["chart", "--rho", "0.4", "--max-inner", "40", "--scheduler",
                   addr, "--out", str(tmp_path / "c")], timeout=60)
    assert res.returncode == 2 and res.stdout == ""
    (line,) = res.stderr.splitlines()
    assert words in line and "--scheduler=" in line and "Traceback" not in line
    assert not (tmp_path / "c").exists()


class _KillOnFirst:
    """Progress that SIGKILLs one worker as the first chunk comes back, and
    records which chunks that worker held at that moment."""

    def __init__(self, cluster, victim: str):
        self.cluster, self.victim = cluster, victim
        self.pid = cluster.pid_of(victim)
        self.in_flight: list = []
        self.done = 0

    def update(self, k: int) -> None:
        self.done += k
        if self.in_flight or self.done != k:
            return
        self.in_flight = list(self.cluster.client.processing([self.victim])
                              .get(self.victim, ()))
        os.kill(self.pid, signal.SIGKILL)


@pytest.fixture(scope="module")
def doomed():
    """A cluster of three workers, one to be killed by each test below."""
    pytest.importorskip("distributed")
    c = RealCluster(3)
    try:
        c.client.run(lambda: __import__("kinsym.fourbar.batch").__name__)
        yield c
    finally:
        c.close()


def _sweep(cluster, progress):
    rho = np.linspace(0.25, 1.2, 240)
    return rho, synthesize_chunks(rho, -40.0, 25.0, 60, client=cluster.client,
                                  chunk=6, progress=progress)


@pytest.mark.cluster
def test_a_worker_killed_mid_sweep_costs_no_cell(doomed):
    victim = doomed.worker_addresses()[0]
    bar = _KillOnFirst(doomed, victim)
    rho, got = _sweep(doomed, bar)  # the scheduler reruns the lost chunks
    assert bar.in_flight, "the killed worker held no chunk"
    assert bar.done == rho.size
    assert victim not in doomed.worker_addresses()
    _same(got, synthesize_chunks(rho, -40.0, 25.0, 60, chunk=6))


@pytest.mark.cluster
def test_a_chunk_lost_beyond_the_retries_fails_in_one_line(doomed):
    def _allowed_failures(value, dask_scheduler=None):  # local: pickled by value
        old = dask_scheduler.allowed_failures
        dask_scheduler.allowed_failures = value
        return old

    client = doomed.client
    old = client.run_on_scheduler(_allowed_failures, 0)  # no rerun allowed
    try:
        victim = doomed.worker_addresses()[0]
        bar = _KillOnFirst(doomed, victim)
        with pytest.raises(ClusterError, match="chunks were lost") as exc:
            _sweep(doomed, bar)
    finally:
        client.run_on_scheduler(_allowed_failures, old)
    msg = str(exc.value)
    assert "\n" not in msg and "KilledWorker" in msg and "cases " in msg
    assert bar.in_flight


class _KillAllOnFirst:
    """Progress that SIGKILLs every worker as the first chunk comes back."""

    def __init__(self, cluster):
        self.pids = [cluster.pid_of(a) for a in cluster.worker_addresses()]
        self.done = 0

    def update(self, k: int) -> None:
        self.done += k
        if self.done == k:
            for pid in self.pids:
                os.kill(pid, signal.SIGKILL)


@pytest.mark.cluster
def test_a_sweep_whose_workers_all_died_fails_in_one_line():
    pytest.importorskip("distributed")
    c = RealCluster(1)
    try:
        c.client.run(lambda: __import__("kinsym.fourbar.batch").__name__)
        bar = _KillAllOnFirst(c)
        t0 = time.monotonic()
        with pytest.raises(ClusterError, match="no worker") as exc:
            synthesize_chunks(np.linspace(0.3, 1.0, 40), -40.0, 25.0, 60,
                              client=c.client, chunk=2, progress=bar,
                              no_worker_s=2.0)
        assert time.monotonic() - t0 < 120  # a hang guard: no wait for a worker
        msg = str(exc.value)
        assert "\n" not in msg and "no_worker_s" in msg and "of 20 chunks" in msg
        assert bar.done >= 2
    finally:
        c.close()


@pytest.mark.parametrize("bad", [0, -1.0, float("nan"), float("inf"), "5"])
def test_no_worker_s_out_of_range_names_itself(bad):
    with pytest.raises(InputError, match="no_worker_s"):
        synthesize_chunks([0.46], -40.0, 25.0, 20, no_worker_s=bad)


def test_a_peer_that_never_answers_is_one_line_error():
    """A port that accepts connections but speaks no Dask (a wrong address):
    refused after the timeout, not held forever."""
    pytest.importorskip("distributed")
    import threading

    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(4)
    held, stop = [], threading.Event()

    def accept():
        server.settimeout(0.2)
        while not stop.is_set():
            try:
                held.append(server.accept()[0])
            except OSError:
                continue

    t = threading.Thread(target=accept, daemon=True)
    t.start()
    try:
        port = server.getsockname()[1]
        with pytest.raises(InputError, match="cannot be reached") as exc:
            connect(f"tcp://127.0.0.1:{port}", timeout=1.0)
        assert "\n" not in str(exc.value) and held
    finally:
        stop.set()
        t.join()
        for c in held:
            c.close()
        server.close()


@pytest.mark.cluster
def test_the_readme_sweep_runs_on_the_cluster(cluster, tmp_path):
    """The README's sweep snippet, as a reader runs it, at a small size: its
    blocks equal the one-machine batch of the same cases, cell by cell."""
    from kinsym.fourbar.batch import synthesize_batch
    from tests._readme import python_block

    code = python_block("synthesize_chunks")
    for old, new in (('"tcp://HEAD:8786"', repr(cluster.address)),
                     ("10**8, 10**6, 20_000", "40, 20, 7")):
        assert old in code
        code = code.replace(old, new)
    res = subprocess.run([sys.executable, "-c", code], capture_output=True,
                         text=True, cwd=tmp_path, env=_env(), timeout=300)
    assert res.returncode == 0, res.stderr
    rng = np.random.default_rng(0)
    for k in range(2):
        rho = rng.uniform(0.3, 0.8, 20)
        lo, hi = np.full(20, -40.0), rng.uniform(20.0, 45.0, 20)
        ref = synthesize_batch(rho, lo, hi, 40)
        got = np.load(tmp_path / "sweep" / f"{k:03d}.npz")
        assert np.array_equal(got["valid"], ref.valid) and ref.valid.any()
        assert np.array_equal(got["beta_deg"], ref.beta_deg.filled(0.0))
        assert np.array_equal(got["a2"], ref.a2.filled(0.0))
