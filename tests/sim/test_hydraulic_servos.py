"""The servoed simulations under hydraulic actuation: the standing test, the leg's prototype."""

from __future__ import annotations

import numpy as np
import pytest

from leg_pin.analysis.validation.virtual_prototype import STRAIGHT_GAIT, mujoco_model, run_check
from leg_pin.errors import DynamicsModelError
from leg_pin.sim.stand import simulate_stand

pytestmark = pytest.mark.slow


def test_the_quadruped_stands_on_hydraulic_impedance_within_the_standing_targets():
    """Impedance about leg_pin's static forces, through the force loops, from rest pressures.

    Height and vertical force are the independent checks (0.03 mm, 0.26 % measured); the cylinder
    forces are the impedance's own feed-forward, so their check only shows the loops track it.
    """
    stand = simulate_stand(1.0, 0.5, actuation="hydraulic")
    assert stand.meets_targets, (stand.height_change_m, stand.vertical_force_error)
    assert stand.height_change_m < 1e-4  # m
    assert stand.vertical_force_error < 0.005


def test_the_hydraulic_leg_follows_its_gait_and_agrees_with_the_hand_model_between_load_steps():
    """The valve-flow position loop, no feed-forward: the hand model's forces are not used.

    Between the load steps the forces agree as closely as the ideal servos' (median 4 N, 90 % of
    the samples within 23 N); after each 8 kN load step the pressures take about 0.2 s to follow,
    which leaves the foot up to 8.3 mm off its path and the largest differences.
    """
    check = run_check("straight", STRAIGHT_GAIT, 201, None, mujoco_model(None, "hydraulic"))
    diff = np.abs(check.mujoco.tau - check.hand.tau)[check.away]
    assert np.median(diff, axis=0).max() < 6.0  # N
    assert np.percentile(diff, 90, axis=0).max() < 30.0  # N
    assert check.max_path_error_m < 0.015  # m
    lengths = check.simulation.lengths - check.simulation.target_lengths
    assert np.abs(lengths).max() < 1.5e-3  # m


def test_an_unknown_servo_actuation_is_refused():
    from leg_pin.dynamics.mujoco import MujocoModel

    with pytest.raises(DynamicsModelError, match="actuation = 'pneumatic': must be one of"):
        MujocoModel(actuation="pneumatic")


def test_the_force_loop_bandwidth_under_the_stance_load():
    """The front-left upper cylinder of the standing robot (about 4 kN of its weight) swept.

    Measured with 9 frequencies: -3 dB at 73 Hz and -8.9 deg at 10 Hz, against 78 Hz and
    -11.1 deg blocked, both loops at 1 kHz.
    """
    from leg_pin.sim.force_response import stance_force_response

    response = stance_force_response(np.array([10.0, 60.0, 100.0]), settle_s=0.5)
    assert 65.0 < response.bandwidth_hz() < 82.0  # Hz
    assert -12.0 < response.phase_at_deg(10.0) < -6.0  # deg
