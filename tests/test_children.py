"""Helper processes: a pool stopped while a worker is sending its result still shuts down.

The scenario runs in a child interpreter with a timeout: without the fix its pool's manager thread
waits for ever, and so would the exit of any interpreter it ran in (which joins that thread).
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

SCENARIO = textwrap.dedent(
    """
    import os, struct, sys, threading, time
    from concurrent.futures.process import BrokenProcessPool
    from pathlib import Path

    from leg_pin._util.children import pool_executor, terminate_pool

    def send_half_a_result(marker):
        # In the worker: the first 100 bytes of a 1 MB message into the result pipe (the pool's
        # framing: a 4-byte big-endian length, then the pickle), then hang. This is the state a
        # worker stopped mid-send leaves, whatever the speed of the parent's reads. The result
        # queue is a local of the caller, concurrent.futures' worker loop.
        queue = sys._getframe(1).f_locals["result_queue"]
        os.write(queue._writer.fileno(), struct.pack("!i", 1_000_000) + b"x" * 100)
        Path(marker).touch()
        time.sleep(600.0)

    if __name__ == "__main__":
        marker = Path(sys.argv[1])
        pool = pool_executor(1, "fork")
        future = pool.submit(send_half_a_result, str(marker))
        deadline = time.monotonic() + 60.0
        while not marker.exists() and time.monotonic() < deadline:
            time.sleep(0.01)
        assert marker.exists(), "the worker never wrote"
        stopper = threading.Thread(target=terminate_pool, args=(pool,), daemon=True)
        stopper.start()
        stopper.join(timeout=30.0)
        if stopper.is_alive():
            print("hung")
            os._exit(3)  # the manager thread would hold the interpreter's exit too
        try:
            future.result(timeout=0)
        except BrokenProcessPool as broken:
            print("broken:", " ".join(str(broken.__cause__).split()))
    """
)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the fork start method")
def test_a_worker_stopped_while_it_sends_its_result_does_not_hang_the_pool(tmp_path):
    script = tmp_path / "scenario.py"
    script.write_text(SCENARIO)
    run = subprocess.run(
        [sys.executable, str(script), str(tmp_path / "half-sent")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, (run.stdout, run.stderr)
    assert run.stdout.startswith("broken:"), run.stdout  # the pool is broken, not hung
    assert (
        "got end of file during message" in run.stdout
    )  # the read the fix ends: the case under test
