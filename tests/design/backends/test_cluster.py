"""backends.cluster: Dask gives the designs of this process and of the local pool; bad schedulers
fail fast."""

from __future__ import annotations

import time

import numpy as np
import pytest

from leg_pin.design.backends import (
    DaskBackend,
    LocalBackend,
)
from leg_pin.design.nsga2 import optimise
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
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        Client(cluster) as client,
    ):
        f3, x3 = _front(optimise(problem, BUDGET, SEED, DaskBackend(client=client), progress=False))
    assert np.array_equal(x1, x2) and np.array_equal(x1, x3)
    assert np.array_equal(f1, f2) and np.array_equal(f1, f3)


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


def test_a_silent_listener_or_an_http_server_is_no_scheduler_within_the_timeout():
    import http.server
    import socket
    import threading

    silent = socket.create_server(
        ("127.0.0.1", 0)
    )  # accepts (the kernel's backlog) and never writes
    http_server = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), http.server.BaseHTTPRequestHandler
    )
    threading.Thread(target=http_server.serve_forever, daemon=True).start()
    try:
        cases = [
            (f"tcp://127.0.0.1:{silent.getsockname()[1]}", "no Dask scheduler answered"),
            (f"tcp://127.0.0.1:{http_server.server_port}", "no Dask scheduler answered"),
            (
                f"ws://127.0.0.1:{http_server.server_port}",
                "an HTTP server, not a Dask websocket endpoint",
            ),
        ]
        for address, message in cases:
            start = time.perf_counter()
            with pytest.raises(DesignError, match=message):
                DaskBackend(address, timeout_s=0.3)
            assert (
                time.perf_counter() - start < 2.0
            )  # before: no limit of its own (45 s until killed)
    finally:
        http_server.shutdown()
        http_server.server_close()
        silent.close()


def test_a_real_scheduler_passes_the_handshake_probe():
    from distributed import LocalCluster

    with LocalCluster(
        n_workers=1,
        threads_per_worker=1,
        processes=False,
        dashboard_address=None,
        protocol="tcp://",
    ) as cluster:
        backend = DaskBackend(cluster.scheduler_address, timeout_s=5.0)
        try:
            assert backend.workers == 1 and backend.address == cluster.scheduler_address
        finally:
            backend.close()
