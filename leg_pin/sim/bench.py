"""Benchmarks of the walk: one control step of the trot controller, and 10 s of walking simulated.

* ``walk_control_step_us``: one :meth:`~leg_pin.control.controller.TrotController.step` (schedule,
  leg maps, QP, swing legs) on the inputs it had in a closed-loop walk (:func:`record_control`:
  the straight trot of :data:`WALK_TROT` on the fast model, the controller on its state
  estimator), replayed in order: each repeat a fresh controller replays the start-up untimed,
  then the :data:`TIMED_S` of trot after it are timed; best of the repeats, divided by the number
  of steps; target <= 250 us (a quarter of the 1 kHz period). The controller is a deterministic
  function of its inputs, so the replay solves the walk's own QPs (the tests check it gives the
  walk's forces bit for bit).
* ``walk_10s_s``: wall time of :func:`~leg_pin.sim.walk.simulate_walk` of the straight
  trot at step 0.3 m, 10 s measured (plus the start-up); target <= 60 s. ``walk_10s_control_us`` is
  the mean control step inside that run.
* ``walk_hydraulic_10s_s``: the same walk under hydraulic actuation, run right after it, and
  ``walk_hydraulic_over_ideal``, the ratio of the two wall times (target <= 1.5).
* ``leg_maps_us``: the four legs' maps of one control step
  (:class:`~leg_pin.control.leg_maps.LegMaps`: the forward kinematics of the measured lengths and
  the affine inverse dynamics along the targets), on the same states, best of the repeats; its share
  of ``walk_control_step_us``.
* ``walk_realtime_factor_precise`` / ``walk_realtime_factor_fast``: the 10 s measured over the wall
  time of the whole walk on the precise / the fast MuJoCo model (``WalkSpec.model``), so the 2 s
  start-up's wall time counts against the 10 s (the factor of the simulated 12 s is 1.2 times it);
  targets >= 0.5 and >= 2. ``fast_model_loop_gap_max_m``: the fast walk's largest loop gap, every
  recorded sample (target <= 0.5 mm).
* ``estimator_update_us``: one update of the state estimator
  (:class:`~leg_pin.control.estimation.StateEstimator`, the Kalman filter fusing the IMU with the
  legs' kinematics) on the same states' readings, best of the repeats; target <= 100 us (what the
  estimator adds to a control step).
* ``hydraulic_update_us``: what the hydraulic drive adds to one MuJoCo step for the twelve
  cylinders (:meth:`~leg_pin.hydraulics.HydraulicActuators.step` and
  :meth:`~leg_pin.hydraulics.HydraulicActuators.force_n`), best of the repeats over
  :data:`UPDATE_STEPS` steps of a moving, loaded state; target <= 20 us.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, cast

import numpy as np

#: Planned-trot instants per repeat of the leg-map and estimator timings.
STEP_STATES = 200
#: Trot timed per repeat of the control step, after the walk's start-up [s] (1000 steps at 1 kHz).
TIMED_S = 1.0
#: The benchmarked walk: straight, step 0.3 m [m], lift 0.15 m [m], period 1 s [s]; 10 s measured
#: [s].
WALK_TROT = ("straight", 0.3, 0.15, 1.0)
WALK_DURATION_S = 10.0
#: Actuator steps per repeat of ``hydraulic_update_us``.
UPDATE_STEPS = 2000


def measure_hydraulic_update(
    time_it: Callable[[Callable[[], object], int], Any], repeats: int, steps: int = UPDATE_STEPS
) -> dict[str, float]:
    """``hydraulic_update_us``: one actuator step plus the force, twelve cylinders [us].

    The cylinders hold stance-like forces (2-8 kN) while their lengths move as in a trot
    (amplitude 2 cm, 1 Hz), at the walk's MuJoCo step; their force loops run at the control
    rate (every 20th step, amortised in the figure), as in the walk.

    Args:
        time_it: (job, repeats) -> the fastest repeat, with ``wall_s`` and ``cpu_s`` [s].
        repeats: Repeats (the best is kept).
        steps: Actuator steps per repeat.
    """
    from ..hydraulics import ForceLoop, HydraulicActuators
    from ..model.params import default_parameters

    leg = default_parameters()
    hyd, lim = leg.hydraulics, leg.limits
    act = HydraulicActuators(hyd.cylinder, hyd.valve, lim.stroke_min, lim.stroke_max, 12)
    dt = 5e-5
    t = np.arange(steps + 1) * dt
    phase = np.linspace(0.0, 2.0 * np.pi, 12, endpoint=False)
    mid = 0.5 * (lim.stroke_min + lim.stroke_max)
    lengths = mid + 0.02 * np.sin(2.0 * np.pi * t[:, None] + phase)
    rates = 0.04 * np.pi * np.cos(2.0 * np.pi * t[:, None] + phase)
    forces = np.linspace(2000.0, 8000.0, 12)
    start = act.rest_state(forces)

    def run() -> None:
        state, command, loop = start.copy(), start.spool.copy(), ForceLoop(act)
        for k in range(steps):
            if k % 20 == 0:
                command = loop.command(forces, state, lengths[k], rates[k], 20 * dt)
            act.force_n(state, rates[k])
            act.step(state, command, lengths[k], lengths[k + 1], dt)

    timing = time_it(run, repeats)
    return {
        "hydraulic_update_us": 1e6 * timing.wall_s / steps,
        "hydraulic_update_cpu_us": 1e6 * timing.cpu_s / steps,
    }


def trot_measurements(states: int = STEP_STATES) -> tuple[Any, list[Any]]:
    """A controller and the measurements of the planned trot at ``states`` instants of one period.

    Args:
        states: Instants, spread over the second period of the trot (after the controller's start).

    Returns:
        (controller, measurements).
    """
    from ..control.controller import Measurement, TrotController
    from ..model.kinematics import inverse_kinematics
    from ..model.mjcf import quadruped_stance_height_m
    from ..model.quadruped_description import (
        LEG_NAMES,
        MIRROR_Y,
        is_mirrored,
        load_quadruped_parameters,
    )
    from ..motion.trot import TrotSpec
    from ..quadruped.trot import trot_motion

    params = load_quadruped_parameters()
    trot = TrotSpec(*WALK_TROT)
    controller = TrotController(params, trot, start_s=0.0, ramp_s=1e-3)
    t = np.linspace(1.0, 2.0, states, endpoint=False)
    motion = trot_motion(trot, t, params, trunk="moving")
    lengths = np.stack(
        [
            inverse_kinematics(
                motion.feet[leg].p @ (MIRROR_Y if is_mirrored(leg) else np.eye(3)), params.leg
            ).lengths
            for leg in LEG_NAMES
        ],
        axis=1,
    )
    rates = np.gradient(lengths, t, axis=0)
    stance = motion.stance()
    height = quadruped_stance_height_m(params) - params.leg.nominal_height
    out = [
        Measurement(
            float(t[i]),
            motion.trunk_position_m[i] + [0.0, 0.0, height],
            np.eye(3),
            motion.trunk_velocity_m_s[i],
            np.zeros(3),
            lengths[i],
            rates[i],
            stance[i],
        )
        for i in range(states)
    ]
    return controller, out


def measure_leg_maps(
    time_it: Callable[[Callable[[], object], int], Any], repeats: int, states: int = STEP_STATES
) -> dict[str, float]:
    """``leg_maps_us``: the four legs' maps of one control step [us], best of ``repeats``.

    Each state: :meth:`~leg_pin.control.leg_maps.LegMaps.feet` of the measured lengths, then
    :meth:`~leg_pin.control.leg_maps.LegMaps.evaluate` at the measured feet (stance legs at rest,
    swing legs with a foot acceleration of 1 m/s^2).

    Args:
        time_it: (job, repeats) -> the fastest repeat, with ``wall_s`` and ``cpu_s`` [s].
        repeats: Repeats (the best is kept).
        states: States per repeat (the planned trot's, :func:`trot_measurements`).
    """
    controller, measurements = trot_measurements(states)
    maps, jacobian = controller.maps, controller.maps.evaluate(*_rest_feet(controller)).jacobian
    acceleration = np.ones((4, 3))

    def run() -> None:
        for m in measurements:
            legs = maps.feet(m.lengths_m, m.rates_m_s, jacobian)
            maps.evaluate(legs.foot_m, legs.foot_velocity_m_s, acceleration)

    timing = time_it(run, repeats)
    return {
        "leg_maps_us": 1e6 * timing.wall_s / states,
        "leg_maps_cpu_us": 1e6 * timing.cpu_s / states,
    }


def measure_estimator(
    time_it: Callable[[Callable[[], object], int], Any], repeats: int, states: int = STEP_STATES
) -> dict[str, float]:
    """``estimator_update_us``: one state-estimator update [us], best of ``repeats``.

    :meth:`~leg_pin.control.estimation.StateEstimator.update` on the planned trot's readings (the
    states of :func:`trot_measurements`: their lengths, rates, contacts, orientation and gyro, the
    accelerometer at rest), in order, each repeat from the same start.

    Args:
        time_it: (job, repeats) -> the fastest repeat, with ``wall_s`` and ``cpu_s`` [s].
        repeats: Repeats (the best is kept).
        states: Readings per repeat.
    """
    from ..control.estimation import SensorReading, StateEstimator

    controller, measurements = trot_measurements(states)
    params, dt = controller.params, 1e-3
    estimator = StateEstimator(params, dt)
    specific_force = np.array([0.0, 0.0, params.leg.gravity])
    readings = [
        SensorReading(
            t_s=i * dt,
            rotation=m.trunk_rotation,
            gyro_rad_s=m.trunk_angular_velocity_rad_s,
            accel_m_s2=specific_force,
            lengths_m=m.lengths_m,
            rates_m_s=m.rates_m_s,
            touch=m.contact,
        )
        for i, m in enumerate(measurements)
    ]

    def run() -> None:
        estimator.reset(np.zeros(3))
        for reading in readings:
            estimator.update(reading)

    timing = time_it(run, repeats)
    return {
        "estimator_update_us": 1e6 * timing.wall_s / states,
        "estimator_update_cpu_us": 1e6 * timing.cpu_s / states,
    }


@dataclass(frozen=True)
class ControlRecording:
    """What a controller read in a walk, step by step, and what it answered.

    Attributes:
        spec: The walk (:class:`~.walk.WalkSpec`); its default controller
            (:func:`~.walk.default_controller`) is the one recorded.
        measurements: Every control step's input, in order.
        tau_n: Every step's cylinder forces, (4, 3) each [N].
        timed_from: Index of the first step after the start-up.
    """

    spec: Any
    measurements: tuple[Any, ...]
    tau_n: tuple[np.ndarray, ...]
    timed_from: int

    def controller(self, steps: int | None = None) -> Any:
        """A fresh default controller of the walk after replaying its first ``steps`` inputs.

        Args:
            steps: Inputs replayed (None: the start-up's, :attr:`timed_from`).
        """
        from ..model.quadruped_description import load_quadruped_parameters
        from .walk import default_controller

        ctl = default_controller(self.spec, load_quadruped_parameters())
        for m in self.measurements[: self.timed_from if steps is None else steps]:
            ctl.step(m)
        return ctl


class _Recorder:
    """A controller that keeps its inputs and forces (any other attribute: the wrapped one's)."""

    _OWN = ("_controller", "measurements", "tau_n")

    def __init__(self, controller: Any) -> None:
        object.__setattr__(self, "_controller", controller)
        object.__setattr__(self, "measurements", [])
        object.__setattr__(self, "tau_n", [])

    def step(self, m: Any) -> Any:
        """The wrapped controller's step, recorded (the input's arrays copied)."""
        fields = {f.name: getattr(m, f.name) for f in dataclasses.fields(m)}
        copied = {k: v.copy() if isinstance(v, np.ndarray) else v for k, v in fields.items()}
        self.measurements.append(type(m)(**copied))
        out = self._controller.step(m)
        self.tau_n.append(out.tau_n.copy())
        return out

    def __getattr__(self, name: str) -> Any:
        return getattr(self._controller, name)

    def __setattr__(self, name: str, value: Any) -> None:
        if name in self._OWN:
            object.__setattr__(self, name, value)
        else:  # the controller's, as if no recorder were there
            setattr(self._controller, name, value)


def record_control(duration_s: float = TIMED_S, model: str = "fast") -> ControlRecording:
    """Walk :data:`WALK_TROT` for ``duration_s`` after the start-up and record the controller.

    Args:
        duration_s: Measured walk after the start-up [s].
        model: The MuJoCo quadruped walked on (``WalkSpec.model``).

    Returns:
        The :class:`ControlRecording`.

    Raises:
        LegPinError: The walk fell (a benchmark of a failed walk would time something else).
    """
    from ..errors import LegPinError
    from ..model.quadruped_description import load_quadruped_parameters
    from ..motion.trot import TrotSpec
    from .walk import START_S, WalkSpec, default_controller, simulate_walk

    spec = WalkSpec(TrotSpec(*WALK_TROT), duration_s, model=model)
    params = load_quadruped_parameters()
    recorder = _Recorder(default_controller(spec, params))
    result = simulate_walk(spec, params, cast(Any, recorder))
    if result.fell_at_s is not None:
        raise LegPinError(f"the benchmark's walk fell at t = {result.fell_at_s:.3f} s")
    times = [m.t_s for m in recorder.measurements]
    first = next(i for i, t in enumerate(times) if t >= START_S - 1e-9)
    return ControlRecording(spec, tuple(recorder.measurements), tuple(recorder.tau_n), first)


def measure_control_step(
    time_it: Callable[[Callable[[], object], int], Any],
    repeats: int,
    recording: ControlRecording | None = None,
) -> dict[str, float]:
    """``walk_control_step_us``: one control step on a walk's recorded inputs [us].

    Args:
        time_it: (job, repeats) -> the fastest repeat, with ``wall_s`` and ``cpu_s`` [s].
        repeats: Repeats (the best is kept); each replays the trot on a fresh controller brought
            through the start-up beforehand, untimed.
        recording: The walk's inputs (default: :func:`record_control`).
    """
    from ..errors import LegPinError

    recording = recording or record_control()
    ready = [recording.controller() for _ in range(repeats)]
    timed = recording.measurements[recording.timed_from :]

    def steps() -> None:
        if not ready:
            raise LegPinError(
                f"the control-step job was called more than its {repeats} repeats (each needs "
                "a controller brought through the start-up beforehand)"
            )
        controller = ready.pop()
        for m in timed:
            controller.step(m)

    step = time_it(steps, repeats)
    return {
        "walk_control_step_us": 1e6 * step.wall_s / len(timed),
        "walk_control_step_cpu_us": 1e6 * step.cpu_s / len(timed),
    }


def _rest_feet(controller: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The four feet at the nominal stance, at rest: (p, v, a) in the hip frames."""
    stance = np.tile([0.0, 0.0, -controller.params.leg.nominal_height], (4, 1))
    return stance, 0.0 * stance, 0.0 * stance


def measure_realtime_factors(
    time_it: Callable[[Callable[[], object], int], Any],
    simulate: Callable[[str], Any] | None = None,
    precise_wall_s: float | None = None,
) -> dict[str, float]:
    """The walk's real-time factors on the precise and the fast model, and the fast loop gap.

    Args:
        time_it: (job, repeats) -> the fastest repeat, with ``wall_s`` and ``cpu_s`` [s].
        simulate: model name -> a WalkResult, the timed walk (default: the 10 s walk of
            :data:`WALK_TROT` on that model).
        precise_wall_s: Wall time of the precise walk if already measured [s] (not run again).
    """
    if simulate is None:
        from ..motion.trot import TrotSpec
        from .walk import WalkSpec, simulate_walk

        def simulate(model: str) -> Any:
            return simulate_walk(WalkSpec(TrotSpec(*WALK_TROT), WALK_DURATION_S, model=model))

    if precise_wall_s is None:
        precise_wall_s = time_it(lambda: simulate("precise"), 1).wall_s
    result: list[Any] = []
    fast = time_it(lambda: result.append(simulate("fast")), 1)
    return {
        "walk_realtime_factor_precise": WALK_DURATION_S / precise_wall_s,
        "walk_realtime_factor_fast": WALK_DURATION_S / fast.wall_s,
        "walk_fast_10s_s": fast.wall_s,
        "walk_fast_10s_cpu_s": fast.cpu_s,
        "fast_model_loop_gap_max_m": _loop_gap(result[0]),
    }


def _loop_gap(result: Any) -> float:
    """A walk's largest loop gap over its recorded samples [m] (NaN: none recorded)."""
    gap = result.loop_gap_max_m
    return float("nan") if gap is None else gap


def measure_walk_benchmark(
    time_it: Callable[[Callable[[], object], int], Any],
    repeats: int,
    simulate: Callable[[], Any] | None = None,
    recording: ControlRecording | None = None,
    simulate_hydraulic: Callable[[], Any] | None = None,
) -> dict[str, float]:
    """The walk's figures: control step [us] (best of ``repeats``), and one 10 s walk [s].

    Args:
        time_it: (job, repeats) -> the fastest repeat, with ``wall_s`` and ``cpu_s`` [s]
            (:func:`leg_pin.bench.best_of` with its clocks).
        repeats: Repeats of the control-step timing (the best is kept).
        simulate: () -> a WalkResult, the timed walk (default: the 10 s walk of :data:`WALK_TROT`).
        recording: The control step's recorded inputs (default: :func:`record_control`).
        simulate_hydraulic: () -> the same walk under hydraulic actuation, timed right after it
            (None: not measured).
    """
    out = measure_control_step(time_it, repeats, recording)
    if simulate is None:
        from ..motion.trot import TrotSpec
        from .walk import WalkSpec, simulate_walk

        spec = WalkSpec(TrotSpec(*WALK_TROT), WALK_DURATION_S)

        def simulate() -> Any:
            return simulate_walk(spec)

    result: list[Any] = []
    walk = time_it(lambda: result.append(simulate()), 1)
    r = result[0]
    out.update(
        {
            "walk_10s_s": walk.wall_s,
            "walk_10s_cpu_s": walk.cpu_s,
            "walk_10s_control_us": 1e6 * r.control_s / max(r.control_steps, 1),
        }
    )
    if simulate_hydraulic is not None:
        hydraulic = time_it(simulate_hydraulic, 1)
        out["walk_hydraulic_10s_s"] = hydraulic.wall_s
        out["walk_hydraulic_over_ideal"] = hydraulic.wall_s / walk.wall_s
    return out
