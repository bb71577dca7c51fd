"""backends.local: this process and a warm local pool give the same designs; Ctrl-C; a worker that
dies."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from leg_pin.design import bench as design_bench
from leg_pin.design.backends import (
    BatchInterrupted,
    LocalBackend,
)
from leg_pin.design.evaluate import evaluate_design
from leg_pin.design.problem import CONSTRAINT_NAMES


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


def _same(a, b):
    return all(
        np.array_equal(x.F, y.F) and np.array_equal(x.G, y.G) and x.violations == y.violations
        for x, y in zip(a, b, strict=True)
    )


def test_warm_pool_matches_this_process_and_restarts_for_another_problem(problem):
    xs = design_bench._batch(problem, 12, 5)
    stricter = dataclasses.replace(
        problem, constraints=dataclasses.replace(problem.constraints, stroke_margin_m=0.020)
    )
    serial = [evaluate_design(problem, x) for x in xs]
    serial_stricter = [evaluate_design(stricter, x) for x in xs]
    stroke = CONSTRAINT_NAMES.index("gait_stroke_margin")
    assert not np.array_equal([e.G[stroke] for e in serial], [e.G[stroke] for e in serial_stricter])
    pool = LocalBackend(2)
    try:
        pool.start(problem)
        assert _same(pool.map(problem, xs), serial)
        assert 1 <= len(pool.last_worker_cpu_s) <= 2 and all(
            c > 0 for c in pool.last_worker_cpu_s.values()
        )
        # another problem: the workers keep their problem, so the pool must restart with the new one
        assert _same(pool.map(stricter, xs), serial_stricter)
    finally:
        pool.close()


def _run_script(code: str, tmp_path, timeout_s: float = 120.0) -> subprocess.CompletedProcess:
    script = tmp_path / "run_design.py"
    script.write_text(textwrap.dedent(code))
    return subprocess.run(
        [sys.executable, str(script)],
        capture_output=True,
        text=True,
        timeout=timeout_s,
        cwd=tmp_path,
    )


def test_a_worker_that_dies_is_a_design_error(tmp_path):
    # no main guard: each spawned worker re-runs this file while it starts, and dies
    done = _run_script(
        """
        from leg_pin.design.backends import LocalBackend
        from leg_pin.design.problem import load_problem

        problem = load_problem()
        LocalBackend(2).map(problem, [problem.baseline_x()] * 4)
        """,
        tmp_path,
    )
    assert done.returncode != 0
    assert "DesignError: a design worker process exited abruptly" in done.stderr
    assert 'needs an `if __name__ == "__main__":` guard' in done.stderr
