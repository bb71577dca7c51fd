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
from leg_pin.model.quadruped_description import LEG_NAMES, load_quadruped_parameters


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

    from leg_pin.analysis.walk.bench import measure_walk_benchmark
    from leg_pin.bench import best_of

    walked = []

    def fake_walk():
        walked.append(True)
        return SimpleNamespace(control_s=1.5, control_steps=1200)

    wall = TickClock([0.004, 0.003, 0.005, 12.0])  # three repeats of 5 control steps, then the walk
    cpu = TickClock([0.0035, 0.0029, 0.0001, 11.0])
    m = measure_walk_benchmark(lambda job, n: best_of(job, n, wall, cpu), 3, simulate=fake_walk, states=5)
    assert wall.durations == [] and cpu.durations == [] and walked == [True]
    assert m["walk_control_step_us"] == pytest.approx(1e6 * 0.003 / 5)  # the fastest repeat, per step
    assert m["walk_control_step_cpu_us"] == pytest.approx(1e6 * 0.0029 / 5)  # CPU of that same repeat
    assert m["walk_10s_s"] == pytest.approx(12.0) and m["walk_10s_cpu_s"] == pytest.approx(11.0)
    assert m["walk_10s_control_us"] == pytest.approx(1250.0)


# ------------------------------------------------------------------------------ a figure the record cannot give
def _record(t: np.ndarray, spec, fell_at_s=None, height_m: float = 0.837, speed_m_s: float = 0.6):
    """A synthetic walk record at the instants ``t``: the trunk moving at ``speed_m_s``, legs alternating stance."""
    from leg_pin.analysis.walk.simulate import WalkResult

    n = t.size
    pos = np.zeros((n, 3))
    pos[:, 0], pos[:, 2] = speed_m_s * t, height_m
    stance = np.zeros((n, 4), dtype=bool)
    stance[:, [0, 3]] = ((t % 1.0) >= 0.5)[:, None]
    stance[:, [1, 2]] = ((t % 1.0) < 0.5)[:, None]
    zeros = np.zeros((n, 4, 3))
    return WalkResult(
        spec=spec,
        t=t,
        trunk_position_m=pos,
        trunk_rpy_rad=np.zeros((n, 3)),
        trunk_velocity_m_s=np.zeros((n, 3)),
        trunk_angular_velocity_rad_s=np.zeros((n, 3)),
        foot_position_m=zeros,
        foot_velocity_m_s=zeros,
        foot_angular_velocity_rad_s=zeros,
        contact_force_n=zeros,
        stance=stance,
        lengths_m=zeros + 0.28,
        rates_m_s=zeros,
        tau_n=zeros + 1000.0,
        qpos=np.zeros((n, 67)),
        saturated_fraction=None if fell_at_s is not None and fell_at_s < 2.0 else 0.0,
        qp_solves=n,
        qp_fallbacks=0,
        fell_at_s=fell_at_s,
        fall_reason="" if fell_at_s is None else "trunk height 0.4 m below 0.5 m",
        control_s=0.001,
        control_steps=n,
        wall_s=1.0,
        params=load_quadruped_parameters(),
    )


def _report(result):
    from leg_pin.analysis.walk.metrics import walk_metrics
    from leg_pin.analysis.walk.report import WalkReport, energy_index

    return WalkReport(result, walk_metrics(result), energy_index(result, 2400.0), 0.8, np.full((4, 3), 1e4))


def _spec(duration_s: float = 0.1, push=None):
    from leg_pin.analysis.walk.simulate import WalkSpec
    from leg_pin.motion.trot import TrotSpec

    return WalkSpec(TrotSpec("straight", 0.3, 0.15, 1.0, height_m=0.8), duration_s, push)


@pytest.mark.parametrize("samples", [0, 1, 304])  # nothing at all, the first instant only, up to 1.515 s
def test_a_fall_in_the_start_up_is_reported_not_measured_never_nan(samples):
    from leg_pin.analysis.walk.report import report_summary, report_text
    from leg_pin.cli._finite import require_finite

    report = _report(_record(np.arange(samples) / 200.0, _spec(), fell_at_s=samples / 200.0))
    m = report.metrics
    assert m.duration_s == 0.0 and m.fell and not m.met
    for figure in ("mean_speed_m_s", "max_roll_deg", "max_pitch_deg", "height_error_m", "max_slip_m"):
        assert getattr(m, figure) is None, figure
    assert m.peak_tau_n is None and m.saturated_fraction is None and m.speed_error is None and report.eta is None
    assert m.checks() == {"no fall": False, **dict.fromkeys(("speed", "attitude", "height", "slip", "forces"))}
    assert m.missed == ["no fall"] and m.not_measured == ["speed", "attitude", "height", "slip", "forces"]
    summary = report_summary(report)
    require_finite(summary, "walk summary")  # no value is NaN: the guard needs no exception for the walk
    assert summary["fell_during_start_up"] is True and summary["peak_tau_n"] is None and summary["eta"] is None
    assert json.loads(json.dumps(summary, allow_nan=False))["mean_speed_m_s"] is None
    text = report_text(report)
    assert "nan" not in text.lower() and "MISSED" not in text
    assert f"FELL at t = {samples / 200:.3f} s, during the start-up" in text
    assert "  mean speed: not measured" in text and "  cylinder forces: not measured" in text
    assert text.endswith("targets: missed: no fall; not measured: speed, attitude, height, slip, forces")


def test_a_walk_too_short_for_a_figure_leaves_only_that_figure_not_measured():
    from leg_pin.analysis.walk.report import report_text

    # 3 ms measured: one sample after the start-up, no speed and no stance begun in it; no fall
    m = _report(_record(np.arange(401) / 200.0, _spec(0.003))).metrics
    assert m.mean_speed_m_s is None and m.max_slip_m is None and m.max_roll_deg == 0.0
    assert m.checks()["speed"] is None and m.checks()["height"] is True and not m.met
    # 1 s measured: every figure
    report = _report(_record(np.arange(601) / 200.0, _spec(1.0)))
    assert report.metrics.mean_speed_m_s == pytest.approx(0.6) and report.metrics.max_slip_m == 0.0
    assert report.metrics.met and report_text(report).endswith("targets: all met")


def test_the_push_recovery_is_not_measured_when_the_walk_falls_before_its_period_ends():
    from leg_pin.analysis.walk.report import report_text
    from leg_pin.analysis.walk.simulate import Push

    spec = _spec(3.0, Push(100.0, 0.1, 0.5))  # recovery: the speed over t = 3.6 .. 4.6 s
    fell = _report(_record(np.arange(801) / 200.0, spec, fell_at_s=4.0))
    assert fell.metrics.recovered_speed_m_s is None and fell.metrics.checks()["push recovery"] is None
    assert "push: not measured (target <= 5 % off)" in report_text(fell)
    walked = _report(_record(np.arange(1001) / 200.0, spec)).metrics
    assert walked.recovered_speed_m_s == pytest.approx(0.6) and walked.checks()["push recovery"] is True


@pytest.mark.parametrize(
    ("push", "duration", "period", "message"),
    [
        ((100.0, 0.1, 0.5), 1.0, 1.0, "needs a walk of >= 2.6 s to measure the recovery 2 s after it"),
        ((100.0, 0.1, 0.5), 10.0, 5.0, "would begin in the start-up; it must end at >= 3 s"),
    ],
)
def test_a_walk_that_cannot_measure_its_push_recovery_is_refused(push, duration, period, message):
    from leg_pin.analysis.walk.simulate import Push, WalkSpec
    from leg_pin.errors import LegPinValueError
    from leg_pin.motion.trot import TrotSpec

    with pytest.raises(LegPinValueError, match=message):
        WalkSpec(TrotSpec("straight", 0.3, 0.15, period, height_m=0.8), duration, Push(*push))
    WalkSpec(TrotSpec("straight", 0.3, 0.15, 1.0, height_m=0.8), 2.6, Push(*push))  # exactly long enough


def test_no_stance_no_slip():
    stance = np.zeros((10, 1), dtype=bool)
    t = np.arange(10) / 200.0
    assert stance_slip_m(t, np.zeros((10, 1, 3)), stance, 0.0) is None
    assert contact_slip_m(t[:0], np.zeros((0, 1, 3)), np.zeros((0, 1, 3)), stance[:0], 0.0) is None


class _NoMujoco:
    """Stands in for MuJoCo and for the model builder: any use fails the test (nothing may be simulated)."""

    def __call__(self, *args, **kwargs):
        raise AssertionError("MuJoCo was used for a gait outside the workspace")

    def __getattr__(self, name):
        raise AssertionError(f"MuJoCo was used for a gait outside the workspace (mujoco.{name})")


@pytest.mark.parametrize(
    ("direction", "step_m"),
    [("straight", 2.0), ("lateral", 0.5)],  # the steps `leg-pin walk` refuses (tests/cli/test_walk.py)
)
def test_simulate_walk_refuses_a_gait_outside_the_workspace_before_mujoco(direction, step_m, monkeypatch):
    import time

    from leg_pin.analysis.walk import simulate
    from leg_pin.errors import WorkspaceError
    from leg_pin.motion.trot import TrotSpec

    params = load_quadruped_parameters()
    monkeypatch.setattr(simulate, "import_mujoco", _NoMujoco())
    monkeypatch.setattr(simulate, "mujoco_from_parameters", _NoMujoco())
    spec = simulate.WalkSpec(TrotSpec(direction, step_m, 0.15, 1.0, height_m=params.leg.nominal_height), 10.0)
    began = time.perf_counter()
    with pytest.raises(WorkspaceError, match="leaves the workspace") as info:
        simulate.simulate_walk(spec, params)  # from Python, no CLI in between
    assert time.perf_counter() - began < 1.0  # refused by the check, not after a 10 s walk
    err = info.value
    assert str(err).split(" leg: ", 1)[0] in LEG_NAMES  # names the leg ...
    assert err.sample is not None and err.time_s is not None and err.foot_m.shape == (3,)  # ... and where
    assert err.limit is not None and err.limit in str(err)


def test_check_gait_accepts_the_default_walk():
    from leg_pin.analysis.walk.simulate import WalkSpec, check_gait
    from leg_pin.cli.walk import WALK_DEFAULTS
    from leg_pin.motion.trot import TrotSpec

    params = load_quadruped_parameters()
    d = WALK_DEFAULTS
    trot = TrotSpec(d["direction"], d["step"], d["lift"], d["period"], height_m=params.leg.nominal_height)
    assert check_gait(WalkSpec(trot, d["duration"]), params) is None
