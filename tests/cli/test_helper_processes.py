"""Every helper process cleans up and dies with its parent; a dead worker is an error, never a hang.

On the real commands in subprocesses (``python -m leg_pin ...``): SIGHUP and SIGQUIT at random
points of ``gait --csv``, SIGTERM during ``crosscheck`` (its figure helper), ``kill -9`` of
``design``'s main process (its pool), ``kill -9`` of one ``study --jobs 2`` worker.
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
from helpers import caught_signals, default_signals

from leg_pin.motion.trajectory_csv import read_csv

REPO = Path(__file__).resolve().parents[2]


def _start(argv: list[str], cwd: Path) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.Popen(
        [sys.executable, "-m", "leg_pin", *argv],
        cwd=cwd,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=default_signals,
    )


def _handlers_installed(pid: int) -> bool:
    """leg_pin's handlers are in place (all four signals caught: the interpreter's start-up is
    over)."""
    return {signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT} <= caught_signals(pid)


def _wait_for(condition, seconds: float = 60.0) -> None:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline and not condition():
        time.sleep(0.005)


def _wait_started(proc: subprocess.Popen) -> None:
    """Until leg_pin's signal handlers are in place (or the run ended)."""
    _wait_for(lambda: proc.poll() is not None or _handlers_installed(proc.pid))


def _temporaries(folder: Path) -> list[Path]:
    return [p for p in folder.rglob("*") if p.name.endswith((".tmp", ".stage"))]


@pytest.mark.slow
@pytest.mark.parametrize(
    "sig, code, word", [(signal.SIGHUP, 129, "hung up"), (signal.SIGQUIT, 131, "quit")]
)
def test_hangup_and_quit_unwind_like_sigterm(tmp_path, sig, code, word):
    csv = tmp_path / "gait.csv"
    csv.write_text("previous\n")
    rng = random.Random(int(sig))
    interrupted = 0
    for delay in (rng.uniform(0.0, 0.3), rng.uniform(0.3, 0.8)):
        proc = _start(
            ["gait", "--csv", str(csv), "--model", "pinocchio", "--instants", "20001"], tmp_path
        )
        _wait_started(proc)
        time.sleep(delay)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)
        assert proc.returncode in (0, code), err
        if proc.returncode == code:
            interrupted += 1
            assert err.strip() in (
                f"leg-pin gait: {word}",
                f"leg-pin: {word}",
            )  # the latter: before the imports
        # as it was, or whole: a signal that comes after the rename (the run's last ~30 ms) ends the
        # run with the new file already in place
        assert csv.read_text() == "previous\n" or len(read_csv(csv).t) == 20001
        assert _temporaries(tmp_path) == [] and not list(tmp_path.glob("core*"))
    assert interrupted >= 1


@pytest.mark.slow
def test_sigterm_during_crosscheck_leaves_no_figure_temporaries(tmp_path):
    out = tmp_path / "out"
    rng = random.Random(3)
    for delay in (rng.uniform(0.2, 0.6), rng.uniform(0.6, 1.2)):
        proc = _start(["crosscheck", "--out", str(out), "--instants", "201"], tmp_path)
        _wait_started(proc)
        helpers = psutil.Process(proc.pid).children(recursive=True)
        time.sleep(delay)
        proc.send_signal(signal.SIGTERM)
        proc.communicate(timeout=60)
        assert proc.returncode in (0, 143)
        assert _temporaries(tmp_path) == []
        _, alive = psutil.wait_procs(helpers, timeout=10)
        assert not alive


@pytest.mark.slow
def test_design_workers_die_with_a_killed_main_process(tmp_path):
    proc = _start(
        ["design", "--budget", "2400", "--workers", "2", "--out", str(tmp_path / "d"), "--quiet"],
        tmp_path,
    )
    parent = psutil.Process(proc.pid)
    _wait_for(lambda: proc.poll() is not None or len(parent.children()) >= 2)
    workers = parent.children(recursive=True)
    assert len(workers) >= 2, proc.communicate()
    proc.kill()  # kill -9: no clean-up code of the parent runs
    proc.communicate(timeout=30)
    _, alive = psutil.wait_procs(workers, timeout=10)
    assert not alive, f"orphaned pool processes: {[p.pid for p in alive]}"


@pytest.mark.slow
def test_a_killed_study_worker_is_an_error_not_a_hang(tmp_path):
    argv = [
        "study",
        "--out",
        str(tmp_path / "s"),
        "--no-convergence",
        "--peak-instants",
        "101",
        "--nodes",
        "64",
    ]
    proc = _start([*argv, "--jobs", "2", "--quiet"], tmp_path)
    parent = psutil.Process(proc.pid)
    _wait_for(lambda: proc.poll() is not None or len(parent.children()) >= 2)
    workers = parent.children()
    assert len(workers) >= 2, proc.communicate()
    os.kill(workers[0].pid, signal.SIGKILL)
    _, err = proc.communicate(
        timeout=60
    )  # before: the pool lost the task and the study waited forever
    assert proc.returncode == 2, err
    assert err.strip().startswith("leg-pin study: error: a sensitivity-study worker process died")
    assert not (tmp_path / "s" / "report.md").exists()
    _, alive = psutil.wait_procs(workers, timeout=10)
    assert not alive


def _consistent_design_folder(out: Path) -> str:
    """The folder is one run's whole result: its report names its seed, its CSV lists its design
    folders."""
    report = (out / "report.md").read_text()
    rows = (out / "pareto.csv").read_text().splitlines()[2:]  # after the units and the header
    assert len(rows) == len(list(out.glob("design_*"))), (rows, list(out.iterdir()))
    assert (out / "front.png").stat().st_size > 0
    return report


@pytest.mark.slow
def test_concurrent_designs_into_one_folder_and_signals_leave_one_whole_result(tmp_path):
    out = tmp_path / "D"
    argv = ["design", "--budget", "72", "--workers", "1", "--out", str(out), "--quiet"]
    procs = [
        _start([*argv, "--seed", str(seed), "--no-virtual-prototype"], tmp_path)
        for seed in (1, 2, 3, 4)
    ]
    results = [(p.wait(timeout=120), p.communicate()[1]) for p in procs]
    assert all(code in (0, 2) for code, _ in results), results
    assert any(code == 0 for code, _ in results)
    assert all("in use by another leg-pin run" in err for code, err in results if code == 2), (
        results
    )
    previous = _consistent_design_folder(out)
    assert _temporaries(tmp_path) == [] and not list(tmp_path.rglob("*.lock"))  # the lock: inside D
    # SIGTERM and Ctrl-C at random points, the virtual-prototype stage included: old or new folder,
    # whole
    rng = random.Random(5)
    for sig in (signal.SIGTERM, signal.SIGINT):
        proc = _start([*argv, "--seed", "4"], tmp_path)
        _wait_started(proc)
        time.sleep(rng.uniform(0.5, 4.0))
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=120)
        assert proc.returncode in (0, 130, 143), err
        report = _consistent_design_folder(out)
        assert report == previous or "seed 4" in report
        assert _temporaries(tmp_path) == [] and not list(
            tmp_path.rglob("*.lock")
        )  # the lock: inside D
