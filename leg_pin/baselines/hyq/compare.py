"""HyQ's leg against the hybrid leg on the same gaits, and the comparison as a Markdown table.

HyQ's efforts are joint torques [N m], the hybrid leg's cylinder forces [N]: they are shown side by
side but not compared; power [W], energy [J] and the energy index eta are. The hybrid leg's forces
come from the dynamics registry (:func:`leg_pin.dynamics.get_model`, model "hand").
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from ...dynamics import get_model
from ...errors import LegPinError, WorkspaceError
from ...motion.gait import FootTrajectory, GaitSpec, gait_trajectory
from .gait import (
    TROT_LEGS,
    TROT_WEIGHT_N,
    ActuatorSummary,
    actuator_summary,
    energy_sweep_specs,
    gait_dynamics,
    hyq_spec,
    max_step,
)
from .leg import HyQLeg, load_hyq_leg

#: Names of the hybrid leg's actuators, in the order of ``leg_pin.dynamics.CYLINDERS`` (upper AB,
#: lower CD, swing KN).
ACTUATORS_HYBRID = ("cylinder_upper", "cylinder_lower", "cylinder_swing")


def hybrid_actuators(traj: FootTrajectory) -> tuple[np.ndarray, np.ndarray]:
    """The hybrid leg's cylinder forces and rates along a foot trajectory (registry's "hand" model).

    Args:
        traj: Foot trajectory in the hybrid leg's hip frame.

    Returns:
        (tau [N], l_dot [m/s]), each (N, 3), cylinders (upper AB, lower CD, swing KN).
    """
    result = get_model("hand").inverse_dynamics(traj.p, traj.v, traj.a, traj.f_ground)
    return result.tau, result.ldot


@dataclass(frozen=True)
class ComparisonRow:
    """One gait case, HyQ's leg and the hybrid leg side by side.

    Attributes:
        spec: The hybrid leg's gait (HyQ's is the same with ``height_m = hyq_height_m``).
        hyq_height_m: HyQ's nominal depth below the HAA joint [m].
        hybrid: Hybrid leg's summary (cylinder forces [N]), or None if it could not walk the gait.
        hybrid_error: Why not (the limit it breaks), else None.
        hyq: HyQ's summary (joint torques [N m]), or None if out of reach.
        hyq_error: Why not (time, point and limit), else None.
        hyq_max_step_m: HyQ's longest step with this gait's lift and height [m] (when out of reach),
            else None.
    """

    spec: GaitSpec
    hyq_height_m: float
    hybrid: ActuatorSummary | None
    hybrid_error: str | None
    hyq: ActuatorSummary | None
    hyq_error: str | None
    hyq_max_step_m: float | None = None


def compare_with_hybrid(
    specs: Iterable[GaitSpec] | None = None,
    *,
    samples: int = 2001,
    hyq: HyQLeg | None = None,
    hybrid: Callable[[FootTrajectory], tuple[np.ndarray, np.ndarray]]
    | Sequence[tuple[np.ndarray, np.ndarray]]
    | None = None,
    legs: int = TROT_LEGS,
    weight_n: float = TROT_WEIGHT_N,
    signed: bool = False,
) -> list[ComparisonRow]:
    """HyQ's leg and the hybrid leg on the same gaits: peak efforts, peak powers, energy and eta.

    Each case runs on its own: a gait one leg cannot walk is reported in that row (the limit named)
    and the others still complete. HyQ walks each gait centred on its own nominal point
    (:func:`hyq_spec`); the hybrid leg walks it as given.

    Args:
        specs: Gaits of the hybrid leg (GaitSpec, the height being the hybrid leg's); None for the
            sweeps of :func:`energy_sweep_specs` (straight then lateral).
        samples: Samples per period (both ends included).
        hyq: The HyQ leg (default: ``load_hyq_leg()``, the left front leg).
        hybrid: The hybrid leg's actuators: a function of the foot trajectory returning (tau [N],
            l_dot [m/s]) (default :func:`hybrid_actuators`), or a sequence of such pairs, one per
            spec, sampled on ``gait_trajectory(spec, samples)``.
        legs: Number of identical legs in PE.
        weight_n: m g [N].
        signed: Signed integrand for PE instead of |effort x rate|.

    Returns:
        One :class:`ComparisonRow` per spec, in order.
    """
    if specs is None:
        sweeps = energy_sweep_specs()
        specs = sweeps["straight"] + sweeps["lateral"]
    specs = list(specs)
    hyq = hyq or load_hyq_leg()
    if hybrid is None:
        hybrid = hybrid_actuators
    if not callable(hybrid) and len(hybrid) != len(specs):
        raise LegPinError(
            f"compare_with_hybrid: {len(hybrid)} hybrid results for {len(specs)} gaits"
        )
    common = {"legs": legs, "weight_n": weight_n, "signed": signed}
    rows = []
    for k, spec in enumerate(specs):
        traj = gait_trajectory(spec, samples)
        hybrid_summary, hybrid_error = _hybrid_case(
            spec, traj, hybrid if callable(hybrid) else hybrid[k], common
        )
        hyq_summary, hyq_error, reach = _hyq_case(hyq, spec, samples, common)
        rows.append(
            ComparisonRow(
                spec,
                hyq.nominal_height_m,
                hybrid_summary,
                hybrid_error,
                hyq_summary,
                hyq_error,
                reach,
            )
        )
    return rows


def _hybrid_case(
    spec: GaitSpec,
    traj: FootTrajectory,
    hybrid: Callable[[FootTrajectory], tuple[np.ndarray, np.ndarray]]
    | tuple[np.ndarray, np.ndarray],
    common: dict,
) -> tuple[ActuatorSummary | None, str | None]:
    """The hybrid leg on one gait: its actuator summary, or why it cannot walk it.

    Args:
        spec: The gait.
        traj: Its foot trajectory, sampled on the comparison's grid.
        hybrid: The actuator function, or this gait's precomputed (tau [N], l_dot [m/s]).
        common: legs, weight_n and signed of :func:`actuator_summary`.

    Returns:
        (summary, None), or (None, "ErrorType: message").
    """
    try:
        tau, ldot = hybrid(traj) if callable(hybrid) else hybrid
        summary = actuator_summary(
            traj.t,
            tau,
            ldot,
            distance_m=spec.step_m,
            names=ACTUATORS_HYBRID,
            effort_unit="N",
            rate_unit="m/s",
            **common,
        )
    except (LegPinError, ImportError) as exc:
        return None, f"{type(exc).__name__}: {exc}"
    return summary, None


def _hyq_case(
    hyq: HyQLeg, spec: GaitSpec, samples: int, common: dict
) -> tuple[ActuatorSummary | None, str | None, float | None]:
    """HyQ's leg on one gait, centred on its own nominal point.

    Gives its summary, or why not and its longest step.

    Args:
        hyq: The HyQ leg.
        spec: The hybrid leg's gait (:func:`hyq_spec` recentres it).
        samples: Samples per period.
        common: legs, weight_n and signed of :func:`actuator_summary`.

    Returns:
        (summary, None, None), or (None, "ErrorType: message", longest step [m] if out of reach else
        None).
    """
    try:
        run = gait_dynamics(hyq, hyq_spec(hyq, spec), samples)
        summary = actuator_summary(
            run.trajectory.t,
            run.tau,
            run.motion.qd,
            distance_m=spec.step_m,
            names=hyq.joint_names,
            effort_unit="N m",
            rate_unit="rad/s",
            effort_limit=hyq.effort_limit_nm,
            rate_limit=hyq.velocity_limit_rad_s,
            **common,
        )
    except LegPinError as exc:
        reach = None
        if isinstance(exc, WorkspaceError):
            try:
                reach = max_step(hyq, hyq_spec(hyq, spec))[0]
            except WorkspaceError:
                reach = 0.0
        return None, f"{type(exc).__name__}: {exc}", reach
    return summary, None, None


def _triple(values, fmt: str = "{:.0f}") -> str:
    return " / ".join(fmt.format(v) for v in values)


def comparison_markdown(rows: Sequence[ComparisonRow]) -> str:
    """Markdown table of :func:`compare_with_hybrid` rows, with the notes needed to read it.

    Args:
        rows: Comparison rows.

    Returns:
        The table (GitHub Markdown) followed by notes on units and comparability.
    """
    head = (
        "| gait | step [m] | lift [m] | hybrid peak cylinder force [N] (upper / lower / swing) "
        "| HyQ peak joint torque [N m] (HAA / HFE / KFE) "
        "| hybrid peak power [W] (per cylinder; total) "
        "| HyQ peak power [W] (per joint; total) | PE hybrid / HyQ [J] | eta hybrid | eta HyQ |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n"
    )
    lines = []
    over_limit = False
    for row in rows:
        s, b, h = row.spec, row.hybrid, row.hyq
        if b is not None:
            b_force, b_power, b_eta = (
                _triple(b.peak_effort),
                f"{_triple(b.peak_power_w)}; {b.peak_total_power_w:.0f}",
                f"{b.eta:.4f}",
            )
        else:
            b_force = b_power = b_eta = (
                "not walkable: " + (row.hybrid_error or "").split(": ", 1)[-1][:120]
            )
        if h is not None:
            marks = [
                f"{v:.0f}" + ("*" if h.effort_limit is not None and v > h.effort_limit[j] else "")
                for j, v in enumerate(h.peak_effort)
            ]
            over_limit |= any(m.endswith("*") for m in marks)
            h_torque, h_power, h_eta = (
                " / ".join(marks),
                f"{_triple(h.peak_power_w)}; {h.peak_total_power_w:.0f}",
                f"{h.eta:.4f}",
            )
        else:
            limit = (
                f" (HyQ's longest step here: {row.hyq_max_step_m:.3f} m)"
                if row.hyq_max_step_m is not None
                else ""
            )
            h_torque = h_power = h_eta = "out of reach" + limit
        energy = f"{b.energy_j:.1f}" if b is not None else "-"
        energy += " / " + (f"{h.energy_j:.1f}" if h is not None else "-")
        lines.append(
            f"| {s.direction} | {s.step_m:g} | {s.lift_m:g} | {b_force} | {h_torque} "
            f"| {b_power} | {h_power} "
            f"| {energy} | {b_eta} | {h_eta} |"
        )
    first = rows[0] if rows else None
    notes = [
        "",
        "Cylinder forces [N] and joint torques [N m] are different quantities and are not "
        "compared; power [W], "
        "energy PE [J] and eta are.",
    ]
    if first is not None:
        ref = first.hyq or first.hybrid
        legs, weight = (ref.legs, ref.weight_n) if ref is not None else (TROT_LEGS, TROT_WEIGHT_N)
        notes.append(
            f"PE = {legs} legs x integral over one period of sum_j |effort_j x rate_j| dt; "
            f"eta = PE / (m g L1), m g = {weight:g} N, L1 = step. "
            f"Hybrid leg centred {first.spec.height_m:g} m below its hip, "
            f"HyQ {first.hyq_height_m:.3f} m below its HAA joint; "
            f"stance load {first.spec.load_n:g} N on both."
        )
    if over_limit:
        notes.append(
            "* above the URDF effort limit of HyQ's joint (150 N m): "
            "the load exceeds what HyQ is rated for."
        )
    return head + "\n".join(lines) + "\n" + "\n".join(notes) + "\n"
