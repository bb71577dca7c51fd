"""Running the study's sweeps: Fig. 5 peaks, Fig. 6-7 energy index, static levers, one whole run.

Sweep points whose foot path leaves the workspace (or meets a singular sample) are kept as
:class:`~leg_pin.analysis.energy.PointFailure` entries naming the point and the limit; the rest of
the sweep completes. All trajectories of a sweep stage go through the dynamics model in as few calls
as possible (batched over samples).
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Sequence
from dataclasses import replace
from typing import TextIO

import numpy as np

from ...dynamics.base import DynamicsModel
from ...dynamics.registry import get_model
from ...model.params import LegParameters, resolve_parameters
from ...motion.gait import FootTrajectory, GaitSpec, foot_trajectory, sample_times
from ...motion.quadrature import MAX_NODES
from ..energy import PointFailure, TrotSpec, batched_dynamics, quadrature
from ._points import energy_point, peak_point
from ._progress import Progress
from .results import EnergyPoint, PeakPoint, StudyResults, Sweep
from .settings import StudySettings

#: Largest number of samples per dynamics call (chunks also drive the progress display).
CHUNK_SAMPLES = 65536


def _evaluate(
    trajs: Sequence[FootTrajectory], params, dynamics, progress: Progress | None, per_point: bool
):
    """batched_dynamics over chunks of trajectories (one chunk per point with ``per_point``)."""
    out: list = []
    chunk: list = []
    size = 0

    def flush():
        nonlocal chunk, size
        if chunk:
            out.extend(batched_dynamics(chunk, params, dynamics))
            if progress is not None:
                progress.advance(len(chunk))
        chunk, size = [], 0

    for traj in trajs:
        chunk.append(traj)
        size += len(traj)
        if per_point or size >= CHUNK_SAMPLES:
            flush()
    flush()
    return out


def _peak_specs(settings: StudySettings) -> dict[str, tuple[str, str, tuple, float]]:
    s = settings
    sweeps = {
        "fig5_straight": ("straight", "step_m", s.fig5_straight_steps_m, s.fig5_straight_lift_m),
        "fig5_lateral": ("lateral", "step_m", s.fig5_lateral_steps_m, s.fig5_lateral_lift_m),
    }
    for step in s.lift_test_straight_steps_m:
        sweeps[f"lift_straight_{step:g}"] = ("straight", "lift_m", s.lift_test_lifts_m, step)
    for step in s.lift_test_lateral_steps_m:
        sweeps[f"lift_lateral_{step:g}"] = ("lateral", "lift_m", s.lift_test_lifts_m, step)
    return sweeps


def _energy_specs(settings: StudySettings) -> dict[str, tuple[str, str, tuple, float]]:
    s = settings
    return {
        "6a": ("straight", "step_m", s.fig6a_steps_m, s.fig6a_lift_m),
        "6b": ("straight", "lift_m", s.fig6b_lifts_m, s.fig6b_step_m),
        "7a": ("lateral", "step_m", s.fig7a_steps_m, s.fig7a_lift_m),
        "7b": ("lateral", "lift_m", s.fig7b_lifts_m, s.fig7b_step_m),
    }


def _step_lift(variable: str, value: float, fixed: float) -> tuple[float, float]:
    return (value, fixed) if variable == "step_m" else (fixed, value)


def _sweeps(
    specs: dict[str, tuple[str, str, tuple, float]], points: dict[str, list]
) -> dict[str, Sweep]:
    """Sweeps from their specs and their evaluated points.

    Each failure is numbered by its place in its sweep.

    Args:
        specs: By sweep name, (direction, variable, values [m], fixed [m]).
        points: By sweep name, the points in the order of the values.

    Returns:
        By sweep name, the :class:`Sweep`.
    """
    sweeps = {}
    for name, (direction, variable, values, fixed) in specs.items():
        pts = [
            replace(p, index=k) if isinstance(p, PointFailure) else p
            for k, p in enumerate(points[name])
        ]
        sweeps[name] = Sweep(name, direction, variable, tuple(values), fixed, tuple(pts))
    return sweeps


def peak_sweeps(
    params: LegParameters,
    settings: StudySettings,
    dynamics: DynamicsModel,
    progress: Progress | None = None,
    per_point: bool = False,
    keep_series: bool = True,
) -> dict[str, Sweep]:
    """The Fig. 5 sweeps and the lift-independence sweeps (one batched evaluation).

    Args:
        params: Leg parameters; the gaits are centred on (0, 0, -params.nominal_height).
        settings: Sweeps and resolution (its cylinder, else the parameters').
        dynamics: A model of the registry (:func:`leg_pin.dynamics.get_model`).
        progress: Progress display (units: gaits).
        per_point: One dynamics call per gait (for slow models) instead of batches.
        keep_series: Keep the per-sample (t, tau, ldot) of each point (for figures).
    """
    specs, index = [], []
    for name, (direction, variable, values, fixed) in _peak_specs(settings).items():
        for value in values:
            step, lift = _step_lift(variable, value, fixed)
            specs.append(
                GaitSpec(
                    direction,
                    step,
                    lift,
                    settings.swing_s,
                    settings.stance_s,
                    settings.load_n,
                    params.nominal_height,
                )
            )
            index.append(name)
    trajs = [foot_trajectory(spec, sample_times(spec, settings.peak_samples)) for spec in specs]
    outs = _evaluate(trajs, params, dynamics, progress, per_point)
    cylinder = settings.cylinder_for(params)
    points: dict[str, list] = {}
    for name, spec, traj, out in zip(index, specs, trajs, outs, strict=True):
        point: PeakPoint | PointFailure
        if isinstance(out, PointFailure):
            point = out
        else:
            point = peak_point(spec, traj, out[0], out[1], cylinder, keep_series)
        points.setdefault(name, []).append(point)
    return _sweeps(_peak_specs(settings), points)


def energy_sweeps(
    params: LegParameters,
    settings: StudySettings,
    dynamics: DynamicsModel,
    samples: int | None = None,
    progress: Progress | None = None,
    per_point: bool = False,
) -> dict[str, Sweep]:
    """The Fig. 6a, 6b, 7a, 7b energy sweeps (one batched evaluation).

    Args:
        params: Leg parameters; the trots are centred on (0, 0, -params.nominal_height).
        settings: Sweeps and resolution (its cylinder, else the parameters': the supply energy).
        dynamics: A model of the registry (:func:`leg_pin.dynamics.get_model`).
        samples: Quadrature nodes per period (default: settings.energy_samples).
        progress: Progress display (units: trots).
        per_point: One dynamics call per trot instead of batches.
    """
    samples = samples or settings.energy_samples
    trots, index = [], []
    for name, (direction, variable, values, fixed) in _energy_specs(settings).items():
        for value in values:
            step, lift = _step_lift(variable, value, fixed)
            trots.append(
                TrotSpec(
                    direction, step, lift, settings.period_s, settings.load_n, params.nominal_height
                )
            )
            index.append(name)
    nodes = [quadrature(trot.gait(), samples) for trot in trots]
    trajs = [foot_trajectory(trot.gait(), t) for trot, (t, _) in zip(trots, nodes, strict=True)]
    outs = _evaluate(trajs, params, dynamics, progress, per_point)
    cylinder = settings.cylinder_for(params)
    points: dict[str, list] = {}
    for name, trot, traj, (_, w), out in zip(index, trots, trajs, nodes, outs, strict=True):
        point: EnergyPoint | PointFailure
        if isinstance(out, PointFailure):
            point = out
        else:
            point = energy_point(trot, traj, w, out[0], out[1], cylinder, samples)
        points.setdefault(name, []).append(point)
    return _sweeps(_energy_specs(settings), points)


def static_levers(params: LegParameters, points: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Cylinder force per newton of upward ground force on a foot at rest, gravity excluded.

    tau_load = -GV^{-T} (0, 0, 1): the lever (force transmission) ratio of each cylinder at the
    foot point, from the hand model's closed-form GV.

    Args:
        params: Leg parameters.
        points: Foot points by name, each (3,) [m].

    Returns:
        By name, (3,) [N/N] (upper, lower, swing); points outside the workspace are left out.
    """
    from ...dynamics.hand import velocity_model
    from ...errors import LegPinError

    out = {}
    for name, foot in points.items():
        try:
            gv = velocity_model(np.asarray(foot, float), params).GV[0]
        except LegPinError:
            continue
        out[name] = -np.linalg.solve(gv.T, np.array([0.0, 0.0, 1.0]))
    return out


def convergence_nodes(nodes: int) -> int:
    """The node count of the convergence run: twice the study's, or half of it near the limit.

    Doubling stays within :data:`~leg_pin.motion.quadrature.MAX_NODES` up to half the limit;
    above that the run compares with half the nodes (rounded down to a multiple of 8), so every
    documented ``--nodes`` value is accepted.

    Args:
        nodes: The study's quadrature nodes per period (a multiple of 8).
    """
    if 2 * nodes <= MAX_NODES:
        return 2 * nodes
    return max(8, (nodes // 2) // 8 * 8)


def node_convergence(base: dict[str, Sweep], fine: dict[str, Sweep]) -> dict[str, float]:
    """Per energy sweep, the largest relative change of eta between two node counts.

    Args:
        base: Energy sweeps at the study's nodes.
        fine: The same sweeps with more nodes.

    Returns:
        By sweep name, max |eta_base - eta_fine| / |eta_fine| over the points evaluated in both [-]
        (NaN if none).
    """
    convergence = {}
    for name, sweep in base.items():
        _, coarse = sweep.ok()
        _, refined = fine[name].ok()
        changes = [
            abs(b.eta_abs - f.eta_abs) / abs(f.eta_abs)
            for b, f in zip(coarse, refined, strict=True)
        ]
        convergence[name] = max(changes) if changes else math.nan
    return convergence


def lever_feet(params: LegParameters, settings: StudySettings) -> dict[str, np.ndarray]:
    """The foot points whose static levers explain the verdicts: under the hip, at the stance ends.

    Args:
        params: Leg parameters (the nominal height).
        settings: The Fig. 5 sweeps (their largest steps).

    Returns:
        By name ("nominal", "straight_front", "straight_rear", "lateral_side"), the foot point (3,)
        [m].
    """
    h = params.nominal_height
    half_lat = 0.5 * max(settings.fig5_lateral_steps_m)
    half_str = 0.5 * max(settings.fig5_straight_steps_m)
    return {
        "nominal": np.array([0.0, 0.0, -h]),
        "straight_front": np.array([half_str, 0.0, -h]),
        "straight_rear": np.array([-half_str, 0.0, -h]),
        "lateral_side": np.array([0.0, half_lat, -h]),
    }


def run_study(
    params: LegParameters | None = None,
    settings: StudySettings | None = None,
    model: str = "hand",
    label: str = "baseline",
    stream: TextIO | None = sys.stderr,
    keep_series: bool = True,
) -> StudyResults:
    """Run every sweep of the study for one parameter set.

    Args:
        params: Leg parameters (default: the packaged ones).
        settings: Sweeps and resolutions (default: :class:`StudySettings`); the results' settings
            name the cylinder used (``settings.cylinder_for(params)``).
        model: "hand" or "pinocchio" (the latter built from ``params``).
        label: Name of the parameter set.
        stream: Progress stream (None: silent).
        keep_series: Keep per-sample series of the Fig. 5 gaits (for figures).
    """
    start = time.perf_counter()
    params = resolve_parameters(params)
    settings = settings or StudySettings()
    # The run records the cylinder it used (the parameters' unless the settings name one).
    settings = replace(settings, cylinder=settings.cylinder_for(params))
    dynamics = get_model(model, params)
    per_point = model != "hand"
    n_peak = sum(len(v[2]) for v in _peak_specs(settings).values())
    n_energy = sum(len(v[2]) for v in _energy_specs(settings).values())
    total = n_peak + n_energy * (3 if settings.convergence else 1)
    progress = Progress(f"study [{label}, {model}]", total, stream)
    peaks = peak_sweeps(params, settings, dynamics, progress, per_point, keep_series)
    energies = energy_sweeps(params, settings, dynamics, None, progress, per_point)
    convergence = None
    if settings.convergence:
        nodes = convergence_nodes(settings.energy_samples)
        other = energy_sweeps(params, settings, dynamics, nodes, progress, per_point)
        convergence = (
            node_convergence(energies, other)
            if nodes > settings.energy_samples
            else node_convergence(other, energies)
        )
    progress.finish()
    levers = static_levers(params, lever_feet(params, settings))
    return StudyResults(
        label=label,
        params=params,
        settings=settings,
        model=model,
        peak_sweeps=peaks,
        energy_sweeps=energies,
        convergence=convergence,
        levers=levers,
        seconds=time.perf_counter() - start,
    )


def model_crosscheck(
    results: StudyResults, other_model: str = "pinocchio"
) -> dict[str, tuple[float, float, float]]:
    """The eta of the middle point of every energy sweep recomputed with another dynamics model.

    Args:
        results: A study run (its parameters, settings and energy sweeps are used).
        other_model: The model to compare with.

    Returns:
        By sweep: (swept value [m], eta of the run, eta of ``other_model``); sweeps whose middle
        point could not be evaluated are left out.
    """
    dynamics = get_model(other_model, results.params)
    out = {}
    for name, sweep in results.energy_sweeps.items():
        k = len(sweep.values) // 2
        point = sweep.points[k]
        if isinstance(point, PointFailure):
            continue
        trot = point.trot
        t, w = quadrature(trot.gait(), point.samples)
        traj = foot_trajectory(trot.gait(), t)
        forces = dynamics.inverse_dynamics(traj.p, traj.v, traj.a, traj.f_ground)
        other = energy_point(
            trot,
            traj,
            w,
            forces.tau,
            forces.ldot,
            results.settings.cylinder_for(results.params),
            point.samples,
        )
        out[name] = (float(sweep.values[k]), point.eta_abs, other.eta_abs)
    return out
