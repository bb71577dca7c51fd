"""Helper processes: a pool stopped while a worker sends its result still shuts down."""

from __future__ import annotations

import sys
import threading
import time
from concurrent.futures.process import BrokenProcessPool

import pytest

from leg_pin._children import pool_executor, terminate_pool

RESULT_BYTES = 50_000_000  # ~800 pipe buffers: the manager thread needs seconds to read them here


def _result(n: int) -> bytes:
    return b"x" * n


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="fork start method and pipe sizes of Linux")
def test_a_worker_stopped_while_it_sends_its_result_does_not_hang_the_pool():
    pool = pool_executor(1, "fork")
    future = pool.submit(_result, RESULT_BYTES)
    end = time.monotonic() + 0.5
    while time.monotonic() < end:  # this thread holds the interpreter lock: the result is read slowly
        pass
    stopper = threading.Thread(target=terminate_pool, args=(pool,), daemon=True)
    stopper.start()
    stopper.join(timeout=30.0)
    assert not stopper.is_alive(), "terminate_pool hung on a half-sent result"
    with pytest.raises(BrokenProcessPool) as broken:
        future.result(timeout=0)
    # the worker was stopped mid-message (the case under test), not before or after it
    assert "end of file during message" in str(broken.value.__cause__)
