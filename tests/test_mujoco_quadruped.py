"""The quadruped in MuJoCo: standing on its four feet (a shortened hold) and leg_pin's static forces."""

import numpy as np
import pytest
from conftest import assert_close

pytest.importorskip("mujoco")

from leg_pin.quadruped.mujoco_stand import simulate_stand, whole_robot_static_forces  # noqa: E402


def test_static_loads_balance_the_robot(params):
    tau, loads = whole_robot_static_forces()
    assert_close(loads.sum(), 2400.0, rtol=1e-12, what="sum of foot loads [N]")
    assert_close(loads[[0, 2]], loads[[1, 3]], rtol=1e-12, what="left vs right loads")
    assert loads[0] > loads[2], "the legs' centres of mass lie ahead of the hips: the front feet carry more"
    assert_close(tau[:, 2], np.zeros(4), atol=1e-9, what="swing cylinders standing [N]")


def test_quadruped_stands_in_mujoco():
    result = simulate_stand(settle_s=0.5, hold_s=1.0)
    assert result.height_change_m <= 1e-3 * 1.0 / 5.0, "<= 1 mm over 5 s, scaled to the 1 s hold"
    assert result.vertical_force_error <= 5e-3
    assert result.cylinder_force_error.max() <= 1e-2
    assert_close(result.contact_force_n[-1, :, 2], result.static_loads_n, rtol=5e-3, what="foot loads [N]")
