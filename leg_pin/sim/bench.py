"""Benchmarks of the walk: one control step of the trot controller, and 10 s of walking simulated.

* ``walk_control_step_us``: one :meth:`~leg_pin.control.controller.TrotController.step` (schedule,
  leg maps, QP, swing legs) on the planned trot's states
  (:func:`leg_pin.quadruped.trot.trot_motion`: two legs in stance, two swinging, at STEP_STATES
  instants over one period, lengths from the inverse kinematics), best of the repeats, divided by
  the number of steps; target <= 1000 us (1 kHz).
* ``walk_10s_s``: wall time of :func:`~leg_pin.sim.walk.simulate_walk` of the straight
  trot at step 0.3 m, 10 s measured (plus the start-up); target <= 60 s. ``walk_10s_control_us`` is
  the mean control step inside that run.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

#: Planned-trot instants timed per repeat of the control step.
STEP_STATES = 200
#: The benchmarked walk: straight, step 0.3 m [m], lift 0.15 m [m], period 1 s [s]; 10 s measured
#: [s].
WALK_TROT = ("straight", 0.3, 0.15, 1.0)
WALK_DURATION_S = 10.0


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


def measure_walk_benchmark(
    time_it: Callable[[Callable[[], object], int], Any],
    repeats: int,
    simulate: Callable[[], Any] | None = None,
    states: int = STEP_STATES,
) -> dict[str, float]:
    """The walk's figures: control step [us] (best of ``repeats``), and one 10 s walk [s].

    Args:
        time_it: (job, repeats) -> the fastest repeat, with ``wall_s`` and ``cpu_s`` [s]
            (:func:`leg_pin.bench.best_of` with its clocks).
        repeats: Repeats of the control-step timing (the best is kept).
        simulate: () -> a WalkResult, the timed walk (default: the 10 s walk of :data:`WALK_TROT`).
        states: Control steps per repeat.
    """
    controller, measurements = trot_measurements(states)

    def steps() -> None:
        for m in measurements:
            controller.step(m)

    step = time_it(steps, repeats)
    if simulate is None:
        from ..motion.trot import TrotSpec
        from .walk import WalkSpec, simulate_walk

        spec = WalkSpec(TrotSpec(*WALK_TROT), WALK_DURATION_S)

        def simulate() -> Any:
            return simulate_walk(spec)

    result: list[Any] = []
    walk = time_it(lambda: result.append(simulate()), 1)
    r = result[0]
    return {
        "walk_control_step_us": 1e6 * step.wall_s / states,
        "walk_control_step_cpu_us": 1e6 * step.cpu_s / states,
        "walk_10s_s": walk.wall_s,
        "walk_10s_cpu_s": walk.cpu_s,
        "walk_10s_control_us": 1e6 * r.control_s / max(r.control_steps, 1),
    }
