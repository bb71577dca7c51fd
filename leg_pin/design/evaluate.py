"""Evaluation of one design: a pure function, parameters in, objectives and constraint values out.

:func:`evaluate_design` (problem, x) -> :class:`DesignEvaluation` depends on nothing but its
arguments (no global state, no randomness), so any back-end (a process pool, a Dask cluster)
gives bit-identical results for the same design.

Objectives (minimised; :data:`~leg_pin.design.problem.OBJECTIVE_NAMES`):

* ``peak_force_n``: the largest |tau| of the three cylinders over every sample of the Fig. 5 gait
  set (hand model). The grid holds the touchdown instant, where the paper's peaks sit; between
  grid instants a peak may be missed, so the value is a lower bound of the continuous peak.
* ``eta``: the mean energy index eta = PE / (m g L1) with |tau ldot| (eq. 107-108) of the nominal
  trots, integrated with :func:`leg_pin.motion.quadrature.abs_integral`.

Constraints (G <= 0 is feasible; each normalised by its own scale so that 1 means "violated by
one scale unit"; :data:`~leg_pin.design.problem.CONSTRAINT_NAMES`):

* ``gait_stroke_margin``: every sample of every gait (Fig. 5 set and trots) keeps each cylinder
  length at least ``stroke_margin_m`` inside [stroke_min, stroke_max]:
  G = (margin - smallest distance) / margin.
* ``gait_joint_limits``: every sample inside the theta and phi limits and in the design's assembly
  mode: G = max(-(smallest angle distance) / 1 deg, -(smallest mode sine)); 1 if a foot point is
  beyond the pantograph's reach.
* ``dead_point_transmission_angle``: the distance from the dead points, as the transmission angle
  mu between a crank arm and its cylinder. The force a cylinder needs to hold a moment M is
  M / (r sin mu), so sin mu is the conditioning of that cylinder's row of GV in units that do not
  depend on the load or on the other cylinders (a condition number of GV would mix metres and
  radians of three different drives). By the law of cosines on the triangle pivot / crank point /
  cylinder base (crank r, base distance d, cylinder length L), cos mu = (r^2 + L^2 - d^2) / (2 r L)
  grows monotonically with L when d > r, so the worst mu of a whole stroke is at one of its two
  ends. The constraint holds the *whole stroke* (not only the gait) in
  [mu_min, 180 deg - mu_min]: G = (max |cos mu| - cos mu_min) / (1 - cos mu_min), 1 at a dead point
  on a stroke end, > 1 when the dead point lies inside the stroke. The paper's design has its
  lower dead point exactly at l4 = stroke_min = l6 - l5 (G = 1), and its upper cylinder's angle at
  stroke_min is 10.7 deg, below the 15 deg rule too: the violations name both cylinders.
* ``workspace_x_extent`` / ``workspace_z_extent``: extent of the reachable foot points of a
  ``workspace_grid``^3 stroke-cube grid (a lower bound of the true extent) against the paper's
  1000 mm along X and 450 mm of height: G = (required - extent) / required.
* ``hydraulic_margin``: the supply can deliver every force of the gait set and the trots:
  G = min_hydraulic_margin - (smallest force margin of
  :func:`leg_pin.analysis.energy.hydraulics.force_margin`).

Samples outside the workspace or at a dead point cannot be given forces; the objectives are then
taken over the samples that can (and the design is infeasible). If no sample can, or a trot is
incomplete, the objective takes the finite value :data:`PENALTY_FORCE_N` / :data:`PENALTY_ETA`:
objectives and constraints are never NaN.

The constraints themselves are computed in :mod:`._constraints`; every violated constraint is
named per cylinder in :attr:`DesignEvaluation.violations`. Forces come from the dynamics registry
(``get_model("hand", params)``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
import numpy.typing as npt

from ..dynamics import get_model
from ..errors import LegPinError
from ..motion.gait import GaitSpec, foot_trajectory, sample_times
from ..motion.quadrature import abs_integral, quadrature
from ..motion.trot import STANCE_LEGS_TROT, TrotSpec
from ._constraints import (
    CYLINDERS,
    DEAD_SINE,
    gait_kinematics,
    hydraulic_constraint,
    stroke_transmission,
    transmission_constraint,
    transmission_sines,
    workspace_constraints,
    workspace_extent,
)
from .problem import CONSTRAINT_NAMES, DesignProblem, EnergyTrots, PeakForceGaits

__all__ = [
    "DEAD_SINE",
    "LEGS",
    "PENALTY_ETA",
    "PENALTY_FORCE_N",
    "DesignEvaluation",
    "evaluate_design",
    "stroke_transmission",
    "transmission_sines",
    "workspace_extent",
]

#: Objective value of a design whose peak force cannot be evaluated at all [N].
PENALTY_FORCE_N = 1.0e6
#: Objective value of a design whose trot energy cannot be evaluated [-].
PENALTY_ETA = 1.0e3
#: Number of legs of the robot (eq. 108).
LEGS = 4
#: Height of the template trajectories; a design's foot path is shifted to its own height [m].
_TEMPLATE_HEIGHT_M = 1.0
#: The dynamics model of the objectives (registry name).
_MODEL = "hand"


@dataclass(frozen=True)
class DesignEvaluation:
    """Objectives, constraints and physical measures of one design.

    Attributes:
        x: The design vector (n_var,), in the problem file's units.
        F: Objectives (peak_force_n [N], eta [-]), both finite.
        G: Constraint values (n_constraints,), <= 0 where met, finite.
        metrics: Physical measures by name (SI units; see :func:`evaluate_design`).
        violations: One sentence per violated constraint and cylinder, starting with the
            constraint's name and naming the value and the limit.
    """

    x: np.ndarray
    F: np.ndarray
    G: np.ndarray
    metrics: dict[str, float] = field(default_factory=dict)
    violations: tuple[str, ...] = ()

    @property
    def feasible(self) -> bool:
        """True if every constraint is met."""
        return bool((self.G <= 0.0).all())

    @property
    def violated(self) -> tuple[str, ...]:
        """Names of the violated constraints."""
        return tuple(name for name, g in zip(CONSTRAINT_NAMES, self.G, strict=True) if g > 0.0)


@dataclass(frozen=True)
class _Template:
    """Every gait of the problem sampled once, at the template height, concatenated."""

    p: np.ndarray
    v: np.ndarray
    a: np.ndarray
    f_ground: np.ndarray
    peak_slice: slice
    trot_slices: tuple[slice, ...]
    trot_weights: tuple[np.ndarray, ...]
    trot_specs: tuple[TrotSpec, ...]


@lru_cache(maxsize=8)
def _template(peak: PeakForceGaits, trots: EnergyTrots) -> _Template:
    parts = []
    for direction, step, lift in peak.cases():
        spec = GaitSpec(
            direction, step, lift, peak.swing_s, peak.stance_s, peak.load_n, _TEMPLATE_HEIGHT_M
        )
        parts.append(foot_trajectory(spec, sample_times(spec, peak.samples)))
    n_peak = sum(len(t) for t in parts)
    slices, weights, specs = [], [], []
    start = n_peak
    for direction, step, lift in trots.cases:
        trot = TrotSpec(direction, step, lift, trots.period_s, trots.load_n, _TEMPLATE_HEIGHT_M)
        t, w = quadrature(trot.gait(), trots.samples)
        parts.append(foot_trajectory(trot.gait(), t))
        slices.append(slice(start, start + len(t)))
        weights.append(w)
        specs.append(trot)
        start += len(t)
    cat = {
        name: np.concatenate([getattr(t, name) for t in parts])
        for name in ("p", "v", "a", "f_ground")
    }
    for array in cat.values():
        array.setflags(write=False)
    return _Template(
        **cat,
        peak_slice=slice(0, n_peak),
        trot_slices=tuple(slices),
        trot_weights=tuple(weights),
        trot_specs=tuple(specs),
    )


def _infeasible_parameters(x: np.ndarray, message: str) -> DesignEvaluation:
    g = np.ones(len(CONSTRAINT_NAMES))
    return DesignEvaluation(
        x=x,
        F=np.array([PENALTY_FORCE_N, PENALTY_ETA]),
        G=g,
        metrics={},
        violations=(f"parameters: {message}",),
    )


def _objectives(
    tpl: _Template,
    tau: npt.NDArray[np.float64],
    ldot: npt.NDArray[np.float64],
    ok: np.ndarray,
    metrics: dict,
) -> np.ndarray:
    """The objectives (peak force [N], mean eta [-]) from the forces of the samples ``ok``.

    Args:
        tpl: The gait template.
        tau: Cylinder forces of every sample, (N, 3) [N] (zero where not ``ok``).
        ldot: Cylinder rates of every sample, (N, 3) [m/s].
        ok: Samples that have forces, (N,).
        metrics: Receives ``peak_force_n``, ``peak_force_<cylinder>_n`` [N], ``eta`` and ``eta_<i>``
            [-].
    """
    peak_ok = ok[tpl.peak_slice]
    if peak_ok.any():
        peaks = np.abs(tau[tpl.peak_slice][peak_ok]).max(axis=0)
        peak = float(peaks.max())
    else:
        peaks, peak = np.full(3, PENALTY_FORCE_N), PENALTY_FORCE_N
    metrics["peak_force_n"] = peak
    for name, value in zip(CYLINDERS, peaks, strict=True):
        metrics[f"peak_force_{name}_n"] = float(value)
    etas = []
    for i, (sl, w, trot) in enumerate(
        zip(tpl.trot_slices, tpl.trot_weights, tpl.trot_specs, strict=True)
    ):
        if ok[sl].all():
            energy = LEGS * float(abs_integral(tau[sl] * ldot[sl], w).sum())
            eta = energy / (STANCE_LEGS_TROT * trot.load_n * trot.distance_m)
        else:
            eta = PENALTY_ETA
        metrics[f"eta_{i}"] = eta
        etas.append(eta)
    metrics["eta"] = float(np.mean(etas))
    return np.array([peak, metrics["eta"]])


def evaluate_design(problem: DesignProblem, x: npt.ArrayLike) -> DesignEvaluation:
    """Objectives, constraints and measures of design ``x`` (pure: same inputs, same outputs).

    Args:
        problem: The design problem.
        x: Design vector (n_var,), in the problem file's units (m, deg).

    Returns:
        The :class:`DesignEvaluation`. ``metrics`` holds: ``peak_force_n`` and
        ``peak_force_<cylinder>_n`` [N]; ``eta`` and ``eta_<i>`` per trot [-];
        ``min_hydraulic_margin`` [-]; ``min_stroke_distance_m`` [m] (negative: outside a stroke);
        ``min_angle_distance_deg`` [deg]; ``min_transmission_angle_deg`` and
        ``min_transmission_angle_<cylinder>_deg`` over the whole strokes and
        ``gait_min_transmission_angle_deg`` along the gaits [deg]; ``workspace_x_extent_m``,
        ``workspace_z_extent_m`` [m], ``workspace_fraction`` [-]; ``evaluated_fraction`` (samples
        given forces) [-].

    Raises:
        DesignError: ``x`` has the wrong shape or a non-finite entry. A non-physical leg is not
            an error: it is returned infeasible, with the parameter check's message.
    """
    x = np.array(x, dtype=float)
    try:
        params = problem.parameters(x)
    except LegPinError as exc:
        if x.shape != (len(problem.variables),) or not np.isfinite(x).all():
            raise
        return _infeasible_parameters(x, " ".join(str(exc).split()))
    c = problem.constraints
    violations: list[str] = []
    metrics: dict[str, float] = {}
    g_dead = transmission_constraint(params, c, metrics, violations)
    tpl = _template(problem.peak_gaits, problem.trots)
    p = np.array(tpl.p)
    p[:, 2] += _TEMPLATE_HEIGHT_M - params.nominal_height
    gait = gait_kinematics(p, params, c, metrics, violations)
    g_x, g_z = workspace_constraints(params, c, metrics, violations)
    # Dynamics on every sample that can have forces, in one call.
    ok = gait.ok
    tau, ldot = np.zeros((len(p), 3)), np.zeros((len(p), 3))
    if ok.any():
        result = get_model(_MODEL, params).inverse_dynamics(
            p[ok], tpl.v[ok], tpl.a[ok], tpl.f_ground[ok]
        )
        tau[ok], ldot[ok] = result.tau, result.ldot
    metrics["evaluated_fraction"] = float(ok.mean())
    F = _objectives(tpl, tau, ldot, ok, metrics)
    g_hyd = hydraulic_constraint(tau[ok], problem.cylinder, c, metrics, violations)
    G = np.array([gait.g_stroke, gait.g_joint, g_dead, g_x, g_z, g_hyd])
    return DesignEvaluation(x=x, F=F, G=G, metrics=metrics, violations=tuple(violations))
