"""The local back-end: this process (one worker), or a pool of spawned worker processes.

:class:`LocalBackend` with ``workers=1`` evaluates in this process; with more it uses a
``concurrent.futures.ProcessPoolExecutor`` of spawned workers. Each worker is set up once by an
initializer (:func:`_init_worker`): it ignores Ctrl-C (only this process handles it), keeps the
design problem (so a task carries only its rows of design vectors, never the problem) and
evaluates the paper's design once, which imports the models and builds the gait template
(trajectories and quadrature nodes of every gait) before the first task arrives. A pool serves
one problem; :meth:`LocalBackend.map` with another problem restarts it.
"""

from __future__ import annotations

import os
import signal
import threading
import time
from concurrent.futures import ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool

import numpy as np

from ..._util.children import pool_executor, terminate_pool
from ...errors import DesignError
from ..evaluate import DesignEvaluation, evaluate_design
from ..problem import DesignProblem
from .chunks import (
    BatchInterrupted,
    ChunkResult,
    ProgressCallback,
    WorkerId,
    chunk_bounds,
    collect_chunks,
    timed_chunk,
)

#: Seconds allowed for every worker of a local pool to start and warm up.
START_TIMEOUT_S = 120.0
#: Why a pool worker may die while starting, said with the error.
_BROKEN_POOL_HINT = (
    "a design worker process exited abruptly (out of memory, killed, or the main script runs its "
    'command on import: a script that starts a pool needs an `if __name__ == "__main__":` guard, '
    "since each spawned worker imports it)"
)
#: Most local worker processes a pool may start.
MAX_WORKERS = 64

#: The problem of this worker process, set once by :func:`_init_worker`.
_WORKER_PROBLEM: DesignProblem | None = None


def _init_worker(problem: DesignProblem) -> None:
    """Set up a pool worker: ignore Ctrl-C, keep the problem, warm the imports and gait template."""
    global _WORKER_PROBLEM
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _WORKER_PROBLEM = problem
    evaluate_design(problem, problem.baseline_x())


def _pool_chunk(xs: np.ndarray) -> ChunkResult:
    """The unit of work of a pool task: rows of this worker's problem (see :func:`_init_worker`)."""
    if _WORKER_PROBLEM is None:  # pragma: no cover - only if the initializer did not run
        raise DesignError("design pool worker has no problem: it was not started by LocalBackend")
    return timed_chunk(_WORKER_PROBLEM, xs)


def _worker_pid(hold_s: float) -> int:
    """This worker's process id, after holding it ``hold_s`` seconds.

    So that the others take the next tasks.
    """
    time.sleep(hold_s)
    return os.getpid()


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
        if (
            isinstance(workers, bool)
            or not isinstance(workers, int)
            or not 1 <= workers <= MAX_WORKERS
        ):
            raise DesignError(
                f"workers = {workers!r} breaks the limit 1 <= workers <= {MAX_WORKERS} (an integer)"
            )
        self.workers = workers
        self.last_worker_cpu_s: dict[WorkerId, float] = {}
        self._pool: ProcessPoolExecutor | None = None
        self._pool_problem: DesignProblem | None = None

    @property
    def description(self) -> str:
        """What runs the evaluations."""
        return (
            "this process" if self.workers == 1 else f"local process pool, {self.workers} workers"
        )

    def _executor(self, problem: DesignProblem) -> ProcessPoolExecutor:
        if self._pool is not None and self._pool_problem is not problem:
            self.close()
        if self._pool is None:
            # workers ignore Ctrl-C (the parent handles it) and die with the parent, even by kill -9
            self._pool = pool_executor(
                self.workers, "spawn", initializer=_init_worker, initargs=(problem,)
            )
            self._pool_problem = problem
        return self._pool

    def start(self, problem: DesignProblem, timeout_s: float = START_TIMEOUT_S) -> None:
        """Start every worker for ``problem`` and wait until each is warm (no-op with one worker).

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
                raise DesignError(
                    f"only {len(seen)} of {self.workers} design workers started "
                    f"within {timeout_s:g} s"
                )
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
                self.last_worker_cpu_s = {
                    (os.getpid(), threading.get_ident()): time.thread_time() - start
                }
            return [out[i] for i in range(len(xs))]
        pool = self._executor(problem)
        self.last_worker_cpu_s = {}
        try:
            futures = {
                pool.submit(_pool_chunk, xs[lo:hi]): (lo, hi)
                for lo, hi in chunk_bounds(len(xs), self.workers)
            }
            return collect_chunks(
                futures,
                len(xs),
                progress,
                lambda fs: [f.cancel() for f in fs],
                self.last_worker_cpu_s,
            )
        except BrokenProcessPool:
            self.close()
            raise DesignError(_BROKEN_POOL_HINT) from None

    def close(self) -> None:
        """Stop the worker processes (running chunks are abandoned)."""
        if self._pool is not None:
            terminate_pool(self._pool)  # not shutdown(): it would wait for the running chunks
            self._pool = None
            self._pool_problem = None
