"""The walk on the quadruped's fast variants: the targets met, the loops within their documented
bounds, the control rate that follows from the step, and what each model refuses."""

from __future__ import annotations

import numpy as np
import pytest

from leg_pin.analysis.walk.metrics import walk_metrics
from leg_pin.errors import LegPinValueError
from leg_pin.model.quadruped_description import load_quadruped_parameters
from leg_pin.motion.trot import TrotSpec
from leg_pin.sim.walk import HYDRAULIC_MAX_STEP_S, RECORD_HZ, WalkSpec, control_hz, simulate_walk

#: The loop gaps each model keeps during a walk [m] (docs/fast-model.md: measured 4.0 um on the
#: fast model and 16 um on the learning one over the walk table's 10 s walks).
LOOP_GAP_BOUND_M = {"fast": 0.5e-3, "learning": 2e-3}


def _walk(model: str, state: str = "estimated"):
    """2 s of start-up and 1 s measured at step 0.3 m (0.6 m/s): the 3 s walk of test_walk.py."""
    params = load_quadruped_parameters()
    trot = TrotSpec("straight", 0.3, 0.15, 1.0, height_m=params.leg.nominal_height)
    return simulate_walk(WalkSpec(trot, duration_s=1.0, model=model, state=state), params)


@pytest.fixture(scope="module")
def fast():
    return _walk("fast")


@pytest.mark.slow
def test_a_three_second_walk_on_the_fast_model_meets_the_walk_targets(fast):
    m = walk_metrics(fast)
    assert fast.fell_at_s is None
    assert m.speed_error <= 0.05
    assert max(m.max_roll_deg, m.max_pitch_deg) <= 1.0
    assert m.height_error_m <= 0.010
    assert m.max_slip_m <= 0.005
    assert m.saturated_fraction <= 0.01 and fast.qp_fallbacks == 0
    assert m.met


@pytest.mark.slow
def test_the_fast_model_keeps_its_loops_within_the_documented_bound(fast):
    assert fast.loop_gap_m.shape == fast.t.shape
    assert 0.0 < fast.loop_gap_max_m <= LOOP_GAP_BOUND_M["fast"]
    assert fast.loop_gap_max_m == fast.loop_gap_m.max()


@pytest.mark.slow
def test_the_fast_model_runs_the_controller_at_1_khz_and_records_at_200_hz(fast):
    assert fast.control_steps == 3001  # t = 0 to 3 s, 1 ms apart
    assert np.allclose(np.diff(fast.t), 1.0 / RECORD_HZ, atol=1e-12)
    assert 0.0 < fast.simulation_s <= fast.wall_s and 0.0 < fast.simulation_cpu_s <= fast.cpu_s
    assert fast.simulated_s == pytest.approx(3.0, abs=1e-12)


@pytest.mark.slow
def test_the_learning_model_stands_and_trots_at_500_hz_with_its_loops_closed():
    # with the exact state: at 500 Hz the sensors' 1 ms latency is one 2 ms control period, and
    # the estimated walk has 3.2 % of its cylinder forces at the limit (docs/fast-model.md)
    r = _walk("learning", state="perfect")
    assert r.fell_at_s is None and walk_metrics(r).met
    assert r.control_steps == 1501  # 2 ms apart: one control step per MuJoCo step
    assert np.allclose(np.diff(r.t), 0.004, atol=1e-12)  # every second control step
    assert r.loop_gap_max_m <= LOOP_GAP_BOUND_M["learning"]


def test_the_control_rate_follows_the_step():
    assert control_hz(5e-5) == 1000.0 and control_hz(1e-3) == 1000.0
    assert control_hz(2e-3) == 500.0


@pytest.mark.parametrize("bad", ["fats", "", None, 2])
def test_an_unknown_model_is_refused(bad):
    trot = TrotSpec("straight", 0.3, 0.15, 1.0)
    with pytest.raises(
        LegPinValueError, match="model = .*: must be one of precise, fast, learning"
    ):
        WalkSpec(trot, model=bad)


@pytest.mark.parametrize("model", ["fast", "learning"])
def test_hydraulic_actuation_needs_a_short_step(model):
    trot = TrotSpec("straight", 0.3, 0.15, 1.0)
    with pytest.raises(
        LegPinValueError, match=f"longer than the hydraulic drive's {HYDRAULIC_MAX_STEP_S:g} s"
    ):
        WalkSpec(trot, actuation="hydraulic", model=model)
    WalkSpec(trot, actuation="hydraulic", model="precise")
