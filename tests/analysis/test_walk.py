"""The MuJoCo side of the walk: what the controller is given, servos off, the slip measure, one short walk."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest
from helpers import assert_close

from leg_pin.analysis.walk._mujoco import WalkModel, quat_to_matrix, rpy
from leg_pin.analysis.walk.metrics import contact_slip_m, stance_slip_m
from leg_pin.cli import main as leg_pin_main
from leg_pin.loaders.mujoco import load_mujoco
from leg_pin.model.mjcf import FOOT_RADIUS_M


class Recorder:
    """A proxy that records every attribute read through it (and through the objects it hands out)."""

    def __init__(self, target, log, prefix=""):
        object.__setattr__(self, "_target", target)
        object.__setattr__(self, "_log", log)
        object.__setattr__(self, "_prefix", prefix)

    def __getattr__(self, name):
        self._log.add(self._prefix + name)
        value = getattr(self._target, name)
        if isinstance(value, (int, float, np.ndarray)):
            return value
        return Recorder(value, self._log, f"{self._prefix}{name}.")

    def __getitem__(self, key):
        self._log.add(f"{self._prefix}[]")
        return Recorder(self._target[key], self._log, f"{self._prefix}[].")

    def __array__(self, dtype=None, copy=None):
        return np.asarray(self._target, dtype=dtype)


@pytest.fixture(scope="module")
def walking_model():
    robot = load_mujoco("quadruped", actuation="force")  # the walk's model: servos off
    mujoco.mj_step(robot.model, robot.data, nstep=20)  # 1 ms: the feet press into the ground
    return robot, WalkModel(robot.model)


def test_measurement_reads_only_joint_state_and_contact_geometry(walking_model):
    robot, walk = walking_model
    log: set[str] = set()
    meas = walk.measure(Recorder(robot.data, log), 0.0)
    assert log <= {"qpos", "qvel", "ncon", "contact", "contact.geom"}, sorted(log)
    assert not any("force" in name or "efc" in name for name in log)
    # and the measurement is the state: standing at qpos0 with the four feet on the ground
    assert meas.contact.all()
    assert_close(meas.trunk_rotation, np.eye(3), atol=1e-6, what="trunk rotation")
    assert_close(meas.lengths_m, robot.data.qpos[walk.qadr], atol=0.0, what="cylinder lengths")


def test_servos_are_off_and_force_actuators_act(walking_model):
    robot, walk = walking_model
    m, d = robot.model, robot.data
    servo = np.array([m.actuator(f"lf_{c}_servo").id for c in ("cylinder_upper", "cylinder_lower", "cylinder_swing")])
    d.ctrl[:] = 0.0
    d.ctrl[servo] = 0.05  # a servo target 5 cm off: would be 5e7 N with the servo on
    d.ctrl[walk.force[1]] = (1000.0, -500.0, 250.0)
    mujoco.mj_forward(m, d)
    assert np.all(d.actuator_force[servo] == 0.0)
    assert_close(d.actuator_force[walk.force[1]], [1000.0, -500.0, 250.0], atol=1e-9, what="force actuators")
    d.ctrl[:] = 0.0


def test_quaternion_and_rpy_conventions():
    angle = 0.3
    q = np.array([np.cos(angle / 2), np.sin(angle / 2), 0.0, 0.0])  # roll about x
    assert_close(rpy(quat_to_matrix(q)), [angle, 0.0, 0.0], atol=1e-12, what="roll")
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, np.array([0.9, 0.1, -0.3, 0.2]) / np.linalg.norm([0.9, 0.1, -0.3, 0.2]))
    assert_close(quat_to_matrix([0.9, 0.1, -0.3, 0.2]), mat.reshape(3, 3), atol=1e-12, what="rotation")


def test_rolling_foot_does_not_slip_but_a_sliding_one_does():
    t = np.linspace(0.0, 0.5, 101)
    stance = np.zeros((101, 1), dtype=bool)
    stance[:, 0] = True
    omega = np.zeros((101, 1, 3))
    omega[:, 0, 1] = 0.8  # turning about +y at 0.8 rad/s
    rolling = -np.cross(omega, [0.0, 0.0, -FOOT_RADIUS_M])  # centre velocity of rolling without slip
    assert contact_slip_m(t, rolling, omega, stance, 0.0) == pytest.approx(0.0, abs=1e-15)
    centre = np.cumsum(np.r_[[[0.0, 0.0, 0.0]], rolling[1:, 0] * np.diff(t)[:, None]], axis=0)[:, None, :]
    assert stance_slip_m(t, centre, stance, 0.0) == pytest.approx(FOOT_RADIUS_M * 0.8 * 0.4, rel=0.03)
    sliding = np.zeros((101, 1, 3))
    sliding[:, 0, 0] = 0.01  # 10 mm/s
    assert contact_slip_m(t, sliding, 0 * omega, stance, 0.0) == pytest.approx(0.01 * 0.4, rel=0.03)


@pytest.mark.slow
def test_three_second_straight_walk_meets_speed_attitude_height_and_slip_targets(tmp_path, capsys):
    """2 s of start-up and 1 s measured at step 0.3 m (0.6 m/s), through the command line."""
    csv = tmp_path / "walk.csv"
    code = leg_pin_main(["walk", "--step", "0.3", "--lift", "0.15", "--duration", "1", "--json", "--csv", str(csv)])
    summary = json.loads(capsys.readouterr().out)
    assert summary["fell_at_s"] is None
    assert summary["speed_error"] <= 0.05
    assert max(summary["max_roll_deg"], summary["max_pitch_deg"]) <= 1.0
    assert summary["height_error_m"] <= 0.010
    assert summary["max_slip_m"] <= 0.005
    assert summary["saturated_fraction"] <= 0.01 and summary["qp_fallbacks"] == 0
    assert code == (0 if summary["met"] else 1)
    header = csv.read_text().splitlines()[0].split(",")
    for column in ("t", "trunk_x", "trunk_roll", "foot_rh_z", "contact_lf_fz", "tau_rh_swing", "power_lf_upper"):
        assert column in header


class TickClock:
    """Consecutive start/stop readings ``durations[k]`` apart."""

    def __init__(self, durations):
        self.durations, self.now, self.running = list(durations), 0.0, False

    def __call__(self):
        if self.running:
            self.now += self.durations.pop(0)
        self.running = not self.running
        return self.now


def test_walk_benchmark_arithmetic_with_known_ticks():
    from types import SimpleNamespace

    from leg_pin.analysis.walk.bench import measure
    from leg_pin.bench import best_of

    walked = []

    def fake_walk():
        walked.append(True)
        return SimpleNamespace(control_s=1.5, control_steps=1200)

    wall = TickClock([0.004, 0.003, 0.005, 12.0])  # three repeats of 5 control steps, then the walk
    cpu = TickClock([0.0035, 0.0029, 0.0001, 11.0])
    m = measure(lambda job, n: best_of(job, n, wall, cpu), 3, simulate=fake_walk, states=5)
    assert wall.durations == [] and cpu.durations == [] and walked == [True]
    assert m["walk_control_step_us"] == pytest.approx(1e6 * 0.003 / 5)  # the fastest repeat, per step
    assert m["walk_control_step_cpu_us"] == pytest.approx(1e6 * 0.0029 / 5)  # CPU of that same repeat
    assert m["walk_10s_s"] == pytest.approx(12.0) and m["walk_10s_cpu_s"] == pytest.approx(11.0)
    assert m["walk_10s_control_us"] == pytest.approx(1250.0)
