"""Batches cut into chunks, evaluated, collected back in batch order: what every back-end shares.

Chunks (:func:`chunk_bounds`): guided self-scheduling. A batch is cut into chunks whose size
falls with the designs still unassigned, ``ceil(remaining / (CHUNKS_PER_WORKER * workers))``:
large chunks first (few round trips, about 0.1 ms each), single designs at the end, so a worker
that drew cheap designs (an infeasible one skips the dynamics: 1.5-6 ms per design) takes more
work instead of waiting for the other at the end of every generation. The split depends only on
the batch size and the number of workers, and :func:`collect_chunks` puts the results back in
batch order, so it cannot change a result.

A ``KeyboardInterrupt`` while a batch runs cancels what has not started and propagates as
:class:`BatchInterrupted`, carrying the evaluations that had finished (in batch order).
"""

from __future__ import annotations

import math
import os
import threading
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, wait

import numpy as np

from ..evaluate import DesignEvaluation, evaluate_design
from ..problem import DesignProblem

#: Guided-scheduling divisor: each chunk takes 1 / (CHUNKS_PER_WORKER * workers) of the designs
#: left.
CHUNKS_PER_WORKER = 2

#: Called with the number of designs just finished.
ProgressCallback = Callable[[int], None]


class BatchInterrupted(KeyboardInterrupt):
    """Ctrl-C in a batch; ``finished`` maps batch index -> evaluation of each completed design."""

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
#: What a task sends back: the chunk's evaluations, the worker that evaluated them, its CPU time on
#: the chunk [s].
ChunkResult = tuple[list[DesignEvaluation], WorkerId, float]


def timed_chunk(problem: DesignProblem, xs: np.ndarray) -> ChunkResult:
    """Evaluate a chunk and report who did it and its CPU time (the unit of work of a Dask task)."""
    start = time.thread_time()
    evaluations = evaluate_chunk(problem, xs)
    return evaluations, (os.getpid(), threading.get_ident()), time.thread_time() - start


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


def collect_chunks(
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
