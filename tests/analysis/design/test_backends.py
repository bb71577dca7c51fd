"""Back-ends: this process, a warm local pool and Dask give the same designs; the guided split; bad schedulers."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from leg_pin.analysis.design import bench as design_bench
from leg_pin.analysis.design.backends import (
    CHUNKS_PER_WORKER,
    BatchInterrupted,
    DaskBackend,
    LocalBackend,
    chunk_bounds,
)
from leg_pin.analysis.design.evaluate import evaluate_design
from leg_pin.analysis.design.nsga2 import optimise
from leg_pin.analysis.design.problem import CONSTRAINT_NAMES
from leg_pin.errors import DesignError

BUDGET, SEED = 96, 3


def _front(run):
    return np.array([e.F for e in run.pareto()]), np.array([e.x for e in run.evaluations])


@pytest.mark.slow
def test_same_seed_same_front_on_every_backend(problem, small_run):
    assert (small_run.budget, small_run.seed) == (BUDGET, SEED)
    f1, x1 = _front(small_run)
    pool = LocalBackend(2)
    try:
        f2, x2 = _front(optimise(problem, BUDGET, SEED, pool, progress=False))
    finally:
        pool.close()
    from distributed import Client, LocalCluster

    with (
        LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster,
        Client(cluster) as client,
    ):
        f3, x3 = _front(optimise(problem, BUDGET, SEED, DaskBackend(client=client), progress=False))
    assert np.array_equal(x1, x2) and np.array_equal(x1, x3)
    assert np.array_equal(f1, f2) and np.array_equal(f1, f3)


def test_ctrl_c_in_this_process_returns_what_finished(problem):
    xs = np.tile(problem.baseline_x(), (6, 1))
    calls = []

    def progress(n):
        calls.append(n)
        if len(calls) == 3:
            raise KeyboardInterrupt

    with pytest.raises(BatchInterrupted) as info:
        LocalBackend(1).map(problem, xs, progress)
    assert sorted(info.value.finished) == [0, 1, 2]


@pytest.mark.parametrize(
    ("address", "message"),
    [
        ("udp://127.0.0.1:8786", "not a Dask address"),
        ("tcp://", "not a Dask address"),
        ("tcp://127.0.0.1:9", "cannot reach"),
    ],
)
def test_bad_scheduler_fails_within_seconds(address, message):
    start = time.perf_counter()
    with pytest.raises(DesignError, match=message):
        DaskBackend(address, timeout_s=2.0)
    assert time.perf_counter() - start < 10.0


@settings(max_examples=300, deadline=None, derandomize=True)
@given(n=st.integers(0, 5000), workers=st.integers(1, 16))
def test_chunks_cover_the_batch_in_falling_sizes(n, workers):
    """Properties of the guided split, not its formula: an exact ordered cover, falling sizes, no chunk over
    a fair share, single designs at the tail, every worker busy, and O(K log n) chunks (K chunks per round)."""
    bounds = chunk_bounds(n, workers)
    assert [i for lo, hi in bounds for i in range(lo, hi)] == list(range(n))  # every design once, in order
    sizes = [hi - lo for lo, hi in bounds]
    assert all(size >= 1 for size in sizes) and sizes == sorted(sizes, reverse=True)
    k = CHUNKS_PER_WORKER * workers
    assert all(size <= math.ceil(n / k) for size in sizes)  # no chunk larger than a 1/K share of the batch
    # The last min(n, K - 1) chunks hold one design each: no worker waits long for a large last chunk.
    tail = min(n, k - 1)
    assert sizes[len(sizes) - tail :] == [1] * tail
    assert len(bounds) >= min(n, workers)  # every worker gets a chunk when there are enough designs
    # Each chunk takes at least 1/K of what is left, so the designs left fall by (1 - 1/K) per chunk down to K.
    assert len(bounds) <= k * math.log(max(n / k, 1.0)) + k + 1


def _same(a, b):
    return all(
        np.array_equal(x.F, y.F) and np.array_equal(x.G, y.G) and x.violations == y.violations
        for x, y in zip(a, b, strict=True)
    )


def test_warm_pool_matches_this_process_and_restarts_for_another_problem(problem):
    xs = design_bench._batch(problem, 12, 5)
    stricter = dataclasses.replace(problem, constraints=dataclasses.replace(problem.constraints, stroke_margin_m=0.020))
    serial = [evaluate_design(problem, x) for x in xs]
    serial_stricter = [evaluate_design(stricter, x) for x in xs]
    stroke = CONSTRAINT_NAMES.index("gait_stroke_margin")
    assert not np.array_equal([e.G[stroke] for e in serial], [e.G[stroke] for e in serial_stricter])
    pool = LocalBackend(2)
    try:
        pool.start(problem)
        assert _same(pool.map(problem, xs), serial)
        assert 1 <= len(pool.last_worker_cpu_s) <= 2 and all(c > 0 for c in pool.last_worker_cpu_s.values())
        # another problem: the workers keep their problem, so the pool must restart with the new one
        assert _same(pool.map(stricter, xs), serial_stricter)
    finally:
        pool.close()


def _run_script(code: str, tmp_path, timeout_s: float = 120.0) -> subprocess.CompletedProcess:
    script = tmp_path / "run_design.py"
    script.write_text(textwrap.dedent(code))
    return subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=timeout_s, cwd=tmp_path
    )


def test_a_worker_that_dies_is_a_design_error(tmp_path):
    # no main guard: each spawned worker re-runs this file while it starts, and dies
    done = _run_script(
        """
        from leg_pin.analysis.design.backends import LocalBackend
        from leg_pin.analysis.design.problem import load_problem

        problem = load_problem()
        LocalBackend(2).map(problem, [problem.baseline_x()] * 4)
        """,
        tmp_path,
    )
    assert done.returncode != 0
    assert "DesignError: a design worker process exited abruptly" in done.stderr
    assert 'needs an `if __name__ == "__main__":` guard' in done.stderr


def test_a_silent_listener_or_an_http_server_is_no_scheduler_within_the_timeout():
    import http.server
    import socket
    import threading

    silent = socket.create_server(("127.0.0.1", 0))  # accepts (the kernel's backlog) and never writes
    http_server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), http.server.BaseHTTPRequestHandler)
    threading.Thread(target=http_server.serve_forever, daemon=True).start()
    try:
        cases = [
            (f"tcp://127.0.0.1:{silent.getsockname()[1]}", "no Dask scheduler answered"),
            (f"tcp://127.0.0.1:{http_server.server_port}", "no Dask scheduler answered"),
            (f"ws://127.0.0.1:{http_server.server_port}", "an HTTP server, not a Dask websocket endpoint"),
        ]
        for address, message in cases:
            start = time.perf_counter()
            with pytest.raises(DesignError, match=message):
                DaskBackend(address, timeout_s=0.3)
            assert time.perf_counter() - start < 2.0  # before: no limit of its own (45 s until killed)
    finally:
        http_server.shutdown()
        http_server.server_close()
        silent.close()


def test_a_real_scheduler_passes_the_handshake_probe():
    from distributed import LocalCluster

    with LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None, protocol="tcp://"
    ) as cluster:
        backend = DaskBackend(cluster.scheduler_address, timeout_s=5.0)
        try:
            assert backend.workers == 1 and backend.address == cluster.scheduler_address
        finally:
            backend.close()
