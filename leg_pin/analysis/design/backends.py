"""Where the designs are evaluated: in this process, a local process pool, or a Dask cluster.

Every back-end maps the pure :func:`~leg_pin.analysis.design.evaluate.evaluate_design` over a
batch of design vectors and returns the evaluations in the batch's order, whatever order the
workers finish in, so the optimiser sees the same numbers from every back-end.

* :class:`LocalBackend` with ``workers=1`` evaluates in this process; with more it uses a
  ``concurrent.futures.ProcessPoolExecutor`` of spawned workers. Each worker is set up once by
  an initializer (:func:`_init_worker`): it ignores Ctrl-C (only this process handles it), keeps
  the design problem (so a task carries only its rows of design vectors, never the problem) and
  evaluates the paper's design once, which imports the models and builds the gait template
  (trajectories and quadrature nodes of every gait) before the first task arrives. A pool serves
  one problem; :meth:`LocalBackend.map` with another problem restarts it.
* :class:`DaskBackend` submits the same chunks to a ``dask.distributed`` scheduler (its workers
  need ``leg_pin`` importable; the problem is scattered to them once). The address is checked
  before connecting and the connection has a timeout, so a typo or an unreachable scheduler
  fails within seconds with a :class:`~leg_pin.errors.DesignError`.

Chunks (:func:`chunk_bounds`): guided self-scheduling. A batch is cut into chunks whose size
falls with the designs still unassigned, ``ceil(remaining / (CHUNKS_PER_WORKER * workers))``:
large chunks first (few round trips, about 0.1 ms each), single designs at the end, so a worker
that drew cheap designs (an infeasible one skips the dynamics: 1.5-6 ms per design) takes more
work instead of waiting for the other at the end of every generation. The split depends only on
the batch size and the number of workers, and the results are put back in batch order, so it
cannot change a result.

A ``KeyboardInterrupt`` while a batch runs cancels what has not started and propagates as
:class:`BatchInterrupted`, carrying the evaluations that had finished (in batch order).
"""

from __future__ import annotations

import math
import os
import signal
import threading
import time
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

import numpy as np

from ..._children import pool_executor
from ...errors import DesignError
from .evaluate import DesignEvaluation, evaluate_design
from .problem import DesignProblem

#: Guided-scheduling divisor: each chunk takes 1 / (CHUNKS_PER_WORKER * workers) of the designs left.
CHUNKS_PER_WORKER = 2
#: Seconds allowed for every worker of a local pool to start and warm up.
START_TIMEOUT_S = 120.0
#: Why a pool worker may die while starting, said with the error.
_BROKEN_POOL_HINT = (
    "a design worker process exited abruptly (out of memory, killed, or the main script runs its command on "
    'import: a script that starts a pool needs an `if __name__ == "__main__":` guard, since each spawned '
    "worker imports it)"
)
#: Seconds allowed to reach a Dask scheduler.
CONNECT_TIMEOUT_S = 5.0
#: Longest accepted time to reach a Dask scheduler [s].
MAX_CONNECT_TIMEOUT_S = 300.0
#: Most local worker processes a pool may start.
MAX_WORKERS = 64

#: Called with the number of designs just finished.
ProgressCallback = Callable[[int], None]


class BatchInterrupted(KeyboardInterrupt):
    """Ctrl-C during a batch; ``finished`` maps batch index -> evaluation of the designs that completed."""

    def __init__(self, finished: dict[int, DesignEvaluation]):
        """Keep the finished evaluations (see the class docstring)."""
        super().__init__("interrupted")
        self.finished = finished


def evaluate_chunk(problem: DesignProblem, xs: np.ndarray) -> list[DesignEvaluation]:
    """Evaluate the rows of a chunk of design vectors in order.

    Args:
        problem: The design problem.
        xs: Design vectors (k, n_var), in the problem file's units (m, deg).

    Returns:
        The k evaluations, in row order.
    """
    return [evaluate_design(problem, x) for x in np.atleast_2d(xs)]


#: A worker: (process id, thread id) of the thread that evaluated a chunk.
WorkerId = tuple[int, int]
#: What a task sends back: the chunk's evaluations, the worker that evaluated them, its CPU time on the chunk [s].
ChunkResult = tuple[list[DesignEvaluation], WorkerId, float]


def _timed_chunk(problem: DesignProblem, xs: np.ndarray) -> ChunkResult:
    """Evaluate a chunk and report who did it and its CPU time (the unit of work of a Dask task)."""
    start = time.thread_time()
    evaluations = evaluate_chunk(problem, xs)
    return evaluations, (os.getpid(), threading.get_ident()), time.thread_time() - start


#: The problem of this worker process, set once by :func:`_init_worker`.
_WORKER_PROBLEM: DesignProblem | None = None


def _init_worker(problem: DesignProblem) -> None:
    """Set up a pool worker: ignore Ctrl-C, keep the problem, warm the imports and the gait template."""
    global _WORKER_PROBLEM
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _WORKER_PROBLEM = problem
    evaluate_design(problem, problem.baseline_x())


def _pool_chunk(xs: np.ndarray) -> ChunkResult:
    """The unit of work of a pool task: rows of this worker's problem (see :func:`_init_worker`)."""
    if _WORKER_PROBLEM is None:  # pragma: no cover - only if the initializer did not run
        raise DesignError("design pool worker has no problem: it was not started by LocalBackend")
    return _timed_chunk(_WORKER_PROBLEM, xs)


def _worker_pid(hold_s: float) -> int:
    """This worker's process id, after holding it ``hold_s`` seconds (so that the others take the next tasks)."""
    time.sleep(hold_s)
    return os.getpid()


def chunk_bounds(n: int, workers: int) -> list[tuple[int, int]]:
    """Guided self-scheduling split of a batch: (lo, hi) row bounds of chunks of falling size.

    Args:
        n: Designs in the batch.
        workers: Workers sharing it, >= 1.

    Returns:
        Consecutive bounds covering ``range(n)``; chunk k has
        ``ceil(remaining / (CHUNKS_PER_WORKER * workers))`` designs, at least 1.
    """
    bounds = []
    lo = 0
    while lo < n:
        size = max(1, math.ceil((n - lo) / (CHUNKS_PER_WORKER * workers)))
        bounds.append((lo, min(n, lo + size)))
        lo += size
    return bounds


class LocalBackend:
    """This process (``workers=1``) or a pool of local worker processes.

    Args:
        workers: Worker processes, >= 1 (default: every core, ``os.cpu_count()``).

    Attributes:
        workers: Number of workers.
        last_worker_cpu_s: CPU time [s] each worker (:data:`WorkerId`) spent evaluating in the
            last :meth:`map` (this thread with one worker).
    """

    def __init__(self, workers: int | None = None) -> None:
        """Check the number of workers; the pool starts on first use (see the class docstring)."""
        if workers is None:
            workers = os.cpu_count() or 1
        if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= MAX_WORKERS:
            raise DesignError(f"workers = {workers!r} breaks the limit 1 <= workers <= {MAX_WORKERS} (an integer)")
        self.workers = workers
        self.last_worker_cpu_s: dict[WorkerId, float] = {}
        self._pool: ProcessPoolExecutor | None = None
        self._pool_problem: DesignProblem | None = None

    @property
    def description(self) -> str:
        """What runs the evaluations."""
        return "this process" if self.workers == 1 else f"local process pool, {self.workers} workers"

    def _executor(self, problem: DesignProblem) -> ProcessPoolExecutor:
        if self._pool is not None and self._pool_problem is not problem:
            self.close()
        if self._pool is None:
            # workers ignore Ctrl-C (the parent handles it) and die with the parent, even by kill -9
            self._pool = pool_executor(self.workers, "spawn", initializer=_init_worker, initargs=(problem,))
            self._pool_problem = problem
        return self._pool

    def start(self, problem: DesignProblem, timeout_s: float = START_TIMEOUT_S) -> None:
        """Start every worker for ``problem`` and wait until each has warmed up (no-op with one worker).

        :meth:`map` starts the pool itself when needed; call this first to keep the start-up (about
        0.5 s: a fresh interpreter per worker, its imports and gait template) out of a timing.

        Args:
            problem: The design problem the workers will evaluate.
            timeout_s: Seconds allowed for all workers to answer [s].

        Raises:
            DesignError: Not every worker answered within ``timeout_s``, or a worker died.
        """
        if self.workers == 1:
            return
        try:
            self._start(self._executor(problem), timeout_s)
        except BrokenProcessPool:
            self.close()
            raise DesignError(_BROKEN_POOL_HINT) from None

    def _start(self, pool: ProcessPoolExecutor, timeout_s: float) -> None:
        deadline = time.monotonic() + timeout_s
        seen: set[int] = set()
        while len(seen) < self.workers:  # a worker answers only after its initializer has finished
            left = deadline - time.monotonic()
            if left <= 0:
                raise DesignError(f"only {len(seen)} of {self.workers} design workers started within {timeout_s:g} s")
            futures = [pool.submit(_worker_pid, 0.02) for _ in range(self.workers)]
            done, _ = wait(futures, timeout=left)
            seen.update(f.result() for f in done)

    def map(
        self, problem: DesignProblem, xs: np.ndarray, progress: ProgressCallback | None = None
    ) -> list[DesignEvaluation]:
        """Evaluate a batch of designs.

        Args:
            problem: The design problem.
            xs: Design vectors (n, n_var), in the problem file's units (m, deg).
            progress: Called with the number of designs just finished.

        Returns:
            The n evaluations, in row order.

        Raises:
            BatchInterrupted: Ctrl-C; it carries the evaluations that had finished.
            DesignError: A worker process died (the pool is closed; the next call starts a new one).
        """
        xs = np.atleast_2d(np.asarray(xs, dtype=float))
        if self.workers == 1:
            out: dict[int, DesignEvaluation] = {}
            start = time.thread_time()
            try:
                for i, x in enumerate(xs):
                    out[i] = evaluate_design(problem, x)
                    if progress:
                        progress(1)
            except KeyboardInterrupt:
                raise BatchInterrupted(out) from None
            finally:
                self.last_worker_cpu_s = {(os.getpid(), threading.get_ident()): time.thread_time() - start}
            return [out[i] for i in range(len(xs))]
        pool = self._executor(problem)
        self.last_worker_cpu_s = {}
        try:
            futures = {pool.submit(_pool_chunk, xs[lo:hi]): (lo, hi) for lo, hi in chunk_bounds(len(xs), self.workers)}
            return _collect(futures, len(xs), progress, lambda fs: [f.cancel() for f in fs], self.last_worker_cpu_s)
        except BrokenProcessPool:
            self.close()
            raise DesignError(_BROKEN_POOL_HINT) from None

    def close(self) -> None:
        """Stop the worker processes (running chunks are abandoned)."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
            self._pool_problem = None


def _collect(
    futures: dict,
    n: int,
    progress: ProgressCallback | None,
    cancel: Callable[[list], object],
    worker_cpu_s: dict[WorkerId, float],
) -> list[DesignEvaluation]:
    """Wait for every chunk future; on Ctrl-C cancel the rest and raise :class:`BatchInterrupted`.

    Args:
        futures: Future of a :data:`ChunkResult` -> the chunk's (lo, hi) row bounds.
        n: Designs in the batch.
        progress: Called with the number of designs just finished.
        cancel: Cancels the futures still pending.
        worker_cpu_s: Filled with each worker's CPU time on the batch [s].

    Returns:
        The n evaluations, in row order.
    """
    out: dict[int, DesignEvaluation] = {}
    pending = set(futures)
    try:
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                lo, hi = futures[future]
                evaluations, worker, cpu_s = future.result()
                for k, evaluation in enumerate(evaluations):
                    out[lo + k] = evaluation
                worker_cpu_s[worker] = worker_cpu_s.get(worker, 0.0) + cpu_s
                if progress:
                    progress(hi - lo)
    except KeyboardInterrupt:
        cancel(list(pending))
        raise BatchInterrupted(out) from None
    return [out[i] for i in range(n)]


def check_scheduler_address(address: str) -> str:
    """The address normalised to ``scheme://host:port``.

    Raises:
        DesignError: Not a string, an unknown scheme, or no host.
    """
    from distributed.comm import get_address_host, parse_address
    from distributed.comm.registry import backends

    if not isinstance(address, str) or not address.strip():
        raise DesignError(f"scheduler address must be a non-empty string like tcp://host:8786, got {address!r}")
    address = address.strip()
    text = address if "://" in address else f"tcp://{address}"
    try:
        scheme, _ = parse_address(text, strict=True)
        if scheme not in backends:
            raise ValueError(f"unknown scheme {scheme!r}")
        if not get_address_host(text):
            raise ValueError("no host")
    except (ValueError, TypeError) as exc:
        raise DesignError(
            f"scheduler address {address!r} is not a Dask address ({exc}); expected scheme://host:port with scheme "
            f"one of {', '.join(sorted(backends))}"
        ) from None
    return text


#: The websocket upgrade request of :func:`probe_scheduler` (RFC 6455; the key is the RFC's example).
_WS_UPGRADE = (
    "GET / HTTP/1.1\r\nHost: {host}:{port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
    "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n"
)


def probe_scheduler(address: str, timeout_s: float) -> None:
    """Check within ``timeout_s`` that a Dask endpoint at a ``tcp://`` address starts its handshake.

    A Dask comm writes its handshake as soon as it accepts a connection, so a listener that
    accepts and stays silent (a stalled process, an HTTP server waiting for a request) is found
    here, within the time limit, instead of hanging the client; a ``ws://`` endpoint must answer a
    websocket upgrade (an HTTP server does not). The whole probe (connect and first bytes) shares
    one deadline. Other schemes (``tls://``, ``wss://``) are left to the client's own timeout.

    Args:
        address: A normalised address (:func:`check_scheduler_address`).
        timeout_s: Seconds allowed [s].

    Raises:
        DesignError: Nothing listens there, or it sent nothing, or it sent an HTTP answer.
    """
    import socket

    from distributed.comm import get_address_host_port, parse_address

    scheme, _ = parse_address(address)
    if scheme not in ("tcp", "ws"):
        return
    host, port = get_address_host_port(address)
    deadline = time.monotonic() + timeout_s
    try:
        with socket.create_connection((host, port), timeout=timeout_s) as sock:
            sock.settimeout(max(1e-3, deadline - time.monotonic()))
            if scheme == "ws":  # a websocket endpoint answers an upgrade request with 101
                sock.sendall(_WS_UPGRADE.format(host=host, port=port).encode())
                status = sock.recv(64).split(b"\r\n", 1)[0]
                if not status.startswith(b"HTTP/1.1 101"):
                    shown = status.decode(errors="replace")[:60] or "nothing"
                    raise DesignError(
                        f"no Dask scheduler at {address}: the server answered a websocket upgrade with {shown!r} "
                        "(an HTTP server, not a Dask websocket endpoint)"
                    )
                return
            first = sock.recv(8)
    except TimeoutError:
        raise DesignError(
            f"no Dask scheduler answered at {address} within {timeout_s:g} s (nothing answered the connection, or "
            "the listener sent no Dask handshake)"
        ) from None
    except OSError as exc:
        raise DesignError(
            f"cannot reach a Dask scheduler at {address} within {timeout_s:g} s: {exc.strerror or exc}"
        ) from None
    if not first or first.startswith(b"HTTP/"):
        what = "closed the connection" if not first else "is an HTTP server"
        raise DesignError(f"no Dask scheduler at {address}: the listener {what} instead of a Dask handshake")


class DaskBackend:
    """A ``dask.distributed`` scheduler (an address, or a client already connected).

    Args:
        address: Scheduler address (``tcp://host:8786``; ``host:port`` means tcp), or None with ``client``.
        client: An existing ``distributed.Client`` (e.g. of a ``LocalCluster``); not closed by :meth:`close`.
        timeout_s: Seconds allowed to connect [s].

    Raises:
        DesignError: A malformed address, or no scheduler answering there within ``timeout_s``.
    """

    def __init__(self, address: str | None = None, client: Any = None, timeout_s: float = CONNECT_TIMEOUT_S) -> None:
        """Connect to the scheduler (see the class docstring)."""
        if (
            isinstance(timeout_s, bool)
            or not isinstance(timeout_s, (int, float))
            or not 0 < timeout_s <= MAX_CONNECT_TIMEOUT_S
        ):
            raise DesignError(
                f"connect timeout = {timeout_s!r} s breaks the limit 0 < timeout <= {MAX_CONNECT_TIMEOUT_S:g} s"
            )
        from distributed import Client

        self._owns = client is None
        if client is None:
            address = check_scheduler_address(address)  # type: ignore[arg-type]
            probe_scheduler(address, timeout_s)
            try:
                client = Client(address, timeout=f"{timeout_s}s", set_as_default=False)
            except Exception as exc:  # noqa: BLE001 - any failure to connect (OSError, a websocket error, ...)
                reason = " ".join(str(exc).split()) or type(exc).__name__
                raise DesignError(
                    f"cannot reach a Dask scheduler at {address} within {timeout_s:g} s: {type(exc).__name__}: "
                    f"{reason[:200]}"
                ) from None
        self.client = client
        self.address = client.scheduler.address
        self.workers = max(1, len(client.scheduler_info().get("workers", {})))
        self.last_worker_cpu_s: dict[WorkerId, float] = {}
        self._problem: tuple[DesignProblem, Any] | None = None

    @property
    def description(self) -> str:
        """What runs the evaluations."""
        return f"Dask scheduler {self.address}, {self.workers} workers"

    def map(
        self, problem: DesignProblem, xs: np.ndarray, progress: ProgressCallback | None = None
    ) -> list[DesignEvaluation]:
        """Evaluations of the rows of ``xs``, in order."""
        xs = np.atleast_2d(np.asarray(xs, dtype=float))
        if self._problem is None or self._problem[0] is not problem:
            self._problem = (problem, self.client.scatter(problem, broadcast=True))
        shared = self._problem[1]
        bounds = chunk_bounds(len(xs), self.workers)
        dask_futures = [self.client.submit(_timed_chunk, shared, xs[lo:hi], pure=False) for lo, hi in bounds]
        bridged = {_bridge(f): b for f, b in zip(dask_futures, bounds, strict=True)}
        self.last_worker_cpu_s = {}
        return _collect(bridged, len(xs), progress, lambda _: self.client.cancel(dask_futures), self.last_worker_cpu_s)

    def close(self) -> None:
        """Disconnect (only a client this back-end opened)."""
        if self._owns:
            self.client.close()


def _bridge(dask_future) -> Future:
    """A ``concurrent.futures.Future`` completed by a Dask future (so one waiting loop serves both)."""
    future: Future = Future()

    def done(f) -> None:
        try:
            future.set_result(f.result())
        except BaseException as exc:  # noqa: BLE001 - handed to the waiting thread as is
            future.set_exception(exc)

    dask_future.add_done_callback(done)
    return future


def make_backend(workers: int | None = None, scheduler: str | None = None) -> LocalBackend | DaskBackend:
    """The back-end of the command line: a Dask scheduler if ``scheduler`` is given, else a local pool."""
    if scheduler is not None:
        return DaskBackend(scheduler)
    return LocalBackend(workers)


__all__: Sequence[str] = (
    "BatchInterrupted",
    "DaskBackend",
    "LocalBackend",
    "check_scheduler_address",
    "probe_scheduler",
    "chunk_bounds",
    "evaluate_chunk",
    "make_backend",
)
