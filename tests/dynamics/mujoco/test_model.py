"""The MuJoCo virtual prototype: registry entry, a shortened servoed run against the hand-derived
model, and its bad-input errors."""

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.dynamics.base import DynamicsModel
from leg_pin.dynamics.registry import available_models, get_model
from leg_pin.errors import DynamicsModelError, LegPinError, SimulationError, WorkspaceError
from leg_pin.model.description import ACTUATED_JOINTS
from leg_pin.motion.gait import GaitSpec, gait_trajectory
from leg_pin.motion.trajectory_csv import read_csv

pytest.importorskip("mujoco")

from leg_pin.analysis.validation.virtual_prototype import (  # noqa: E402
    TARGET_FORCE_N,
    TARGET_PATH_M,
    away_from_jumps,
    jump_instants,
    run_check,
)
from leg_pin.cli import main as leg_pin_main  # noqa: E402


def simulate_main(argv):
    """``leg-pin simulate ARGV``: the subcommand through the command line's one error wrapper."""
    return leg_pin_main(["simulate", *argv])


from leg_pin.dynamics.mujoco import MujocoModel, path_error  # noqa: E402
from leg_pin.loaders.mujoco import load_mujoco, mujoco_from_parameters  # noqa: E402


@pytest.fixture(scope="module")
def short_run():
    """The first 0.4 s of the validation gait's swing, 1 ms samples, no settling cycle."""
    traj = gait_trajectory(GaitSpec(), 2001)
    keep = traj.t <= 0.4
    t, p, v, a, f = (x[keep] for x in (traj.t, traj.p, traj.v, traj.a, traj.f_ground))
    model = MujocoModel(settle_cycles=0)
    result = model.inverse_dynamics(p, v, a, f, t=t)
    hand = get_model("hand").inverse_dynamics(p, v, a, f)
    return t, p, v, a, result, hand


def test_registered_and_implements_the_protocol():
    assert "mujoco" in available_models()
    model = get_model("mujoco")
    assert isinstance(model, DynamicsModel) and model.name == "mujoco"
    with pytest.raises(DynamicsModelError, match="pass the sample instants t"):
        model.inverse_dynamics(np.zeros((2, 3)), np.zeros((2, 3)), np.zeros((2, 3)))


def test_shortened_run_follows_the_path_and_matches_the_hand_model(short_run):
    t, p, v, a, result, hand = short_run
    sim = result.details
    settled = t >= 0.02  # the servos start from rest at t = 0 without the load they need
    assert path_error(sim, p).max() <= TARGET_PATH_M
    assert_close(sim.v[settled], v[settled], atol=1e-3, what="foot velocity [m/s]")
    assert_close(sim.a[settled], a[settled], atol=0.05, what="foot acceleration [m/s^2]")
    assert_close(
        result.tau[settled], hand.tau[settled], atol=TARGET_FORCE_N, what="servo vs hand forces [N]"
    )
    assert_close(result.lengths, hand.lengths, atol=2e-5, what="cylinder lengths [m]")
    assert sim.loop_gap_m.max() <= 1e-6
    assert sim.steps == round(0.4 / 5e-5)


def test_adams_check_on_a_fast_full_cycle():
    """A full (fast, 0.6 s) cycle with its settling cycle: the targets hold away from the jumps."""
    spec = GaitSpec(swing_s=0.3, stance_s=0.3)
    check = run_check("fast", spec, samples=301)
    assert check.simulation.settle_cycles == 1
    assert check.max_force_difference_n.max() <= TARGET_FORCE_N, check.max_force_difference_n
    assert check.max_path_error_m <= TARGET_PATH_M
    assert check.meets_targets
    assert not check.away[0] and not check.away[-1]  # t = period is the next cycle's lift-off


def test_jump_windows(params):
    spec = GaitSpec()
    assert_close(jump_instants(spec), [0.0, 0.5, 1.0, 1.5], atol=0.0, what="jumps [s]")
    t = np.array([0.0, 0.019, 0.02, 0.5, 0.51, 0.52, 1.0, 1.2, 1.519, 1.52, 2.0, 2.01])
    assert away_from_jumps(t, spec).tolist() == [
        False,
        False,
        True,
        False,
        False,
        True,
        False,
        True,
        False,
        True,
        False,
        False,
    ]


def test_gait_outside_the_strokes_and_non_periodic_settling_are_refused():
    model = MujocoModel()
    t = np.array([0.0, 0.01])
    far = np.array([[0.0, 0.0, -1.2], [0.0, 0.0, -1.2]])
    with pytest.raises(WorkspaceError):
        model.inverse_dynamics(far, np.zeros((2, 3)), np.zeros((2, 3)), t=t)
    line = np.array([[0.0, 0.0, -0.8], [0.0, 0.001, -0.8]])
    with pytest.raises(DynamicsModelError, match="settling needs a periodic"):
        model.inverse_dynamics(line, np.zeros((2, 3)), np.zeros((2, 3)), t=t)


def test_a_diverging_simulation_raises_naming_when():
    model = MujocoModel(
        settle_cycles=0, max_timestep_s=1e-3
    )  # 20x the stable step: the stiff servos chatter
    traj = gait_trajectory(GaitSpec(), 201)
    with pytest.raises(SimulationError, match=r"reached the hydraulic limit .* by t = [0-9.]+ s"):
        model.inverse_dynamics(traj.p, traj.v, traj.a, traj.f_ground, t=traj.t)


def test_a_leg_mujoco_cannot_assemble(params):
    with pytest.raises(WorkspaceError, match="cannot assemble the leg for MuJoCo"):
        mujoco_from_parameters(params.replace(geometry__l1=0.5))


def test_loaders_read_the_committed_files():
    leg, quadruped = load_mujoco("leg"), load_mujoco("quadruped")
    assert leg.model.nq == 15 and quadruped.model.nq == 7 + 60
    assert leg.loop_gaps().max() <= 1e-9 and quadruped.loop_gaps().max() <= 1e-9
    with pytest.raises(LegPinError, match="robot .hexapod. is not one of"):
        load_mujoco("hexapod")


def test_simulate_cli_writes_the_gait_csv(tmp_path, capsys):
    out = tmp_path / "sim.csv"
    code = simulate_main(
        ["--swing", "0.3", "--stance", "0.3", "--instants", "121", "--csv", str(out)]
    )
    assert code == 0
    table = read_csv(out)
    spec = GaitSpec(swing_s=0.3, stance_s=0.3)
    traj = gait_trajectory(spec, 121)
    assert_close(table.p, traj.p, atol=TARGET_PATH_M, what="simulated foot [m]")
    assert_close(table.f_ground, traj.f_ground, atol=0.0, what="ground force [N]")
    assert "paper's ADAMS" in capsys.readouterr().out


def test_simulate_cli_bad_gait_writes_no_csv(tmp_path, capsys):
    out = tmp_path / "bad.csv"
    assert simulate_main(["--height", "1.5", "--csv", str(out)]) == 2
    assert "simulate: error:" in capsys.readouterr().err
    assert not out.exists() and not list(tmp_path.iterdir())


def test_loops_opening_beyond_a_millimetre_stop_the_simulation():
    model = MujocoModel(settle_cycles=0)
    m = model.robot.model
    m.eq_solref[:, 0], m.eq_solimp[:, :2] = (
        1.0,
        0.1,
    )  # very soft loop connects: gravity pulls them open
    servo = [m.actuator(f"{name}_servo").id for name in ACTUATED_JOINTS]
    m.actuator_gainprm[servo, 0] *= 1e-4  # soft servos, so that they do not saturate first
    m.actuator_biasprm[servo, :3] *= 1e-4
    traj = gait_trajectory(GaitSpec(), 2001)
    with pytest.raises(SimulationError, match=r"diverged by t = [0-9.]+ s: largest loop gap"):
        model.inverse_dynamics(
            traj.p[:500], traj.v[:500], traj.a[:500], traj.f_ground[:500], t=traj.t[:500]
        )
