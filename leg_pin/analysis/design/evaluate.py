"""The evaluation of one design: a pure function, parameters in, objectives and constraint values out.

:func:`evaluate_design` (problem, x) -> :class:`DesignEvaluation` depends on nothing but its
arguments (no global state, no randomness), so any back-end (a process pool, a Dask cluster)
gives bit-identical results for the same design.

Objectives (minimised; :data:`~leg_pin.analysis.design.problem.OBJECTIVE_NAMES`):

* ``peak_force_n``: the largest |tau| of the three cylinders over every sample of the Fig. 5 gait
  set (hand model). The grid holds the touchdown instant, where the paper's peaks sit; between
  grid instants a peak may be missed, so the value is a lower bound of the continuous peak.
* ``eta``: the mean energy index eta = PE / (m g L1) with |tau ldot| (eq. 107-108) of the nominal
  trots, integrated with :func:`leg_pin.motion.quadrature.abs_integral`.

Constraints (G <= 0 is feasible; each normalised by its own scale so that 1 means "violated by
one scale unit"; :data:`~leg_pin.analysis.design.problem.CONSTRAINT_NAMES`):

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
  lower dead point exactly at l4 = stroke_min = l6 - l5 (G = 1).
* ``workspace_x_extent`` / ``workspace_z_extent``: extent of the reachable foot points of a
  ``workspace_grid``^3 stroke-cube grid (a lower bound of the true extent) against the paper's
  1000 mm along X and 450 mm of height: G = (required - extent) / required.
* ``hydraulic_margin``: the supply can deliver every force of the gait set and the trots:
  G = min_hydraulic_margin - (smallest force margin of :func:`leg_pin.analysis.energy.hydraulics.force_margin`).

Samples outside the workspace or at a dead point cannot be given forces; the objectives are then
taken over the samples that can (and the design is infeasible). If no sample can, or a trot is
incomplete, the objective takes the finite value :data:`PENALTY_FORCE_N` / :data:`PENALTY_ETA`:
objectives and constraints are never NaN.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ...dynamics import get_model
from ...errors import LegPinError
from ...model.kinematics import forward_kinematics, frame_points_in_plane, inverse_kinematics, within_limits
from ...model.params import LegParameters
from ...motion.gait import GaitSpec, foot_trajectory, sample_times
from ...motion.quadrature import abs_integral, quadrature
from ...motion.trot import STANCE_LEGS_TROT, TrotSpec
from ..energy.hydraulics import force_margin
from .problem import CONSTRAINT_NAMES, DesignProblem, EnergyTrots, PeakForceGaits

#: Objective value of a design whose peak force cannot be evaluated at all [N].
PENALTY_FORCE_N = 1.0e6
#: Objective value of a design whose trot energy cannot be evaluated [-].
PENALTY_ETA = 1.0e3
#: Number of legs of the robot (eq. 108).
LEGS = 4
#: Transmission sines below this are treated as a dead point: no force is computed there [-].
DEAD_SINE = 1e-4
#: Height of the template trajectories; a design's foot path is shifted to its own height [m].
_TEMPLATE_HEIGHT_M = 1.0
_CYLINDERS = ("upper", "lower", "swing")


@dataclass(frozen=True)
class DesignEvaluation:
    """Objectives, constraints and physical measures of one design.

    Attributes:
        x: The design vector (n_var,), in the problem file's units.
        F: Objectives (peak_force_n [N], eta [-]), both finite.
        G: Constraint values (n_constraints,), <= 0 where met, finite.
        metrics: Physical measures by name (SI units; see :func:`evaluate_design`).
        violations: One sentence per violated constraint, naming the value and the limit.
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
        spec = GaitSpec(direction, step, lift, peak.swing_s, peak.stance_s, peak.load_n, _TEMPLATE_HEIGHT_M)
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
    cat = {name: np.concatenate([getattr(t, name) for t in parts]) for name in ("p", "v", "a", "f_ground")}
    for array in cat.values():
        array.setflags(write=False)
    return _Template(
        **cat,
        peak_slice=slice(0, n_peak),
        trot_slices=tuple(slices),
        trot_weights=tuple(weights),
        trot_specs=tuple(specs),
    )


def _cylinder_geometry(params: LegParameters) -> tuple[np.ndarray, np.ndarray]:
    """(crank arm r, pivot-to-base distance d) of the upper, lower and swing cylinders [m]."""
    g = params.geometry
    bx, bz = frame_points_in_plane(params)["B"]
    return np.array([g.l1, g.l5, g.l7]), np.array([math.hypot(bx, bz), g.l6, math.hypot(g.l9, g.l10)])


def stroke_transmission(params: LegParameters) -> np.ndarray:
    """The transmission cosine cos mu at both stroke ends of each cylinder, (3, 2) (rows: cylinders; columns: min, max).

    Rows are the upper, lower and swing cylinders; columns stroke_min and stroke_max.

    |cos mu| = 1 is a dead point; |cos mu| > 1 means the mechanism cannot assemble at that length
    (the dead point lies inside the stroke).
    """
    r, d = _cylinder_geometry(params)
    lengths = np.array([params.limits.stroke_min, params.limits.stroke_max])
    return (r[:, None] ** 2 + lengths[None, :] ** 2 - d[:, None] ** 2) / (2.0 * r[:, None] * lengths[None, :])


def _transmission_sines(pose) -> np.ndarray:
    """|sin mu| of the three cylinders at each sample of a pose, (N, 3).

    |sin mu| = |arm x rod| / (|arm| |rod|), written out per component (one pass over the columns,
    no temporaries of ``np.cross`` and ``np.linalg.norm``: a third of their time on a gait set).
    """
    pts = pose.points
    out = np.empty((len(pose.theta), 3))
    for j, (pivot, crank, base) in enumerate((("O", "A", "B"), ("O", "D", "C"), ("M", "K", "N"))):
        arm = pts[crank] - pts[pivot]
        rod = pts[base] - pts[crank]
        ax, ay, az = arm.T
        rx, ry, rz = rod.T
        cross_sq = (ay * rz - az * ry) ** 2 + (az * rx - ax * rz) ** 2 + (ax * ry - ay * rx) ** 2
        out[:, j] = np.sqrt(cross_sq / (np.einsum("ij,ij->i", arm, arm) * np.einsum("ij,ij->i", rod, rod)))
    return out


def workspace_extent(params: LegParameters, grid: int) -> tuple[float, float, float]:
    """(X extent, Z extent [m], reachable fraction) of a ``grid``^3 sampling of the stroke cube.

    Lengths at which a crank cannot assemble (a dead point inside the stroke) are left out.
    """
    lim = params.limits
    axis = np.linspace(lim.stroke_min, lim.stroke_max, grid)
    lengths = np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), axis=-1).reshape(-1, 3)
    r, d = _cylinder_geometry(params)
    # cosine of the angle at the crank pivot, |.| <= 1 where that cylinder length assembles
    cos_pivot = (d**2 + r**2 - lengths**2) / (2.0 * r * d)
    ok = (np.abs(cos_pivot) <= 1.0).all(axis=1)
    if not ok.any():
        return 0.0, 0.0, 0.0
    pose = forward_kinematics(lengths[ok], params, check=False)
    inside = within_limits(pose, params)
    if not inside.any():
        return 0.0, 0.0, 0.0
    foot = pose.foot[inside]
    span = foot.max(axis=0) - foot.min(axis=0)
    return float(span[0]), float(span[2]), float(inside.sum() / len(lengths))


def _infeasible_parameters(x: np.ndarray, message: str) -> DesignEvaluation:
    g = np.ones(len(CONSTRAINT_NAMES))
    return DesignEvaluation(
        x=x,
        F=np.array([PENALTY_FORCE_N, PENALTY_ETA]),
        G=g,
        metrics={},
        violations=(f"parameters: {message}",),
    )


def evaluate_design(problem: DesignProblem, x) -> DesignEvaluation:
    """Objectives, constraints and measures of design ``x`` (pure: same inputs, same outputs).

    Args:
        problem: The design problem.
        x: Design vector (n_var,), in the problem file's units (m, deg).

    Returns:
        The :class:`DesignEvaluation`. ``metrics`` holds: ``peak_force_n`` and
        ``peak_force_<cylinder>_n`` [N]; ``eta`` and ``eta_<i>`` per trot [-];
        ``min_hydraulic_margin`` [-]; ``min_stroke_distance_m`` [m] (negative: outside a stroke);
        ``min_angle_distance_deg`` [deg]; ``min_transmission_angle_deg`` over the whole strokes and
        ``gait_min_transmission_angle_deg`` along the gaits [deg]; ``workspace_x_extent_m``,
        ``workspace_z_extent_m`` [m]; ``evaluated_fraction`` (samples given forces) [-].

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
    c, lim = problem.constraints, params.limits
    violations: list[str] = []
    metrics: dict[str, float] = {}

    # Dead points over the whole stroke (closed form).
    cos_mu = stroke_transmission(params)
    worst_cos = float(np.abs(cos_mu).max())
    cos_limit = math.cos(math.radians(c.min_transmission_angle_deg))
    g_dead = (worst_cos - cos_limit) / (1.0 - cos_limit)
    metrics["min_transmission_angle_deg"] = math.degrees(math.acos(min(worst_cos, 1.0)))
    if g_dead > 0.0:
        j, end = np.unravel_index(int(np.argmax(np.abs(cos_mu))), cos_mu.shape)
        cylinder, stroke_end = _CYLINDERS[j], ("stroke_min", "stroke_max")[end]
        if worst_cos > 1.0 + 1e-12:
            what = (
                f"the {cylinder} cylinder's dead point lies inside its stroke (the crank cannot reach {stroke_end}: "
                f"|cos mu| = {worst_cos:.4f} > 1)"
            )
        elif worst_cos >= 1.0 - 1e-12:
            what = f"the {cylinder} cylinder reaches its dead point at {stroke_end} (|cos mu| = {worst_cos:.6f})"
        else:
            angle = metrics["min_transmission_angle_deg"]
            what = f"the {cylinder} cylinder's transmission angle at {stroke_end} is {angle:.2f} deg"
        violations.append(
            f"dead_point_transmission_angle: {what}; every transmission angle must be >= "
            f"{c.min_transmission_angle_deg:g} deg"
        )

    # Kinematics of every gait sample.
    tpl = _template(problem.peak_gaits, problem.trots)
    p = np.array(tpl.p)
    p[:, 2] += _TEMPLATE_HEIGHT_M - params.nominal_height
    n = len(p)
    in_reach = (np.linalg.norm(p, axis=1) < 4.0 * params.geometry.l) & (p[:, 2] < 0.0)
    ok = np.zeros(n, dtype=bool)
    if in_reach.any():
        pose = inverse_kinematics(p[in_reach], params, check=False)
        lengths = pose.lengths
        stroke_dist = np.minimum(lengths - lim.stroke_min, lim.stroke_max - lengths)
        angle_dist = np.minimum.reduce(
            [pose.theta - lim.theta_min, lim.theta_max - pose.theta, pose.phi - lim.phi_min, lim.phi_max - pose.phi]
        )
        bx, bz = frame_points_in_plane(params)["B"]
        mode = np.minimum(np.sin(pose.theta1 - math.atan2(bz, bx)), -np.sin(pose.theta5))
        sines = _transmission_sines(pose)
        inside = within_limits(pose, params) & (sines.min(axis=1) > DEAD_SINE)
        ok[in_reach] = inside
        min_stroke = float(stroke_dist.min())
        min_angle = float(angle_dist.min())
        min_mode = float(mode.min())
        metrics["gait_min_transmission_angle_deg"] = math.degrees(math.asin(min(float(sines.min()), 1.0)))
    else:
        min_stroke, min_angle, min_mode = -lim.stroke_max, -math.pi, -1.0
        metrics["gait_min_transmission_angle_deg"] = 0.0
    scale = max(c.stroke_margin_m, 1e-3)
    g_stroke = (c.stroke_margin_m - min_stroke) / scale
    g_joint = max(-min_angle / math.radians(1.0), -min_mode)
    if not in_reach.all():
        g_joint = max(g_joint, 1.0)
        violations.append(
            f"gait_joint_limits: {int((~in_reach).sum())} gait sample(s) beyond the pantograph's reach 4 l = "
            f"{4.0 * params.geometry.l:g} m"
        )
    metrics["min_stroke_distance_m"] = min_stroke
    metrics["min_angle_distance_deg"] = math.degrees(min_angle)
    if g_stroke > 0.0:
        violations.append(
            f"gait_stroke_margin: a gait sample's cylinder length is {min_stroke * 1e3:.2f} mm from a stroke end "
            f"(< {c.stroke_margin_m * 1e3:g} mm; stroke {lim.stroke_min:g}-{lim.stroke_max:g} m)"
        )
    if g_joint > 0.0 and in_reach.all():
        violations.append(
            f"gait_joint_limits: a gait sample is {math.degrees(min_angle):.3f} deg from a theta/phi limit or in the "
            f"wrong assembly mode (mode sine {min_mode:.4f}); both must be >= 0"
        )

    # Workspace extent.
    x_extent, z_extent, fraction = workspace_extent(params, c.workspace_grid)
    metrics.update(workspace_x_extent_m=x_extent, workspace_z_extent_m=z_extent, workspace_fraction=fraction)
    g_x = (c.workspace_x_extent_m - x_extent) / max(c.workspace_x_extent_m, 1e-3)
    g_z = (c.workspace_z_extent_m - z_extent) / max(c.workspace_z_extent_m, 1e-3)
    if g_x > 0.0:
        violations.append(f"workspace_x_extent: {x_extent * 1e3:.1f} mm < {c.workspace_x_extent_m * 1e3:g} mm")
    if g_z > 0.0:
        violations.append(f"workspace_z_extent: {z_extent * 1e3:.1f} mm < {c.workspace_z_extent_m * 1e3:g} mm")

    # Dynamics on every sample that can have forces, in one call.
    tau = np.zeros((n, 3))
    ldot = np.zeros((n, 3))
    if ok.any():
        result = get_model("hand", params).inverse_dynamics(p[ok], tpl.v[ok], tpl.a[ok], tpl.f_ground[ok])
        tau[ok], ldot[ok] = result.tau, result.ldot
    metrics["evaluated_fraction"] = float(ok.mean())
    peak_ok = ok[tpl.peak_slice]
    if peak_ok.any():
        peaks = np.abs(tau[tpl.peak_slice][peak_ok]).max(axis=0)
        peak = float(peaks.max())
    else:
        peaks, peak = np.full(3, PENALTY_FORCE_N), PENALTY_FORCE_N
    metrics["peak_force_n"] = peak
    for name, value in zip(_CYLINDERS, peaks, strict=True):
        metrics[f"peak_force_{name}_n"] = float(value)
    etas = []
    for i, (sl, w, trot) in enumerate(zip(tpl.trot_slices, tpl.trot_weights, tpl.trot_specs, strict=True)):
        if ok[sl].all():
            energy = LEGS * float(abs_integral(tau[sl] * ldot[sl], w).sum())
            eta = energy / (STANCE_LEGS_TROT * trot.load_n * trot.distance_m)
        else:
            eta = PENALTY_ETA
        metrics[f"eta_{i}"] = eta
        etas.append(eta)
    eta_mean = float(np.mean(etas))
    metrics["eta"] = eta_mean
    margin = float(force_margin(tau[ok], problem.cylinder).min()) if ok.any() else -1.0
    metrics["min_hydraulic_margin"] = margin
    g_hyd = c.min_hydraulic_margin - margin
    if g_hyd > 0.0:
        violations.append(
            f"hydraulic_margin: smallest force margin {margin:.4f} < {c.min_hydraulic_margin:g} "
            f"(supply {problem.cylinder.supply_pa / 1e6:g} MPa, bore {problem.cylinder.bore_m * 1e3:g} mm, "
            f"rod {problem.cylinder.rod_m * 1e3:g} mm)"
        )
    G = np.array([g_stroke, g_joint, g_dead, g_x, g_z, g_hyd])
    F = np.array([peak, eta_mean])
    return DesignEvaluation(x=x, F=F, G=G, metrics=metrics, violations=tuple(violations))
