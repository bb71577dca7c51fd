"""Evaluation of one design: a pure function, parameters in, objectives and constraint values out.

:func:`evaluate_design` (problem, x) -> :class:`DesignEvaluation` depends on nothing but its
arguments (no global state, no randomness), so any back-end (a process pool, a Dask cluster)
gives bit-identical results for the same design.

Objectives (minimised; the problem's ``objectives``, chosen from
:data:`~leg_pin.design.problem.OBJECTIVES`, default
:data:`~leg_pin.design.problem.OBJECTIVE_NAMES`):

* ``peak_force_n``: the largest |tau| of the three cylinders over every sample of the Fig. 5 gait
  set (hand model). The grid holds the touchdown instant, where the paper's peaks sit; between
  grid instants a peak may be missed, so the value is a lower bound of the continuous peak.
* ``eta``: the mean energy index eta = PE / (m g L1) with |tau ldot| (eq. 107-108) of the nominal
  trots, integrated with :func:`leg_pin.motion.quadrature.abs_integral`.
* ``peak_supply_flow_m3_s``: the robot's peak quasi-static supply flow [m^3/s] over the nominal
  trots: each cylinder draws :func:`leg_pin.analysis.energy.hydraulics.supply_flow` (A_cap ldot
  extending, A_ann |ldot| retracting) from the cylinder rates at the trot's quadrature nodes; the
  robot's flow at a node is 2 x (one leg's flow there + half a period later), the two diagonal
  pairs half a period apart (the nodes of a duty-1/2 trot repeat after half a period, so the
  later instant is a node too); its largest value over the nodes of every trot.
* ``mean_hydraulic_power_w``: p_s times the robot's mean quasi-static supply flow [W], averaged
  over the nominal trots: 4 x :func:`leg_pin.analysis.energy.hydraulics.supply_energy` of one leg
  (all its cylinders) over one period / the period.

Both hydraulic objectives use each design's own cylinder (its parameters'
``hydraulics.cylinder``) and are measured only when chosen.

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
* ``hydraulic_margin``: the supply can deliver every force of the gait set and the trots, with the
  design's own cylinder (bore, rod, supply and return pressure of its ``hydraulics.cylinder``):
  G = min_hydraulic_margin - (smallest force margin of
  :func:`leg_pin.analysis.energy.hydraulics.force_margin`).

Samples outside the workspace or at a dead point cannot be given forces; the objectives are then
taken over the samples that can (and the design is infeasible). If no sample can, or a trot is
incomplete, the objective takes the finite value :data:`PENALTY_FORCE_N` / :data:`PENALTY_ETA`
(/ the penalties of the hydraulic objectives, :data:`PENALTY_FLOW_M3_S` and
:data:`PENALTY_POWER_W`): objectives and constraints are never NaN.

The constraints themselves are computed in :mod:`._constraints`; every violated constraint is
named per cylinder in :attr:`DesignEvaluation.violations`. Forces come from the dynamics registry
(``get_model("hand", params)``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
import numpy.typing as npt

from ..analysis.energy.hydraulics import supply_energy, supply_flow
from ..dynamics import get_model
from ..errors import LegPinError
from ..hydraulics.spec import CylinderSpec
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
from .problem import CONSTRAINT_NAMES, OBJECTIVES, DesignProblem, EnergyTrots, PeakForceGaits

__all__ = [
    "DEAD_SINE",
    "LEGS",
    "PENALTY_ETA",
    "PENALTY_FLOW_M3_S",
    "PENALTY_FORCE_N",
    "PENALTY_POWER_W",
    "DesignEvaluation",
    "evaluate_design",
    "stroke_transmission",
    "transmission_sines",
    "workspace_extent",
]

#: Objective value of a design whose peak force cannot be evaluated at all [N].
PENALTY_FORCE_N = OBJECTIVES["peak_force_n"].penalty
#: Objective value of a design whose trot energy cannot be evaluated [-].
PENALTY_ETA = OBJECTIVES["eta"].penalty
#: Objective value of a design whose trot supply flow cannot be evaluated [m^3/s].
PENALTY_FLOW_M3_S = OBJECTIVES["peak_supply_flow_m3_s"].penalty
#: Objective value of a design whose trot hydraulic power cannot be evaluated [W].
PENALTY_POWER_W = OBJECTIVES["mean_hydraulic_power_w"].penalty
#: The objectives measured from the supply flow (by :func:`_hydraulic_objectives`, when chosen).
_HYDRAULIC_OBJECTIVES = frozenset({"peak_supply_flow_m3_s", "mean_hydraulic_power_w"})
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
        F: Objectives in the problem's order (default peak_force_n [N], eta [-]), all finite.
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


def _infeasible_parameters(problem: DesignProblem, x: np.ndarray, message: str) -> DesignEvaluation:
    g = np.ones(len(CONSTRAINT_NAMES))
    return DesignEvaluation(
        x=x,
        F=np.array([o.penalty for o in problem.objective_specs]),
        G=g,
        metrics={},
        violations=(f"parameters: {message}",),
    )


def _hydraulic_objectives(
    tpl: _Template,
    ldot: npt.NDArray[np.float64],
    ok: np.ndarray,
    cylinder: CylinderSpec,
    metrics: dict,
) -> None:
    """The robot's peak supply flow and mean hydraulic power over the trots (quasi-static).

    Args:
        tpl: The gait template.
        ldot: Cylinder rates of every sample, (N, 3) [m/s] (zero where not ``ok``).
        ok: Samples that have forces (and rates), (N,).
        cylinder: The design's cylinder and supply.
        metrics: Receives ``peak_supply_flow_m3_s`` and ``peak_supply_flow_<i>_m3_s`` per trot
            [m^3/s], ``mean_hydraulic_power_w`` and ``mean_hydraulic_power_<i>_w`` [W].
    """
    peaks, powers = [], []
    for i, (sl, w, trot) in enumerate(
        zip(tpl.trot_slices, tpl.trot_weights, tpl.trot_specs, strict=True)
    ):
        if ok[sl].all():
            leg = supply_flow(ldot[sl], cylinder).sum(axis=1)
            # legs of one diagonal pair move together, the other pair half a period later (the
            # nodes of swing T/2 + stance T/2 repeat after len / 2 nodes)
            robot = (LEGS // 2) * (leg + np.roll(leg, -(len(leg) // 2)))
            peak = float(robot.max())
            power = LEGS * float(supply_energy(ldot[sl], w, cylinder).sum()) / trot.period_s
        else:
            peak, power = PENALTY_FLOW_M3_S, PENALTY_POWER_W
        metrics[f"peak_supply_flow_{i}_m3_s"] = peak
        metrics[f"mean_hydraulic_power_{i}_w"] = power
        peaks.append(peak)
        powers.append(power)
    metrics["peak_supply_flow_m3_s"] = float(max(peaks))
    metrics["mean_hydraulic_power_w"] = float(np.mean(powers))


def _objectives(
    problem: DesignProblem,
    tpl: _Template,
    tau: npt.NDArray[np.float64],
    ldot: npt.NDArray[np.float64],
    ok: np.ndarray,
    cylinder: CylinderSpec,
    metrics: dict,
) -> np.ndarray:
    """The problem's objectives from the forces and rates of the samples ``ok``.

    Args:
        problem: The design problem (its ``objectives``, in F's order).
        tpl: The gait template.
        tau: Cylinder forces of every sample, (N, 3) [N] (zero where not ``ok``).
        ldot: Cylinder rates of every sample, (N, 3) [m/s].
        ok: Samples that have forces, (N,).
        cylinder: The design's cylinder and supply (for the hydraulic objectives).
        metrics: Receives ``peak_force_n``, ``peak_force_<cylinder>_n`` [N], ``eta`` and ``eta_<i>``
            [-], and those of :func:`_hydraulic_objectives` if one of them is chosen.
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
    if _HYDRAULIC_OBJECTIVES.intersection(problem.objectives):
        _hydraulic_objectives(tpl, ldot, ok, cylinder, metrics)
    return np.array([metrics[name] for name in problem.objectives])


def evaluate_design(problem: DesignProblem, x: npt.ArrayLike) -> DesignEvaluation:
    """Objectives, constraints and measures of design ``x`` (pure: same inputs, same outputs).

    Args:
        problem: The design problem.
        x: Design vector (n_var,), in the problem file's units (m, deg, Pa).

    Returns:
        The :class:`DesignEvaluation`. ``metrics`` holds: ``peak_force_n`` and
        ``peak_force_<cylinder>_n`` [N]; ``eta`` and ``eta_<i>`` per trot [-]; if a hydraulic
        objective is chosen, ``peak_supply_flow_m3_s`` and ``peak_supply_flow_<i>_m3_s`` [m^3/s],
        ``mean_hydraulic_power_w`` and ``mean_hydraulic_power_<i>_w`` [W];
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
        return _infeasible_parameters(problem, x, " ".join(str(exc).split()))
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
    cylinder = params.hydraulics.cylinder
    F = _objectives(problem, tpl, tau, ldot, ok, cylinder, metrics)
    g_hyd = hydraulic_constraint(tau[ok], cylinder, c, metrics, violations)
    G = np.array([gait.g_stroke, gait.g_joint, g_dead, g_x, g_z, g_hyd])
    return DesignEvaluation(x=x, F=F, G=G, metrics=metrics, violations=tuple(violations))
