"""Ctrl-C during ``leg-pin design --workers 2``, on the real command: exit 130 and exactly one line.

The pool's workers ignore SIGINT (the parent handles it), and stopping the pool after Ctrl-C had
cancelled the waiting chunks printed a traceback from the pool's manager thread before the last
line on CPython before 3.12 (``InvalidStateError: CANCELLED``, CPython gh-107219); see
``leg_pin._util.children.terminate_pool``. The signal comes at a random moment once the evaluations
run: the run's staging folder exists and both spawned workers have used CPU time.
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest
from helpers import REPO, default_signals

#: What ``design`` prints on Ctrl-C, its only line on stderr.
INTERRUPTED = "leg-pin design: interrupted: wrote the results of the evaluations that finished"
#: Seconds allowed for the run to start evaluating, and then to end after the signal [s].
TIMEOUT_S = 120.0
#: CPU time each worker has used when the evaluations count as started [s] (its warm-up is shorter).
WORKER_CPU_S = 0.3


def _workers(parent: psutil.Process) -> list[psutil.Process]:
    """The pool's spawned workers (multiprocessing's resource tracker is a child too, and no
    worker)."""
    found = []
    for child in parent.children(recursive=True):
        try:
            if "spawn_main" in " ".join(child.cmdline()):
                found.append(child)
        except psutil.Error:
            pass
    return found


def _busy(workers: list[psutil.Process]) -> bool:
    try:
        return len(workers) >= 2 and all(w.cpu_times().user >= WORKER_CPU_S for w in workers)
    except psutil.Error:
        return False


def _wait_evaluating(popen: subprocess.Popen, out: Path) -> list[psutil.Process]:
    """Wait until the run evaluates: its staging folder is there and both workers have computed."""
    parent = psutil.Process(popen.pid)
    deadline = time.monotonic() + TIMEOUT_S
    while time.monotonic() < deadline and popen.poll() is None:
        workers = _workers(parent)
        if any(out.glob(".leg-pin.*.stage")) and _busy(workers):
            return workers
        time.sleep(0.02)
    raise AssertionError(f"the run never started evaluating (exit {popen.poll()})")


def interrupt_design(
    tmp_path: Path, delay_s: float
) -> tuple[int | None, str, list[psutil.Process]]:
    """Run ``python -m leg_pin design --workers 2``, send SIGINT ``delay_s`` after it evaluates.

    Args:
        tmp_path: A fresh folder (the run's working folder; outputs into ``design/``).
        delay_s: Seconds between the start of the evaluations and the signal [s].

    Returns:
        The exit code, stderr, and the workers seen.
    """
    out = tmp_path / "design"
    env = dict(os.environ, PYTHONPATH=str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    argv = ["design", "--budget", "100000", "--seed", "1", "--workers", "2", "--out", str(out),
            "--no-virtual-prototype"]  # fmt: skip
    popen = subprocess.Popen(
        [sys.executable, "-m", "leg_pin", *argv],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        preexec_fn=default_signals,  # whatever pytest inherited (nohup, a background job)
    )
    try:
        workers = _wait_evaluating(popen, out)
        time.sleep(delay_s)
        popen.send_signal(signal.SIGINT)
        _, err = popen.communicate(timeout=TIMEOUT_S)
    finally:
        if popen.poll() is None:
            popen.kill()
            popen.wait()
    return popen.returncode, err.decode(), workers


@pytest.mark.slow
def test_ctrl_c_during_a_pooled_design_is_one_line_and_exit_130(tmp_path):
    rng = random.Random(130)
    for run in range(3):
        folder = tmp_path / f"run{run}"
        folder.mkdir()
        code, err, workers = interrupt_design(folder, rng.uniform(0.0, 1.5))
        assert (code, err.splitlines()) == (130, [INTERRUPTED]), err
        _, alive = psutil.wait_procs(workers, timeout=10)
        assert not alive, f"workers left running: {[p.pid for p in alive]}"
        assert (folder / "design" / "pareto.csv").is_file()  # what finished is written
        assert not list((folder / "design").glob(".leg-pin.*"))  # no staging folder nor lock left
