"""The walk is bit-repeatable across processes, whatever their hash seed (PYTHONHASHSEED).

The seed moved the heap, and ProxQP's vectorised builds (AVX2, AVX-512) round according to where
their buffers fall: the stance forces, then the walk, differed in the last bits from process to
process. The stance QP loads proxsuite's portable build (``leg_pin.control.stance_qp``); its default
solver, DAQP, solves each QP cold from the problem alone.
"""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
from helpers import REPO

from leg_pin.control.stance_qp import SOLVERS, QPSettings, StanceQP

#: The shortest walk (after the 2 s start-up): its qpos and tau_n differed before, from the first
#: samples on. The first block (its size argv[1]) moves the heap as another hash seed does.
_WALK = """
import hashlib, sys
_heap = bytearray(int(sys.argv[1]))
from leg_pin.motion.trot import TrotSpec
from leg_pin.sim.walk import WalkSpec, simulate_walk
r = simulate_walk(WalkSpec(TrotSpec("straight", 0.3, 0.15, 1.0), duration_s=0.005))
print(hashlib.sha256(r.qpos.tobytes()).hexdigest(), hashlib.sha256(r.tau_n.tobytes()).hexdigest())
"""


@pytest.mark.slow  # two walks of 2.005 s side by side, some 10 s
def test_walk_is_identical_across_hash_seeds():
    # one BLAS thread: its pool's start-up moves the heap at random; the seed and block are then
    # all that differ (before the fix: different qpos and tau_n for these two, every time)
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    runs = [
        subprocess.Popen(
            [sys.executable, "-c", _WALK, block],
            cwd=REPO,
            env={**env, "PYTHONHASHSEED": seed},
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for seed, block in (("1", "616"), ("2", "632"))
    ]
    outputs = [run.communicate(timeout=300) for run in runs]
    for run, (_, err) in zip(runs, outputs, strict=True):
        assert run.returncode == 0, err
    assert outputs[0][0] == outputs[1][0]


@pytest.mark.parametrize("solver", SOLVERS)
def test_stance_qp_gives_the_same_bits_wherever_its_solver_lies_in_memory(solver):
    rng = np.random.default_rng(0)
    feet = np.array(
        [[0.5, 0.25, -0.85], [0.5, -0.25, -0.85], [-0.5, 0.25, -0.85], [-0.5, -0.25, -0.85]]
    )
    statics = np.eye(3) * 400.0 + rng.normal(0.0, 50.0, (4, 3, 3))
    wrench = np.array([20.0, -10.0, 2400.0, 30.0, -40.0, 5.0])
    forces, heap = set(), []
    for k in range(16):  # a new solver each time (all kept), after a block 8 bytes longer
        qp = StanceQP(2400.0, QPSettings(solver=solver), tau_range_n=(-60000.0, 90000.0))
        heap += [bytearray(600 + 8 * k), qp]
        forces.add(qp.solve(feet, wrench, np.zeros((4, 3)), statics).forces_n.tobytes())
    assert len(forces) == 1
