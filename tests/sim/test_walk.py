"""The MuJoCo side of the walk: what the controller is given, servos off, one short walk, checks,
benchmark."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest
from helpers import assert_close

from leg_pin.cli import main as leg_pin_main
from leg_pin.loaders.mujoco import load_mujoco
from leg_pin.model.quadruped_description import LEG_NAMES, load_quadruped_parameters
from leg_pin.sim._walk_model import WalkModel, quat_to_matrix, rpy


class Recorder:
    """A proxy that records every attribute read through it (and through the objects it hands
    out)."""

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
    servo = np.array(
        [
            m.actuator(f"lf_{c}_servo").id
            for c in ("cylinder_upper", "cylinder_lower", "cylinder_swing")
        ]
    )
    d.ctrl[:] = 0.0
    d.ctrl[servo] = 0.05  # a servo target 5 cm off: would be 5e7 N with the servo on
    d.ctrl[walk.force[1]] = (1000.0, -500.0, 250.0)
    mujoco.mj_forward(m, d)
    assert np.all(d.actuator_force[servo] == 0.0)
    assert_close(
        d.actuator_force[walk.force[1]], [1000.0, -500.0, 250.0], atol=1e-9, what="force actuators"
    )
    d.ctrl[:] = 0.0


def test_quaternion_and_rpy_conventions():
    angle = 0.3
    q = np.array([np.cos(angle / 2), np.sin(angle / 2), 0.0, 0.0])  # roll about x
    assert_close(rpy(quat_to_matrix(q)), [angle, 0.0, 0.0], atol=1e-12, what="roll")
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(
        mat, np.array([0.9, 0.1, -0.3, 0.2]) / np.linalg.norm([0.9, 0.1, -0.3, 0.2])
    )
    assert_close(
        quat_to_matrix([0.9, 0.1, -0.3, 0.2]), mat.reshape(3, 3), atol=1e-12, what="rotation"
    )


@pytest.mark.slow
def test_three_second_straight_walk_meets_speed_attitude_height_and_slip_targets(tmp_path, capsys):
    """2 s of start-up and 1 s measured at step 0.3 m (0.6 m/s), through the command line."""
    csv = tmp_path / "walk.csv"
    code = leg_pin_main(
        ["walk", "--step", "0.3", "--lift", "0.15", "--duration", "1", "--json", "--csv", str(csv)]
    )
    summary = json.loads(capsys.readouterr().out)
    assert summary["fell_at_s"] is None
    assert summary["speed_error"] <= 0.05
    assert max(summary["max_roll_deg"], summary["max_pitch_deg"]) <= 1.0
    assert summary["height_error_m"] <= 0.010
    assert summary["max_slip_m"] <= 0.005
    assert summary["saturated_fraction"] <= 0.01 and summary["qp_fallbacks"] == 0
    assert code == (0 if summary["met"] else 1)
    units, header = (line.split(",") for line in csv.read_text().splitlines()[:2])
    assert units[0].startswith("# units: ") and len(units) == len(header)  # one unit per column
    for column in (
        "t",
        "trunk_x",
        "trunk_roll",
        "foot_rh_z",
        "contact_lf_fz",
        "tau_rh_swing",
        "power_lf_upper",
    ):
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


@pytest.fixture(scope="module")
def control_recording():
    """The controller's inputs and forces over a short closed-loop walk (fast model)."""
    from leg_pin.sim.bench import record_control

    return record_control(duration_s=0.2)


def test_recorded_walk_replays_to_the_same_forces_bit_for_bit(control_recording):
    """The controller is a deterministic function of its inputs: the bench's replay of a walk's
    inputs solves that walk's QPs and gives its forces exactly."""
    rec = control_recording
    assert rec.timed_from > 0
    assert len(rec.measurements) - rec.timed_from == 201  # 0.2 s at 1 kHz, both ends
    controller = rec.controller(0)
    for m, tau in zip(rec.measurements, rec.tau_n, strict=True):
        assert np.array_equal(controller.step(m).tau_n, tau)
    resumed = rec.controller()  # brought through the start-up: the trot's first step follows
    assert np.array_equal(
        resumed.step(rec.measurements[rec.timed_from]).tau_n, rec.tau_n[rec.timed_from]
    )


def test_walk_benchmark_arithmetic_with_known_ticks(control_recording):
    from types import SimpleNamespace

    from leg_pin.bench import best_of
    from leg_pin.sim.bench import measure_walk_benchmark

    walked = []

    def fake_walk():
        walked.append(True)
        return SimpleNamespace(control_s=1.5, control_steps=1200)

    steps = len(control_recording.measurements) - control_recording.timed_from
    wall = TickClock([0.004, 0.003, 0.005, 12.0])  # three repeats of the timed steps, the walk
    cpu = TickClock([0.0035, 0.0029, 0.0001, 11.0])
    m = measure_walk_benchmark(
        lambda job, n: best_of(job, n, wall, cpu),
        3,
        simulate=fake_walk,
        recording=control_recording,
    )
    assert wall.durations == [] and cpu.durations == [] and walked == [True]
    assert m["walk_control_step_us"] == pytest.approx(1e6 * 0.003 / steps)  # the fastest, per step
    assert m["walk_control_step_cpu_us"] == pytest.approx(1e6 * 0.0029 / steps)  # that repeat's
    assert m["walk_10s_s"] == pytest.approx(12.0) and m["walk_10s_cpu_s"] == pytest.approx(11.0)
    assert m["walk_10s_control_us"] == pytest.approx(1250.0)


def test_realtime_factors_arithmetic_with_known_ticks():
    from types import SimpleNamespace

    from leg_pin.bench import best_of
    from leg_pin.sim.bench import WALK_DURATION_S, measure_realtime_factors

    walked = []

    def fake_walk(model):
        walked.append(model)
        return SimpleNamespace(loop_gap_max_m=2.5e-4)

    wall, cpu = TickClock([4.0]), TickClock([3.5])  # the fast walk only: the precise one is given
    m = measure_realtime_factors(
        lambda job, n: best_of(job, n, wall, cpu), simulate=fake_walk, precise_wall_s=20.0
    )
    assert walked == ["fast"] and wall.durations == []
    assert m["walk_realtime_factor_precise"] == pytest.approx(WALK_DURATION_S / 20.0)
    assert m["walk_realtime_factor_fast"] == pytest.approx(WALK_DURATION_S / 4.0)
    assert m["walk_fast_10s_cpu_s"] == pytest.approx(3.5)
    assert m["fast_model_loop_gap_max_m"] == 2.5e-4


def test_leg_maps_benchmark_times_the_four_legs_per_state():
    from leg_pin.bench import best_of
    from leg_pin.sim.bench import measure_leg_maps

    wall, cpu = TickClock([0.002, 0.001]), TickClock([0.002, 0.0009])
    m = measure_leg_maps(lambda job, n: best_of(job, n, wall, cpu), 2, states=4)
    assert m["leg_maps_us"] == pytest.approx(1e6 * 0.001 / 4)
    assert m["leg_maps_cpu_us"] == pytest.approx(1e6 * 0.0009 / 4)


@pytest.mark.parametrize(
    ("push", "duration", "period", "message"),
    [
        (
            (100.0, 0.1, 0.5),
            1.0,
            1.0,
            "needs a walk of >= 2.6 s to measure the recovery 2 s after it",
        ),
        ((100.0, 0.1, 0.5), 10.0, 5.0, "would begin in the start-up; it must end at >= 3 s"),
    ],
)
def test_a_walk_that_cannot_measure_its_push_recovery_is_refused(push, duration, period, message):
    from leg_pin.errors import LegPinValueError
    from leg_pin.motion.trot import TrotSpec
    from leg_pin.sim.walk import Push, WalkSpec

    with pytest.raises(LegPinValueError, match=message):
        WalkSpec(TrotSpec("straight", 0.3, 0.15, period, height_m=0.8), duration, Push(*push))
    WalkSpec(
        TrotSpec("straight", 0.3, 0.15, 1.0, height_m=0.8), 2.6, Push(*push)
    )  # exactly long enough


class _NoMujoco:
    """Stands in for MuJoCo and for the model builder: any use fails the test (nothing may be
    simulated)."""

    def __call__(self, *args, **kwargs):
        raise AssertionError("MuJoCo was used for a gait outside the workspace")

    def __getattr__(self, name):
        raise AssertionError(f"MuJoCo was used for a gait outside the workspace (mujoco.{name})")


@pytest.mark.parametrize(
    ("direction", "step_m"),
    [
        ("straight", 2.0),
        ("lateral", 0.5),
    ],  # the steps `leg-pin walk` refuses (tests/cli/test_walk.py)
)
def test_simulate_walk_refuses_a_gait_outside_the_workspace_before_mujoco(
    direction, step_m, monkeypatch
):
    import time

    from leg_pin.errors import WorkspaceError
    from leg_pin.motion.trot import TrotSpec
    from leg_pin.sim import walk as simulate

    params = load_quadruped_parameters()
    monkeypatch.setattr(simulate, "import_mujoco", _NoMujoco())
    monkeypatch.setattr(simulate, "mujoco_from_parameters", _NoMujoco())
    spec = simulate.WalkSpec(
        TrotSpec(direction, step_m, 0.15, 1.0, height_m=params.leg.nominal_height), 10.0
    )
    began = time.perf_counter()
    with pytest.raises(WorkspaceError, match="leaves the workspace") as info:
        simulate.simulate_walk(spec, params)  # from Python, no CLI in between
    assert time.perf_counter() - began < 1.0  # refused by the check, not after a 10 s walk
    err = info.value
    assert str(err).split(" leg: ", 1)[0] in LEG_NAMES  # names the leg ...
    assert (
        err.sample is not None and err.time_s is not None and err.foot_m.shape == (3,)
    )  # ... and where
    assert err.limit is not None and err.limit in str(err)


def test_check_gait_accepts_the_default_walk():
    from leg_pin.cli.walk import WALK_DEFAULTS
    from leg_pin.motion.trot import TrotSpec
    from leg_pin.sim.walk import WalkSpec, check_gait

    params = load_quadruped_parameters()
    d = WALK_DEFAULTS
    trot = TrotSpec(
        d["direction"], d["step"], d["lift"], d["period"], height_m=params.leg.nominal_height
    )
    assert check_gait(WalkSpec(trot, d["duration"]), params) is None


def test_estimator_benchmark_times_one_update_per_reading():
    from leg_pin.bench import best_of
    from leg_pin.sim.bench import measure_estimator

    wall, cpu = TickClock([0.0004, 0.0002]), TickClock([0.0004, 0.00018])
    m = measure_estimator(lambda job, n: best_of(job, n, wall, cpu), 2, states=4)
    assert m["estimator_update_us"] == pytest.approx(1e6 * 0.0002 / 4)
    assert m["estimator_update_cpu_us"] == pytest.approx(1e6 * 0.00018 / 4)
