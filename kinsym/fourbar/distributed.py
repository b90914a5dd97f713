"""Batch synthesis in chunks, locally or on a Dask distributed cluster.

The cases are split into chunks along axis 0, each chunk goes through the
public :func:`kinsym.fourbar.batch.synthesize_batch`, and the chunks'
:class:`~kinsym.fourbar.batch.BatchResult` are concatenated field by field.
Dask is an optional extra (``pip install 'kinsym[dask]'``): without a client
everything runs in this process and Dask is never imported.

>>> from kinsym.fourbar.distributed import synthesize_chunks
>>> r = synthesize_chunks([0.46, 0.5, 0.6], -40.0, 30.0, 20, chunk=2)
>>> len(r), bool(r.valid.all())
(3, True)
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Sequence

import numpy as np

from kinsym.errors import (
    ClusterError,
    InputError,
    MissingExtraError,
    check_int,
    require_extra,
)
from kinsym.fourbar.batch import CHUNK, BatchResult, synthesize_batch

__all__ = ["concat_results", "chunk_bounds", "connect", "synthesize_chunks",
           "synthesize_batch_distributed", "SCHEDULER_PATTERN"]

SCHEDULER_PATTERN = re.compile(r"^(tcp|tls)://[^\s/:]+:\d{1,5}$")
NO_WORKER_S = 60.0  # a sweep with no worker connected this long fails
_POLL_S, _TICK_S = 1.0, 0.02  # worker check; wait between empty polls


def concat_results(parts: Sequence[BatchResult]) -> BatchResult:
    """One BatchResult from chunk results, in order.

    Every field that is an array with a case axis is concatenated along axis
    0 (masked arrays keep their masks); any other field (a scalar such as
    ``n``) must agree across the chunks.
    """
    if not parts:
        raise InputError("parts=[] is empty; allowed: at least one BatchResult")
    out = {}
    for f in dataclasses.fields(BatchResult):
        vals = [getattr(p, f.name) for p in parts]
        v0 = vals[0]
        if isinstance(v0, np.ma.MaskedArray):
            out[f.name] = np.ma.concatenate(vals, axis=0)
        elif isinstance(v0, np.ndarray) and v0.ndim >= 1:
            out[f.name] = np.concatenate(vals, axis=0)
        else:
            if any(v != v0 for v in vals[1:]):
                raise InputError(f"field {f.name!r} differs between chunks "
                                 f"({vals[:3]}...); allowed: chunks of one batch")
            out[f.name] = v0
    return BatchResult(**out)


def chunk_bounds(size: int, chunk: int) -> list[tuple[int, int]]:
    """[(start, stop), ...] covering range(size) in pieces of at most chunk."""
    chunk = check_int("chunk", chunk, 1)
    return [(s, min(size, s + chunk)) for s in range(0, size, chunk)]


def _tls_configured() -> bool:
    """Whether Dask's configuration holds what a TLS client needs (a CA file:
    ``distributed.comm.tls.ca-file``)."""
    from distributed.security import Security

    try:
        args = Security().get_connection_args("client")
    except Exception:  # a configured file that cannot be read  # noqa: BLE001
        return False
    return args.get("ssl_context") is not None


def connect(scheduler: str, timeout: float = 10.0, *, name: str = "scheduler"):
    """A ``distributed.Client`` for the scheduler address ``tcp://HOST:PORT``
    (or ``tls://HOST:PORT`` with TLS set up in Dask's configuration).

    Raises InputError (one line, ``name`` naming the parameter) when Dask is
    not installed, the address is malformed, TLS is asked for but not
    configured, or the scheduler cannot be reached within ``timeout`` s.
    """
    if not isinstance(scheduler, str) or not SCHEDULER_PATTERN.match(scheduler):
        raise InputError(f"{name}={scheduler!r} is not an address; allowed: "
                         "tcp://HOST:PORT (or tls://HOST:PORT)")
    try:
        require_extra(f"{name}={scheduler!r}", "dask", "dask", "distributed")
        from distributed import Client
    except ImportError:
        raise MissingExtraError(f"{name}={scheduler!r}", "dask",
                                ["distributed"]) from None
    if scheduler.startswith("tls://") and not _tls_configured():
        raise InputError(
            f"{name}={scheduler!r} asks for TLS, but no certificates are "
            "configured; allowed: tcp://HOST:PORT, or set Dask's "
            "distributed.comm.tls.ca-file, .client.cert and .client.key (e.g. "
            "DASK_DISTRIBUTED__COMM__TLS__CA_FILE) for tls://")
    try:
        return _within(timeout + 5.0, Client, scheduler, timeout=timeout,
                       set_as_default=False)
    except Exception as exc:  # noqa: BLE001 - OSError, TimeoutError, TLS errors
        msg = " ".join(str(exc).split())[:200] or type(exc).__name__
        raise InputError(f"{name}={scheduler!r} cannot be reached ({msg}); "
                         "allowed: the address of a running dask scheduler") \
            from None


def _within(seconds: float, func, *args, **kwargs):
    """``func(*args, **kwargs)`` in a daemon thread, TimeoutError after
    ``seconds``: a peer that accepts the connection but never answers Dask's
    handshake holds ``Client()`` past its own timeout."""
    import threading

    box: dict = {}

    def call():
        try:
            box["value"] = func(*args, **kwargs)
        except BaseException as exc:  # noqa: BLE001 - handed to the caller
            box["error"] = exc

    t = threading.Thread(target=call, name="kinsym-connect", daemon=True)
    t.start()
    t.join(seconds)
    if t.is_alive():
        raise TimeoutError(f"no answer from the scheduler within {seconds:g} s")
    if "error" in box:
        raise box["error"]
    return box["value"]


def _inputs(rho, lo_deg, hi_deg):
    try:
        arrs = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, dtype=float))
                                     for v in (rho, lo_deg, hi_deg)))
    except (TypeError, ValueError) as exc:
        raise InputError(f"rho, lo_deg, hi_deg do not broadcast to one case "
                         f"axis ({exc}); allowed: 1-D arrays of one length or "
                         "scalars") from None
    if arrs[0].ndim != 1:
        raise InputError(f"rho has shape {arrs[0].shape}; allowed: 1-D")
    return arrs


def synthesize_chunks(rho, lo_deg, hi_deg, n: int = 40, *, client=None,
                      chunk: int = CHUNK, progress=None,
                      no_worker_s: float = NO_WORKER_S,
                      **kwargs) -> BatchResult:
    """:func:`~kinsym.fourbar.batch.synthesize_batch` over chunks of cases.

    Parameters
    ----------
    rho, lo_deg, hi_deg, n : as for synthesize_batch (broadcast to one axis).
    client : None (run here, chunk after chunk), a ``distributed.Client``, or
        a scheduler address ``tcp://HOST:PORT`` (a client is opened and
        closed around the call).
    chunk : cases per task (>= 1).
    progress : an object with ``update(k)`` called with each chunk's size as
        it finishes (e.g. :class:`kinsym.progress.Progress`).
    no_worker_s : on a cluster, the seconds the sweep waits while no worker
        is connected before it fails with ClusterError (the scheduler itself
        would hold the chunks until a worker comes back).
    kwargs : passed on to synthesize_batch (``n_eval``; ``workers`` is used
        only locally).

    Returns
    -------
    BatchResult, case i equal to ``synthesize_batch`` on the whole input.
    """
    rho, lo, hi = _inputs(rho, lo_deg, hi_deg)
    if not (isinstance(no_worker_s, (int, float)) and 0 < no_worker_s < 1e6):
        raise InputError(f"no_worker_s={no_worker_s!r}; allowed: seconds in "
                         "(0, 1e6)")
    bounds = chunk_bounds(rho.size, chunk) or [(0, 0)]
    if client is None:
        parts = []
        for s, e in bounds:
            parts.append(synthesize_batch(rho[s:e], lo[s:e], hi[s:e], n, **kwargs))
            if progress is not None:
                progress.update(e - s)
        return concat_results(parts)
    own = isinstance(client, str)
    if own:
        client = connect(client)
    try:
        kwargs.pop("workers", None)
        return _on_cluster(client, rho, lo, hi, n, bounds, progress, kwargs,
                           float(no_worker_s))
    finally:
        if own:
            client.close()


def _run_chunk(rho, lo, hi, n, options: dict) -> BatchResult:
    """One chunk on a worker: synthesize_batch's own options travel in one
    dict, so none of them can be taken for one of ``Client.submit``'s (its
    ``workers=`` restricts where a task may run)."""
    return synthesize_batch(rho, lo, hi, n, **options)


def _on_cluster(client, rho, lo, hi, n, bounds, progress, kwargs,
                no_worker_s: float) -> BatchResult:
    """Every chunk as one task; any worker may run any task. A task whose
    worker dies is rescheduled by the scheduler on another (up to Dask's
    ``distributed.scheduler.allowed-failures`` times); a chunk lost beyond
    that, a cluster gone, or no worker connected for ``no_worker_s``,
    raises ClusterError naming the chunks: a result is never returned with
    cells missing."""
    import time
    import uuid

    from distributed import as_completed

    options = {**kwargs, "workers": 1}  # one thread per task: the worker's
    tag = uuid.uuid4().hex[:12]          # --nthreads sets the parallelism
    futures = [client.submit(_run_chunk, rho[s:e], lo[s:e], hi[s:e], n, options,
                             key=f"kinsym-chunk-{tag}-{i}", pure=False)
               for i, (s, e) in enumerate(bounds)]
    index = {f.key: i for i, f in enumerate(futures)}
    parts: list[BatchResult | None] = [None] * len(futures)
    lost: dict[int, str] = {}
    lost_errors = _lost_errors()
    ac, left = as_completed(futures, loop=client.loop), len(futures)
    watch = _Watch(client, no_worker_s, len(futures))
    try:
        while left:
            done = ac.next_batch(block=False)
            if not done:
                time.sleep(_TICK_S)
                watch.idle(left)
                continue
            watch.progressed()
            for fut in done:
                left -= 1
                i = index[fut.key]
                try:
                    # a chunk done on a worker that then died is rerun by the
                    # scheduler, so its result can still wait for a worker
                    parts[i] = watch.result(fut, left + 1)
                except lost_errors as exc:
                    lost[i] = type(exc).__name__
                    continue
                if progress is not None:
                    progress.update(bounds[i][1] - bounds[i][0])
    finally:
        for fut in futures:
            fut.release()
    missing = sorted(set(lost) | {i for i, p in enumerate(parts) if p is None})
    if missing:
        why = sorted(set(lost.values())) or ["no result"]
        shown = ", ".join(f"{i} (cases {bounds[i][0]}..{bounds[i][1] - 1})"
                          for i in missing[:8])
        more = f" and {len(missing) - 8} more" if len(missing) > 8 else ""
        raise ClusterError(
            f"{len(missing)} of {len(bounds)} chunks were lost on the cluster "
            f"({', '.join(why)}): chunk {shown}{more}; nothing is returned "
            "without them (restart the workers and run again)")
    return concat_results(parts)


class _Watch:
    """Fails the sweep once no worker has been connected for ``no_worker_s``
    while chunks are unfinished (the scheduler would hold them forever)."""

    def __init__(self, client, no_worker_s: float, total: int):
        import time

        self.client, self.no_worker_s, self.total = client, no_worker_s, total
        self.clock = time.monotonic
        self.alone_since: float | None = None
        self.checked = self.clock()

    def progressed(self) -> None:
        self.alone_since = None

    def idle(self, pending: int) -> None:
        """Called while nothing comes back; asks the scheduler once per poll."""
        now = self.clock()
        if now - self.checked < _POLL_S:
            return
        self.checked = now
        try:
            workers = self.client.scheduler_info(n_workers=-1)["workers"]
        except OSError:  # the scheduler is unreachable: no worker either
            workers = {}
        if workers:
            self.alone_since = None
            return
        if self.alone_since is None:
            self.alone_since = now
        elif now - self.alone_since > self.no_worker_s:
            raise ClusterError(
                f"no worker has been connected to the scheduler for "
                f"{self.no_worker_s:g} s (no_worker_s) with {pending} of "
                f"{self.total} chunks unfinished; nothing is returned without "
                "them (start workers and run again)")

    def result(self, fut, pending: int):
        """``fut.result()``, watching the workers while it waits."""
        while True:
            try:
                return fut.result(timeout=_POLL_S)
            except TimeoutError:
                self.checked = -float("inf")  # ask now: a poll has passed
                self.idle(pending)


def _lost_errors() -> tuple[type[BaseException], ...]:
    """What a chunk raises when the cluster, not kinsym, lost it."""
    import asyncio
    import concurrent.futures

    from distributed.client import FutureCancelledError
    from distributed.scheduler import KilledWorker

    return (KilledWorker, FutureCancelledError, asyncio.CancelledError,
            concurrent.futures.CancelledError)


def synthesize_batch_distributed(rho, lo_deg, hi_deg, n: int = 40, *, client,
                                 chunk: int = CHUNK, progress=None,
                                 **kwargs) -> BatchResult:
    """:func:`synthesize_chunks` with a required Dask ``client`` (or address)."""
    if client is None:
        raise InputError("client=None; allowed: a distributed.Client or a "
                         "scheduler address tcp://HOST:PORT")
    return synthesize_chunks(rho, lo_deg, hi_deg, n, client=client, chunk=chunk,
                             progress=progress, **kwargs)
