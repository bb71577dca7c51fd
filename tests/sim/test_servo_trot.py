"""The quadruped in MuJoCo: standing on its four feet (a shortened hold) and leg_pin's static
forces."""

from dataclasses import replace

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.errors import QuadrupedMotionError

pytest.importorskip("mujoco")

from leg_pin.sim.stand import simulate_stand, whole_robot_static_forces  # noqa: E402


def test_static_loads_balance_the_robot(params):
    tau, loads = whole_robot_static_forces()
    assert_close(loads.sum(), 2400.0, rtol=1e-12, what="sum of foot loads [N]")
    assert_close(loads[[0, 2]], loads[[1, 3]], rtol=1e-12, what="left vs right loads")
    assert loads[0] > loads[2], (
        "the legs' centres of mass lie ahead of the hips: the front feet carry more"
    )
    assert_close(tau[:, 2], np.zeros(4), atol=1e-9, what="swing cylinders standing [N]")


@pytest.mark.slow
def test_quadruped_stands_in_mujoco():
    result = simulate_stand(settle_s=0.5, hold_s=1.0)
    assert result.height_change_m <= 1e-3 * 1.0 / 5.0, "<= 1 mm over 5 s, scaled to the 1 s hold"
    assert result.vertical_force_error <= 5e-3
    assert result.cylinder_force_error.max() <= 1e-2
    assert_close(
        result.contact_force_n[-1, :, 2], result.static_loads_n, rtol=5e-3, what="foot loads [N]"
    )


def test_short_trot_and_its_viewer_page(tmp_path):
    """A fifth of a trot period: the replay's Pinocchio configurations put the feet where MuJoCo had
    them."""
    import pinocchio as pin

    from leg_pin.loaders import load_pinocchio
    from leg_pin.model.quadruped_description import LEG_NAMES
    from leg_pin.motion.trot import TrotSpec
    from leg_pin.sim.servo_trot import pinocchio_configurations, simulate_trot
    from leg_pin.viewer.trot import write_mujoco_trot_page as write_trot_page

    result = simulate_trot(TrotSpec("straight", 0.1, 0.05, 1.0), periods=0.2, settle_s=0.1)
    assert result.t.size == 41 and np.isfinite(result.tau).all()
    robot = load_pinocchio("quadruped")
    qs = pinocchio_configurations(result, robot)
    data = robot.model.createData()
    for i in (0, 20, 40):
        pin.framesForwardKinematics(robot.model, data, qs[i])
        for k, leg in enumerate(LEG_NAMES):
            foot = data.oMf[robot.foot_frame_ids[leg]].translation
            mj_foot = result.foot_position_m[i, k]
            assert_close(foot, mj_foot, atol=1e-9, what=f"{leg} foot at sample {i} [m]")
    page = write_trot_page(result, tmp_path / "trot.html", robot)
    assert page.stat().st_size > 10_000 and "MuJoCo" in page.read_text()[:20_000]
    # another robot (2 m trunk, hips 0.9 m apart from the middle) is refused, not drawn
    other = load_pinocchio(
        "quadruped", replace(robot.params, trunk_size=(2.0, 0.5, 0.25), hip_x=0.9)
    )
    with pytest.raises(QuadrupedMotionError, match="not the simulated one"):
        write_trot_page(result, tmp_path / "other.html", other)
    assert not (tmp_path / "other.html").exists()
