"""Helper processes: a pool stopped while a worker is sending its result still shuts down."""

from __future__ import annotations

import gc
import os
import struct
import sys
import threading
import time
from concurrent.futures.process import BrokenProcessPool
from multiprocessing.queues import SimpleQueue
from pathlib import Path

import pytest

from leg_pin._children import pool_executor, terminate_pool


def _send_half_a_result(marker: str) -> None:
    """In the worker: write the first 100 bytes of a 1 MB message into the result pipe, then hang.

    This is where a worker stopped mid-send leaves the pipe (the pool's framing: a 4-byte big-endian
    length, then the pickle), without depending on how fast the parent reads.
    """
    (queue,) = [o for o in gc.get_objects() if isinstance(o, SimpleQueue)]  # the worker's result queue
    os.write(queue._writer.fileno(), struct.pack("!i", 1_000_000) + b"x" * 100)
    Path(marker).touch()
    time.sleep(600.0)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the fork start method")
def test_a_worker_stopped_while_it_sends_its_result_does_not_hang_the_pool(tmp_path):
    marker = tmp_path / "half-sent"
    pool = pool_executor(1, "fork")
    future = pool.submit(_send_half_a_result, str(marker))
    deadline = time.monotonic() + 60.0
    while not marker.exists() and time.monotonic() < deadline:
        time.sleep(0.01)
    assert marker.exists(), "the worker never wrote"
    stopper = threading.Thread(target=terminate_pool, args=(pool,), daemon=True)
    stopper.start()
    stopper.join(timeout=30.0)
    assert not stopper.is_alive(), "terminate_pool hung on a half-sent result"
    with pytest.raises(BrokenProcessPool) as broken:
        future.result(timeout=0)
    assert "end of file during message" in str(broken.value.__cause__)  # the read the fix ends
