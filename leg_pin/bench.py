"""Benchmarks measured side by side in one run (never asserted by tests).

* the hand-derived Lagrangian inverse dynamics (the registry's ``"hand"`` model), vectorised over
  the samples of a gait;
* Pinocchio's constrained inverse dynamics (the registry's ``"pinocchio"`` model,
  :class:`~leg_pin.dynamics.pinocchio.LegDynamics` behind it) on the same samples;
* one bare ``pin.rnea`` call on the same model, the unit the constrained pipeline is priced in;
* optionally the main job, the installed ``crosscheck`` command, end to end in a fresh interpreter
  (imports included, Python's bytecode cache on: :func:`job_environment`), writing into a
  temporary folder;
* optionally the design optimisation (:func:`leg_pin.design.bench.measure_design_benchmark`):
  evaluations per second on one worker, the scaling over two workers (wall clock and CPU time), the
  cost of two budgets (``design_*`` keys; ``design_error`` says why if it could not run);
* optionally the walk (:mod:`leg_pin.sim.bench`): one control step of the trot controller
  (``walk_control_step_us``, target <= 0.25 ms; ``leg_maps_us``, its legs' maps), 10 s of walking
  simulated in MuJoCo (``walk_10s_s``) and the real-time factors of the precise and the fast model
  (``walk_realtime_factor_*``, ``fast_model_loop_gap_max_m``); ``walk_error`` says why if it could
  not run;
* optionally the MuJoCo virtual prototype's simulation of the validation gait
  (``simulate_validation_s``), when a ``"mujoco"`` model is registered in
  :mod:`leg_pin.dynamics.registry`; otherwise ``simulate_validation_error`` says why it was not
  measured.

Each timing is the best of several repeats of the wall clock (``time.perf_counter``); the CPU time
(``time.process_time``) of the same best run is reported beside it, since a loaded machine inflates
wall time. Both clocks are arguments of :func:`run`, so the arithmetic of the reported figures can
be checked against a clock with known ticks.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import cast

import pinocchio as pin

from .dynamics.pinocchio import PinocchioModel
from .dynamics.registry import available_models, get_model
from .errors import LegPinError
from .model.params import LegParameters
from .motion.gait import FootTrajectory, GaitSpec, gait_trajectory

#: A clock: seconds as a float, only differences matter.
Clock = Callable[[], float]

#: Longest the crosscheck job may run before it is reported as failed [s].
CROSSCHECK_TIMEOUT_S = 600.0
#: Registry name of the model timed by ``simulate_validation_s``.
SIMULATION_MODEL = "mujoco"

#: The design benchmark: () -> flat dict of ``design_*`` figures.
DesignMeasure = Callable[[], dict[str, float]]
#: The walk benchmark: (repeats, clock, cpu_clock) -> flat dict of ``walk_*`` figures.
WalkMeasure = Callable[[int, "Clock", "Clock"], dict[str, float]]


@dataclass(frozen=True)
class Timing:
    """The fastest of several repeats of one job.

    Attributes:
        wall_s: Wall-clock time of the fastest repeat [s].
        cpu_s: CPU time of that same repeat [s].
    """

    wall_s: float
    cpu_s: float


def best_of(fn: Callable[[], object], repeats: int, clock: Clock, cpu_clock: Clock) -> Timing:
    """Time ``fn`` ``repeats`` times and keep the fastest repeat by wall clock.

    Args:
        fn: The job (its result is ignored).
        repeats: Number of repeats (>= 1).
        clock: Wall clock [s].
        cpu_clock: CPU clock [s].

    Returns:
        The wall and CPU time of the fastest repeat.
    """
    best = Timing(float("inf"), float("inf"))
    for _ in range(repeats):
        w0, c0 = clock(), cpu_clock()
        fn()
        w, c = clock() - w0, cpu_clock() - c0
        if w < best.wall_s:
            best = Timing(w, c)
    return best


def crosscheck_command(out_dir: str) -> list[str]:
    """The installed main job, as a fresh interpreter runs it: ``python -m leg_pin crosscheck``.

    Args:
        out_dir: Folder the job writes its figure and CSVs into.

    Returns:
        The argument vector.
    """
    return [sys.executable, "-m", "leg_pin", "crosscheck", "--out", out_dir]


class _JobFailed(Exception):
    """The crosscheck job could not run or exited with an error."""


def job_environment() -> dict[str, str]:
    """The crosscheck job's environment: this one's, Python's bytecode cache on.

    Python writes and reads compiled modules (``__pycache__``) unless PYTHONDONTWRITEBYTECODE is
    set; a machine that sets it compiles every module from source at each run (some 0.15 s of
    the main job measured on the development machine), which no installed copy does. The job is
    timed as an installed Python runs it; the best of the repeats is kept, so the first repeat
    may write the cache.
    """
    return {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def _run_job(argv: list[str]) -> None:
    try:
        done = subprocess.run(
            argv,
            capture_output=True,
            text=True,
            timeout=CROSSCHECK_TIMEOUT_S,
            env=job_environment(),
        )
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise _JobFailed(f"{argv[0]}: {exc}") from exc
    if done.returncode != 0:
        lines = (done.stderr.strip() or done.stdout.strip() or "no output").splitlines()
        raise _JobFailed(f"exit code {done.returncode}: {lines[-1]}")


def figures(samples: int, hand: Timing, pinocchio: Timing, rnea: Timing) -> dict[str, float]:
    """The reported figures of the three model timings.

    Args:
        samples: Gait samples per call.
        hand: Best time of one vectorised hand-model call on all samples.
        pinocchio: Best time of one constrained inverse-dynamics call on all samples.
        rnea: Best time of ``samples`` bare ``pin.rnea`` calls.

    Returns:
        Seconds (``*_s``), microseconds per sample (``*_us``), samples per second and ratios.
    """
    return {
        "samples": float(samples),
        "hand_s": hand.wall_s,
        "hand_cpu_s": hand.cpu_s,
        "hand_samples_per_s": samples / hand.wall_s,
        "pinocchio_s": pinocchio.wall_s,
        "pinocchio_cpu_s": pinocchio.cpu_s,
        "pinocchio_samples_per_s": samples / pinocchio.wall_s,
        "pinocchio_us_per_sample": 1e6 * pinocchio.wall_s / samples,
        "rnea_us": 1e6 * rnea.wall_s / samples,
        "rnea_cpu_us": 1e6 * rnea.cpu_s / samples,
        "pinocchio_over_rnea": pinocchio.wall_s / rnea.wall_s,
        "pinocchio_over_rnea_cpu": pinocchio.cpu_s / rnea.cpu_s if rnea.cpu_s > 0 else float("nan"),
        "hand_over_pinocchio_speedup": pinocchio.wall_s / hand.wall_s,
    }


def default_design_measure(repeats: int, params: LegParameters | None = None) -> DesignMeasure:
    """The design benchmark of :func:`run`: the packaged design problem, its default sizes.

    Args:
        repeats: Repeats per timing (the best is kept).
        params: Base leg of the design problem (default: the packaged leg).

    Returns:
        A call of :func:`leg_pin.design.bench.measure_design_benchmark`.
    """

    def measure() -> dict[str, float]:
        from .design.bench import measure_design_benchmark
        from .design.problem import load_problem

        return measure_design_benchmark(repeats=repeats, problem=load_problem(base=params))

    return measure


def default_walk_measure(repeats: int, clock: Clock, cpu_clock: Clock) -> dict[str, float]:
    """The walk benchmark of :func:`run`: :func:`leg_pin.sim.bench.measure_walk_benchmark`.

    Args:
        repeats: Repeats of the control-step timing (the best is kept).
        clock: Wall clock [s].
        cpu_clock: CPU clock [s].
    """
    from .motion.trot import TrotSpec
    from .sim.bench import (
        WALK_DURATION_S,
        WALK_TROT,
        measure_estimator,
        measure_hydraulic_update,
        measure_leg_maps,
        measure_realtime_factors,
        measure_walk_benchmark,
    )
    from .sim.walk import WalkSpec, simulate_walk

    def time_it(job: Callable[[], object], n: int) -> Timing:
        return best_of(job, n, clock, cpu_clock)

    hydraulic = WalkSpec(TrotSpec(*WALK_TROT), WALK_DURATION_S, actuation="hydraulic")
    out = measure_walk_benchmark(
        time_it, repeats, simulate_hydraulic=lambda: simulate_walk(hydraulic)
    )
    out.update(measure_leg_maps(time_it, repeats))
    out.update(measure_estimator(time_it, repeats))
    out.update(measure_realtime_factors(time_it, precise_wall_s=out["walk_10s_s"]))
    out.update(measure_hydraulic_update(time_it, repeats))
    return out


def simulate_validation(
    traj: FootTrajectory, repeats: int, params: LegParameters | None, clock: Clock, cpu_clock: Clock
) -> dict[str, float | str]:
    """Time the MuJoCo virtual prototype's simulation of the validation gait, if it is registered.

    Args:
        traj: The validation gait (its instants ``t`` drive the simulation).
        repeats: Repeats (the best is kept).
        params: Leg parameters (default: the packaged leg).
        clock: Wall clock [s].
        cpu_clock: CPU clock [s].

    Returns:
        ``simulate_validation_s`` and ``simulate_validation_cpu_s`` [s] (best wall-clock run), or
        ``simulate_validation_error`` saying why it was not measured.
    """
    if SIMULATION_MODEL not in available_models():
        return {
            "simulate_validation_error": f"no {SIMULATION_MODEL!r} dynamics model is registered "
            f"(available: {', '.join(available_models())})"
        }
    try:
        model = get_model(SIMULATION_MODEL, params)
        timing = best_of(
            lambda: model.inverse_dynamics(traj.p, traj.v, traj.a, traj.f_ground, t=traj.t),
            repeats,
            clock,
            cpu_clock,
        )
    except (LegPinError, ImportError, OSError) as exc:
        return {
            "simulate_validation_error": (
                f"the {SIMULATION_MODEL!r} model failed: {' '.join(str(exc).split())}"
            )
        }
    return {"simulate_validation_s": timing.wall_s, "simulate_validation_cpu_s": timing.cpu_s}


def _time_models(
    traj: FootTrajectory, params: LegParameters | None, repeats: int, clock: Clock, cpu_clock: Clock
) -> tuple[Timing, Timing, Timing]:
    """Best-of times of the registry's hand and Pinocchio models on ``traj`` and of bare rnea calls.

    Args:
        traj: The foot trajectory (N samples).
        params: Leg parameters of the models (``None``: the packaged leg and its files).
        repeats: Repeats per timing (the best is kept).
        clock: Wall clock [s].
        cpu_clock: CPU clock [s].

    Returns:
        The hand model's, the Pinocchio model's and N bare ``pin.rnea`` calls' timings.
    """
    p, v, a, f = traj.p, traj.v, traj.a, traj.f_ground
    hand_model = get_model("hand", params)
    pin_model = cast(PinocchioModel, get_model("pinocchio", params))
    hand_model.inverse_dynamics(p, v, a, f)  # warm-up (imports, caches)
    result = pin_model.inverse_dynamics(p, v, a, f).details
    hand = best_of(lambda: hand_model.inverse_dynamics(p, v, a, f), repeats, clock, cpu_clock)
    pinocchio = best_of(lambda: pin_model.inverse_dynamics(p, v, a, f), repeats, clock, cpu_clock)
    model, data = pin_model.leg.model, pin_model.leg.create_data()
    q, qd, qdd = result.q, result.qdot, result.qddot

    def bare_rnea() -> None:
        for i in range(len(p)):
            pin.rnea(model, data, q[i], qd[i], qdd[i])

    return hand, pinocchio, best_of(bare_rnea, repeats, clock, cpu_clock)


def run(
    samples: int = 2001,
    repeats: int = 7,
    crosscheck: bool = True,
    params: LegParameters | None = None,
    *,
    design: bool = True,
    simulate: bool = True,
    design_measure: DesignMeasure | None = None,
    walk: bool = False,
    walk_measure: WalkMeasure | None = None,
    clock: Clock = time.perf_counter,
    cpu_clock: Clock = time.process_time,
) -> dict[str, float | str]:
    """Measure every benchmark once, side by side.

    Args:
        samples: Gait samples per call (the validation gait).
        repeats: Repeats per timing (the best is kept).
        crosscheck: Also time the crosscheck command end to end in a fresh interpreter, writing
            into a temporary folder (best of ``max(1, repeats // 3)`` runs).
        params: Leg parameters of the models (default: the packaged leg and its files).
        design: Also run the design benchmark (``design_measure``).
        simulate: Also time the MuJoCo simulation of the validation gait (best of
            ``max(1, repeats // 3)`` runs), if that model is registered.
        design_measure: The design benchmark (default: :func:`default_design_measure` with
            ``max(1, repeats // 3)`` repeats); it times itself, side by side, with its own clocks.
        walk: Also run the walk benchmark (``walk_measure``).
        walk_measure: The walk benchmark, called with (repeats, clock, cpu_clock) (default:
            :func:`leg_pin.sim.bench.measure_walk_benchmark`).
        clock: Wall clock [s] (default ``time.perf_counter``).
        cpu_clock: CPU clock [s] (default ``time.process_time``).

    Returns:
        A flat dict of the measurements (see :func:`figures`), plus ``crosscheck_s`` [s] when the
        job ran, or ``crosscheck_error`` (why it could not) when it did not; the ``design_*``
        figures or ``design_error``; ``simulate_validation_s`` or ``simulate_validation_error``;
        the ``walk_*`` figures or ``walk_error``.
    """
    traj = gait_trajectory(GaitSpec(), samples)
    out: dict[str, float | str] = dict(
        figures(samples, *_time_models(traj, params, repeats, clock, cpu_clock))
    )
    if crosscheck:
        with tempfile.TemporaryDirectory(prefix="leg_pin_bench_") as tmp:
            argv = crosscheck_command(tmp)
            try:
                job = best_of(lambda: _run_job(argv), max(1, repeats // 3), clock, cpu_clock)
            except _JobFailed as exc:
                out["crosscheck_error"] = (
                    f"crosscheck job did not run ({' '.join(argv[1:3])} ...): {exc}"
                )
            else:
                out["crosscheck_s"] = job.wall_s
    if simulate:
        out.update(simulate_validation(traj, max(1, repeats // 3), params, clock, cpu_clock))
    if design:
        measure = design_measure or default_design_measure(max(1, repeats // 3), params)
        try:
            out.update(measure())
        except (LegPinError, OSError, RuntimeError) as exc:  # RuntimeError: a broken process pool
            out["design_error"] = (
                f"design benchmark did not run: {' '.join(str(exc).split()) or type(exc).__name__}"
            )
    if walk:
        try:
            out.update((walk_measure or default_walk_measure)(repeats, clock, cpu_clock))
        except (LegPinError, ImportError, OSError) as exc:
            out["walk_error"] = (
                f"walk benchmark did not run: {' '.join(str(exc).split()) or type(exc).__name__}"
            )
    return out


def format_report(m: dict[str, float | str]) -> str:
    """Human-readable lines of :func:`run`'s measurements, with the project's targets.

    Args:
        m: The measurements.

    Returns:
        The report, one line per figure.
    """
    lines = [
        f"validation gait, {int(m['samples'])} samples per call, best of several runs "
        "(wall clock; CPU in brackets)",
        f"hand model (vectorised)          {m['hand_samples_per_s']:12,.0f} samples/s   "
        f"({1e6 * float(m['hand_s']) / float(m['samples']):.2f} us/sample; "
        "target >= 200,000 samples/s)",
        f"Pinocchio constrained inv. dyn.  {m['pinocchio_samples_per_s']:12,.0f} samples/s   "
        f"({m['pinocchio_us_per_sample']:.2f} us/sample)",
        f"bare pin.rnea call               {m['rnea_us']:12.2f} us        "
        f"(CPU {m['rnea_cpu_us']:.2f} us)",
        f"Pinocchio inv. dyn. / bare rnea  {m['pinocchio_over_rnea']:12.2f} x         "
        f"(CPU {m['pinocchio_over_rnea_cpu']:.2f} x; target <= 3 x)",
        f"hand model / Pinocchio speed-up  {m['hand_over_pinocchio_speedup']:12.1f} x",
    ]
    if "crosscheck_s" in m:
        lines.append(
            f"crosscheck command end to end    {m['crosscheck_s']:12.2f} s         "
            "(imports included; target <= 1 s)"
        )
    if "crosscheck_error" in m:
        lines.append(f"crosscheck command end to end    not measured: {m['crosscheck_error']}")
    if "simulate_validation_s" in m:
        lines.append(
            f"MuJoCo simulation, validation gait {m['simulate_validation_s']:11.3f} s         "
            f"(CPU {m['simulate_validation_cpu_s']:.3f} s)"
        )
    if "simulate_validation_error" in m:
        lines.append(
            f"MuJoCo simulation, validation gait not measured: {m['simulate_validation_error']}"
        )
    lines += _walk_lines(m)
    if "walk_error" in m:
        lines.append(f"walk: not measured: {m['walk_error']}")
    if "design_evals_per_s" in m:
        lines += _design_lines(m)
    if "design_error" in m:
        lines.append(f"design optimisation              not measured: {m['design_error']}")
    return "\n".join(lines)


def _walk_lines(m: dict[str, float | str]) -> list[str]:
    """Report lines of the walk's figures (those measured)."""
    lines: list[str] = []
    if "walk_control_step_us" in m:
        lines += [
            f"walk: one control step           {m['walk_control_step_us']:12.1f} us        "
            f"(CPU {m['walk_control_step_cpu_us']:.1f} us; target <= 250 us)",
            f"walk: 10 s of walking simulated  {m['walk_10s_s']:12.1f} s         "
            f"(CPU {m['walk_10s_cpu_s']:.1f} s; target <= 60 s; "
            f"control step in it {m['walk_10s_control_us']:.0f} us)",
        ]
    if "leg_maps_us" in m:
        lines.append(
            f"walk: the four legs' maps         {m['leg_maps_us']:12.1f} us        "
            f"(CPU {m['leg_maps_cpu_us']:.1f} us; inside the control step)"
        )
    if "estimator_update_us" in m:
        lines.append(
            f"walk: one state-estimator update  {m['estimator_update_us']:12.1f} us        "
            f"(CPU {m['estimator_update_cpu_us']:.1f} us; target <= 100 us)"
        )
    if "walk_realtime_factor_fast" in m:
        gap = m["fast_model_loop_gap_max_m"]
        lines += [
            f"walk: real-time factor, precise   {m['walk_realtime_factor_precise']:12.2f}"
            "           "
            "(10 s walked / wall time with the start-up; target >= 0.5)",
            f"walk: real-time factor, fast      {m['walk_realtime_factor_fast']:12.2f}"
            "           "
            f"({m['walk_fast_10s_s']:.1f} s wall, CPU {m['walk_fast_10s_cpu_s']:.1f} s; "
            "target >= 2)",
            f"walk: fast model's loop gaps      {1e3 * float(gap):12.3f} mm "
            "       (largest recorded; target <= 0.5 mm)",
        ]
    if "walk_hydraulic_10s_s" in m:
        lines.append(
            f"walk: the same, hydraulic         {m['walk_hydraulic_10s_s']:12.1f} s         "
            f"({m['walk_hydraulic_over_ideal']:.2f} x the ideal walk; target <= 1.5)"
        )
    if "hydraulic_update_us" in m:
        lines.append(
            f"walk: hydraulic update, 12 cyl.  {m['hydraulic_update_us']:12.1f} us        "
            "(per MuJoCo step; target <= 20 us)"
        )
    return lines


def _design_lines(m: dict[str, float | str]) -> list[str]:
    """Report lines of the ``design_*`` figures.

    See :func:`leg_pin.design.bench.measure_design_benchmark`.
    """
    small, large = int(m["design_budget_small"]), int(m["design_budget_large"])
    return [
        f"design optimisation, batches of {int(m['design_batch'])} designs (load average "
        f"{m['design_load_avg_1min']:.2f} on this machine)",
        f"design evaluations, one worker   {m['design_evals_per_s']:12,.0f} designs/s   "
        "(target >= 100 per core)",
        f"design batch, 2 workers / 1      {m['design_scaling_2_workers']:12.2f} x         "
        f"(CPU {m['design_scaling_2_workers_cpu']:.2f} x; target >= 1.7 x)",
        f"NSGA-II run, 2 workers / 1       "
        f"{m['design_optimise_scaling_2_workers']:12.2f} x         "
        f"(CPU {m['design_optimise_scaling_2_workers_cpu']:.2f} x; budget {large}: "
        f"{m['design_optimise_1_worker_s']:.2f} s vs {m['design_optimise_2_workers_s']:.2f} s)",
        f"design pool start (2 workers)    {m['design_pool_start_s']:12.2f} s",
        f"NSGA-II cost per evaluation      {m['design_budget_cost_ratio']:12.2f} x         "
        f"(budget {large}: {m['design_budget_large_s']:.2f} s over budget {small}: "
        f"{m['design_budget_small_s']:.2f} s, per evaluation; linear: 1)",
    ]
