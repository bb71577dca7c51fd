"""Helper processes that never outlive the process that started them.

* :func:`die_with_parent`: called first thing in a helper process (a pool worker's initializer,
  the figure helper's main), it asks Linux to send the helper a signal when its parent dies
  (``prctl(PR_SET_PDEATHSIG)`` through ctypes), so even ``kill -9`` of the parent leaves no
  orphan; where that is not available it does nothing.
* :func:`process_pool`: a :class:`~concurrent.futures.ProcessPoolExecutor` whose workers die with
  the parent; a worker that dies makes the pool's futures fail (``BrokenProcessPool``), never
  hang, and leaving the block by an exception (an error, Ctrl-C, SIGTERM) terminates the workers
  instead of waiting for their tasks, as ``concurrent.futures`` and Dask treat a lost worker.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager
from typing import Any

#: prctl option number of PR_SET_PDEATHSIG (linux/prctl.h).
PR_SET_PDEATHSIG = 1


def die_with_parent(parent_pid: int, signum: int = signal.SIGTERM) -> bool:
    """Have this process receive ``signum`` when its parent dies (Linux).

    Exit now if the parent has already died.

    Args:
        parent_pid: Process id of the parent that started this process (checked after the call,
            since the parent may have died before it).
        signum: Signal to receive (SIGTERM lets a helper remove its temporary files first).

    Returns:
        Whether the request is in place (False where prctl is not available).
    """
    if not sys.platform.startswith("linux"):
        return False
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        if libc.prctl(PR_SET_PDEATHSIG, int(signum), 0, 0, 0) != 0:
            return False
    except (OSError, AttributeError):
        return False
    if os.getppid() != parent_pid:  # the parent died before the request was in place
        os.kill(os.getpid(), signum)
    return True


def _init_worker(
    parent_pid: int, initializer: Callable[..., object] | None, initargs: tuple
) -> None:
    """A pool worker's set-up: default SIGTERM, Ctrl-C left to the parent, death with the parent."""
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    die_with_parent(parent_pid, signal.SIGKILL)  # a worker owns no files: nothing to clean up
    if initializer is not None:
        initializer(*initargs)


def pool_executor(
    workers: int,
    start_method: str = "spawn",
    initializer: Callable[..., object] | None = None,
    initargs: tuple = (),
) -> ProcessPoolExecutor:
    """A process pool whose workers ignore Ctrl-C (the parent handles it) and die with the parent.

    Args:
        workers: Worker processes, >= 1.
        start_method: ``"spawn"`` or ``"fork"`` (multiprocessing's start methods).
        initializer: Called once in each worker after the set-up, with ``initargs``.
        initargs: Arguments of ``initializer``.

    Returns:
        The executor; stop it with :func:`terminate_pool` to abandon running tasks (an error, a
        signal), ``shutdown`` to let them finish.
    """
    return ProcessPoolExecutor(
        workers,
        mp_context=multiprocessing.get_context(start_method),
        initializer=_init_worker,
        initargs=(os.getpid(), initializer, initargs),
    )


def terminate_pool(pool: ProcessPoolExecutor, timeout_s: float = 5.0) -> None:
    """Stop a pool's workers now (running tasks abandoned) and wait until they are gone.

    Killing the workers breaks the pool: its manager thread fails every task still in its table
    (``BrokenProcessPool``). On CPython before 3.12 that thread raises ``InvalidStateError`` (a
    traceback on stderr) on a future the caller cancelled whose task still waits in the table
    (CPython gh-107219): ``cancel()`` marks the future only, and the thread drops the task when it
    next fills the call queue, which, with every worker busy, it had not. So the thread is first
    asked to cancel and drop the waiting tasks itself (``shutdown(cancel_futures=True)`` without
    waiting, which leaves the running tasks), and the workers are stopped once it has, or after
    :data:`DRAIN_TIMEOUT_S`.

    A worker stopped while it sends a result leaves half a message in the result pipe, and the
    manager thread, reading it, would wait for the rest for ever (this process holds the pipe's
    write end too, so no end of file comes): neither this function nor the interpreter's exit,
    which joins that thread, would return. So once the workers are gone this process closes its
    write end: the read then ends (end of file), the pool counts as broken and shuts down. Results
    already whole in the pipe are still read. (A process forked from this one while the pool ran
    holds a copy of that write end too; leg_pin forks no such process.)

    Args:
        pool: The executor.
        timeout_s: Seconds the workers are given, together, to end after SIGTERM before SIGKILL [s].
    """
    # CPython's internals, read before shutdown() drops them: pid -> Process map, results queue,
    # manager thread
    known = getattr(pool, "_processes", None)
    processes = list(known.values()) if isinstance(known, dict) else []
    result_queue = getattr(pool, "_result_queue", None)  # a SimpleQueue
    writer = getattr(result_queue, "_writer", None)
    manager = getattr(pool, "_executor_manager_thread", None)
    pool.shutdown(wait=False, cancel_futures=True)
    _wait_tasks_dropped(pool, manager)
    for process in processes:
        if process.is_alive():
            process.terminate()
    deadline = time.monotonic() + timeout_s
    for process in processes:
        process.join(timeout=max(0.0, deadline - time.monotonic()))
    for process in processes:
        if process.is_alive():  # e.g. spawned while SIGTERM was ignored, before its set-up ran
            process.kill()
            process.join()
    if writer is not None:
        writer.close()
    if isinstance(manager, threading.Thread) and manager is not threading.current_thread():
        manager.join()
    if result_queue is not None:
        result_queue.close()  # what shutdown(wait=True) would close (its pipe's file descriptors)


#: Seconds :func:`terminate_pool` waits for the manager thread to drop the waiting tasks [s] (it
#: takes well under a millisecond, unless the thread is stuck reading a half-sent result).
DRAIN_TIMEOUT_S = 1.0


def _wait_tasks_dropped(pool: ProcessPoolExecutor, manager: object) -> None:
    """Wait until the manager thread has cancelled and dropped the waiting tasks (or ended).

    ``shutdown(cancel_futures=True)`` sets the executor's ``_cancel_pending_futures``, and the
    thread clears it once its table holds only running tasks; a thread that has ended holds none.

    Args:
        pool: The executor, just shut down without waiting.
        manager: Its manager thread (None: it never started, no task was submitted).
    """
    if not isinstance(manager, threading.Thread):
        return
    deadline = time.monotonic() + DRAIN_TIMEOUT_S
    while (
        manager.is_alive()
        and getattr(pool, "_cancel_pending_futures", False)
        and time.monotonic() < deadline
    ):
        time.sleep(0.0005)


@contextmanager
def process_pool(
    workers: int, start_method: str = "spawn", **kwargs: Any
) -> Iterator[ProcessPoolExecutor]:
    """:func:`pool_executor` as a context: shut down on success, terminated on any exception.

    Args:
        workers: Worker processes, >= 1.
        start_method: ``"spawn"`` or ``"fork"``.
        **kwargs: ``initializer`` and ``initargs`` of :func:`pool_executor`.

    Yields:
        The executor.
    """
    pool = pool_executor(workers, start_method, **kwargs)
    try:
        yield pool
    except BaseException:
        terminate_pool(pool)
        raise
    pool.shutdown(wait=True)
