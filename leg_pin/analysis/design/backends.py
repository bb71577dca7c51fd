"""Where the designs are evaluated: in this process, a local process pool, or a Dask cluster.

Every back-end maps the pure :func:`~leg_pin.analysis.design.evaluate.evaluate_design` over a
batch of design vectors and returns the evaluations in the batch's order, whatever order the
workers finish in, so the optimiser sees the same numbers from every back-end.

* :class:`LocalBackend` with ``workers=1`` evaluates in this process; with more it uses a
  ``concurrent.futures.ProcessPoolExecutor`` (spawned workers that ignore Ctrl-C, so only this
  process handles it), chunks of designs per task to keep the inter-process traffic small.
* :class:`DaskBackend` submits the same chunks to a ``dask.distributed`` scheduler (its workers
  need ``leg_pin`` importable). The address is checked before connecting and the connection has
  a timeout, so a typo or an unreachable scheduler fails within seconds with a
  :class:`~leg_pin.errors.DesignError`.

A ``KeyboardInterrupt`` while a batch runs cancels what has not started and propagates as
:class:`BatchInterrupted`, carrying the evaluations that had finished (in batch order).
"""

from __future__ import annotations

import math
import multiprocessing
import os
import signal
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from typing import Any

import numpy as np

from ...errors import DesignError
from .evaluate import DesignEvaluation, evaluate_design
from .problem import DesignProblem

#: Chunks per worker and batch (more: better balance, fewer: less traffic).
CHUNKS_PER_WORKER = 2
#: Seconds allowed to reach a Dask scheduler.
CONNECT_TIMEOUT_S = 5.0

#: Called with the number of designs just finished.
ProgressCallback = Callable[[int], None]


class BatchInterrupted(KeyboardInterrupt):
    """Ctrl-C during a batch; ``finished`` maps batch index -> evaluation of the designs that completed."""

    def __init__(self, finished: dict[int, DesignEvaluation]):
        super().__init__("interrupted")
        self.finished = finished


def evaluate_chunk(problem: DesignProblem, xs: np.ndarray) -> list[DesignEvaluation]:
    """Evaluate the rows of ``xs`` (k, n_var) in order (the unit of work sent to a worker)."""
    return [evaluate_design(problem, x) for x in np.atleast_2d(xs)]


def _chunks(n: int, workers: int) -> list[tuple[int, int]]:
    size = max(1, math.ceil(n / (workers * CHUNKS_PER_WORKER)))
    return [(lo, min(n, lo + size)) for lo in range(0, n, size)]


def _ignore_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class LocalBackend:
    """This process (``workers=1``) or a pool of local worker processes.

    Args:
        workers: Worker processes, >= 1 (default: every core, ``os.cpu_count()``).
    """

    def __init__(self, workers: int | None = None) -> None:
        if workers is None:
            workers = os.cpu_count() or 1
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise DesignError(f"workers = {workers!r} breaks the limit workers >= 1 (an integer)")
        self.workers = workers
        self._pool: ProcessPoolExecutor | None = None

    @property
    def description(self) -> str:
        """What runs the evaluations."""
        return "this process" if self.workers == 1 else f"local process pool, {self.workers} workers"

    def _executor(self) -> ProcessPoolExecutor:
        if self._pool is None:
            context = multiprocessing.get_context("spawn")
            self._pool = ProcessPoolExecutor(self.workers, mp_context=context, initializer=_ignore_sigint)
        return self._pool

    def map(
        self, problem: DesignProblem, xs: np.ndarray, progress: ProgressCallback | None = None
    ) -> list[DesignEvaluation]:
        """Evaluations of the rows of ``xs``, in order."""
        xs = np.atleast_2d(np.asarray(xs, dtype=float))
        if self.workers == 1:
            out: dict[int, DesignEvaluation] = {}
            try:
                for i, x in enumerate(xs):
                    out[i] = evaluate_design(problem, x)
                    if progress:
                        progress(1)
            except KeyboardInterrupt:
                raise BatchInterrupted(out) from None
            return [out[i] for i in range(len(xs))]
        pool = self._executor()
        futures = {
            pool.submit(evaluate_chunk, problem, xs[lo:hi]): (lo, hi) for lo, hi in _chunks(len(xs), self.workers)
        }
        return _collect(futures, len(xs), progress, lambda fs: [f.cancel() for f in fs])

    def close(self) -> None:
        """Stop the worker processes (running chunks are abandoned)."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


def _collect(futures: dict, n: int, progress: ProgressCallback | None, cancel) -> list[DesignEvaluation]:
    """Wait for every chunk future; on Ctrl-C cancel the rest and raise :class:`BatchInterrupted`."""
    out: dict[int, DesignEvaluation] = {}
    pending = set(futures)
    try:
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                lo, _ = futures[future]
                for k, evaluation in enumerate(future.result()):
                    out[lo + k] = evaluation
                if progress:
                    progress(futures[future][1] - lo)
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
        from distributed import Client

        self._owns = client is None
        if client is None:
            address = check_scheduler_address(address)  # type: ignore[arg-type]
            try:
                client = Client(address, timeout=f"{timeout_s}s", set_as_default=False)
            except (OSError, TimeoutError, ValueError) as exc:
                raise DesignError(
                    f"cannot reach a Dask scheduler at {address} within {timeout_s:g} s: {' '.join(str(exc).split())}"
                ) from None
        self.client = client
        self.address = client.scheduler.address
        self.workers = max(1, len(client.scheduler_info().get("workers", {})))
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
        bounds = _chunks(len(xs), self.workers)
        dask_futures = [self.client.submit(evaluate_chunk, shared, xs[lo:hi], pure=False) for lo, hi in bounds]
        bridged = {_bridge(f): b for f, b in zip(dask_futures, bounds, strict=True)}
        return _collect(bridged, len(xs), progress, lambda _: self.client.cancel(dask_futures))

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
    "evaluate_chunk",
    "make_backend",
)
