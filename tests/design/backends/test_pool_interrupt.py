"""A pool stopped after its caller cancelled the waiting tasks (Ctrl-C during
``design --workers K``).

On CPython before 3.12 the pool's manager thread, failing the tasks of a pool whose workers were
killed, raised ``InvalidStateError`` on a future cancelled while its task still waited in its
table (CPython gh-107219): a traceback on stderr before the command's last line. The scenario is
made deterministic: one busy worker, the call queue full, the rest of the tasks waiting.
"""

from __future__ import annotations

import threading
import time

from leg_pin._util.children import pool_executor, terminate_pool


def test_cancelled_waiting_tasks_leave_no_traceback_when_the_pool_is_stopped(monkeypatch):
    raised: list[BaseException | None] = []
    monkeypatch.setattr(threading, "excepthook", lambda args: raised.append(args.exc_value))
    pool = pool_executor(1, "spawn")
    futures = [pool.submit(time.sleep, 60.0) for _ in range(8)]
    deadline = time.monotonic() + 60.0
    # one task per worker plus one more go to the call queue (running, no longer cancellable) ...
    while not futures[1].running() and time.monotonic() < deadline:
        time.sleep(0.005)
    assert futures[1].running(), "the pool never queued its first tasks"
    # ... and the manager thread, woken by no result, keeps the others in its table
    assert all(f.cancel() for f in futures[2:])
    manager = pool._executor_manager_thread
    start = time.monotonic()
    terminate_pool(pool)
    assert time.monotonic() - start < 10.0
    assert manager is not None and not manager.is_alive()
    assert raised == []
    assert all(f.cancelled() for f in futures[2:])
    assert all(f.done() and not f.cancelled() for f in futures[:2])  # failed: BrokenProcessPool
