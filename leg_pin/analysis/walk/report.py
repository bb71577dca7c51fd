"""What the walk shows: targets, peak cylinder forces, energy index beside the quasi-static trot.

Energy index (paper eq. 107-108) of the simulated walk: PE = sum over the twelve cylinders of the
integral of |tau l_dot| over the measured walk (hydraulic cylinders do not recover energy),
eta = PE / (m g L1) with L1 the distance the trunk actually travelled over the same time (per
period: both scale alike). Beside it, the quasi-static whole-robot inverse dynamics of the same trot
(:func:`leg_pin.analysis.quadruped.trunk.trot_dynamics`, trunk carried without slipping, L1 = 2
lambda per period, the distance that trot travels) — the numbers ``leg-pin quadruped`` reports.

A figure the record cannot give (:mod:`.metrics`: a fall in the start-up, a walk too short for it)
is None in the summary and "not measured" in the text, never NaN; its target is neither met nor
missed.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..._util.atomic import save_figure, write_atomic
from ...control.stance_qp import QPSettings
from ...model.description import ACTUATED_JOINTS
from ...model.quadruped_description import LEG_NAMES
from ...motion.gait import DIRECTIONS
from ...sim.servo_trot import TrotResult
from ...sim.walk import PUSH_RECOVERY_S, RECORD_HZ, START_S, WalkResult
from .hydraulic_report import HydraulicFigures, hydraulic_figures
from .metrics import (
    COMMAND_SETTLE_S,
    COMMAND_SPEED_TOLERANCE,
    COMMAND_YAW_RATE_TOLERANCE,
    CONTACT_THRESHOLD_N,
    EARLY_TOUCHDOWN_S,
    IMPACT_S,
    PUSH_SPEED_TOLERANCE,
    WalkMetrics,
    walk_metrics,
)

#: Frames per second of the viewer page.
VIEWER_FPS = 25.0
#: Cylinder names of the CSV columns.
CYLINDER_NAMES = tuple(c.split("_")[-1] for c in ACTUATED_JOINTS)
#: What the text says for a figure the record cannot give.
NOT_MEASURED = "not measured"
#: The text's word for a target met, missed, not measured.
VERDICT = {True: "met", False: "MISSED", None: NOT_MEASURED}


@dataclass(frozen=True)
class WalkReport:
    """A walk measured against its targets and set beside the quasi-static trot.

    Attributes:
        result: The simulated walk.
        metrics: Its targets.
        eta: Energy index of the walk (|tau l_dot|, L1 travelled; None: not measured).
        eta_quasi_static: The quasi-static trot's (None when not computed).
        peak_quasi_static_n: Its peak |tau| per leg and cylinder, (4, 3) [N] (None when not
            computed).
        hydraulics: What the supply delivered (None: ideal actuation, or nothing measured).
    """

    result: WalkResult
    metrics: WalkMetrics
    eta: float | None
    eta_quasi_static: float | None
    peak_quasi_static_n: np.ndarray | None
    hydraulics: HydraulicFigures | None = None

    def as_trot_result(self, fps: float = VIEWER_FPS) -> TrotResult:
        """The walk as a MuJoCo trot of :mod:`leg_pin.sim.servo_trot` at ``fps``.

        For that module's viewer page.

        Args:
            fps: Frames per second kept [1/s].
        """
        r = self.result
        dt = float(np.median(np.diff(r.t))) if r.t.size > 1 else 1.0 / RECORD_HZ
        every = max(1, round(1.0 / (fps * dt)))
        k = slice(None, None, every)
        peaks = (
            self.peak_quasi_static_n
            if self.peak_quasi_static_n is not None
            else np.full((4, 3), np.nan)
        )
        return TrotResult(
            trot=r.spec.trot,
            t=r.t[k],
            trunk_position_m=r.trunk_position_m[k],
            trunk_rpy_rad=r.trunk_rpy_rad[k],
            foot_position_m=r.foot_position_m[k],
            contact_force_n=r.contact_force_n[k],
            stance=r.stance[k],
            tau=r.tau_n[k],
            qpos=r.qpos[k],
            peak_inverse_dynamics_n=peaks,
            wall_s=r.wall_s,
        )


def energy_index(result: WalkResult, weight_n: float) -> float | None:
    """Energy index eta = PE / (m g L1) of the measured walk.

    PE from the cylinder forces acting on the robot: the controller's under ideal actuation, the
    ones MuJoCo applied under hydraulic actuation.

    Args:
        result: The simulated walk.
        weight_n: m g [N].

    Returns:
        eta; None when not measured: fewer than two samples after the start-up, or no distance
        travelled.
    """
    w = result.t >= START_S - 1e-9
    t = result.t[w]
    if t.size < 2:
        return None
    # under hydraulic actuation, the forces MuJoCo applied (the controller's are references)
    tau = result.tau_n if result.hydraulics is None else result.hydraulics.force_n
    power = np.abs(tau[w] * result.rates_m_s[w]).sum(axis=(1, 2))
    pe = float(np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(t)))
    axis = DIRECTIONS[result.spec.trot.direction]
    distance = float(
        abs(result.trunk_position_m[w][-1, axis] - result.trunk_position_m[w][0, axis])
    )
    return pe / (weight_n * distance) if distance > 0 else None


def walk_report(result: WalkResult, quasi_static: bool = True) -> WalkReport:
    """Measure the walk and run the quasi-static trot beside it.

    Args:
        result: The simulated walk.
        quasi_static: Also run the whole-robot inverse dynamics of the same trot.
    """
    params = result.params  # the robot that walked
    eta_qs, peak_qs = None, None
    if quasi_static:
        from ...model.quadruped import quadruped_from_parameters
        from ...quadruped.dynamics import QuadrupedDynamics
        from ..quadruped.trunk import trot_dynamics

        qs = trot_dynamics(result.spec.trot, QuadrupedDynamics(quadruped_from_parameters(params)))
        eta_qs = float(qs.leg_abs_J.sum() / (params.robot_weight * qs.distance_per_period_m))
        peak_qs = np.asarray(qs.peak_tau_n)
    weight = params.total_mass * params.leg.gravity
    return WalkReport(
        result,
        walk_metrics(result),
        energy_index(result, weight),
        eta_qs,
        peak_qs,
        hydraulic_figures(result, weight),
    )


def report_summary(report: WalkReport) -> dict[str, Any]:
    """The report as a JSON-ready dictionary (SI units).

    None: not measured, see the module docstring.
    """
    r, m = report.result, report.metrics
    s = r.spec
    peaks = m.peak_tau_n
    return {
        "trot": {
            "direction": s.trot.direction,
            "step_m": s.trot.step_m,
            "lift_m": s.trot.lift_m,
            "period_s": s.trot.period_s,
        },
        "duration_s": s.duration_s,
        "actuation": s.actuation,
        "model": s.model,
        "terrain": str(s.terrain),
        "state": s.state,
        "command": None if s.command is None else str(s.command),
        "change": None if s.change.neutral else s.change.describe(),
        "start_up_s": START_S,
        "push": None
        if s.push is None
        else {
            "force_n": s.push.force_n,
            "duration_s": s.push.duration_s,
            "start_s": s.push.start_s,
            "impulse_n_s": s.push.impulse_n_s,
            "direction_deg": s.push.direction_deg,
        },
        "fell_at_s": r.fell_at_s,
        "fell_during_start_up": None if r.fell_at_s is None else r.fell_at_s < START_S,
        "fall_reason": r.fall_reason,
        "measured_s": m.duration_s,
        "mean_speed_m_s": m.mean_speed_m_s,
        "commanded_speed_m_s": m.commanded_speed_m_s,
        "speed_error": m.speed_error,
        "max_roll_deg": m.max_roll_deg,
        "max_pitch_deg": m.max_pitch_deg,
        "height_error_m": m.height_error_m,
        "max_slip_m": m.max_slip_m,
        **_contact_summary(m),
        "peak_tau_n": None
        if peaks is None
        else {
            leg: dict(zip(CYLINDER_NAMES, peaks[k].tolist(), strict=True))
            for k, leg in enumerate(LEG_NAMES)
        },
        "saturated_fraction": m.saturated_fraction,
        "qp_cap_fraction": m.qp_cap_fraction,
        "edge_stances": m.edge_stances,
        "edge_slip_m": m.edge_slip_m,
        "recovered_speed_m_s": m.recovered_speed_m_s,
        "qp_solves": r.qp_solves,
        "qp_fallbacks": r.qp_fallbacks,
        "eta": report.eta,
        "eta_quasi_static": report.eta_quasi_static,
        "peak_quasi_static_n": None
        if report.peak_quasi_static_n is None
        else float(report.peak_quasi_static_n.max()),
        "hydraulics": None if report.hydraulics is None else report.hydraulics.summary(),
        "loop_gap_max_m": r.loop_gap_max_m,
        "control_step_us": 1e6 * r.control_s / max(r.control_steps, 1),
        "wall_s": r.wall_s,
        "simulation_s": r.simulation_s,
        "checks": m.checks(),
        "not_measured": m.not_measured,
        "met": m.met,
    }


def _contact_summary(m: WalkMetrics) -> dict[str, Any]:
    """The summary's entries of the physical stances (None: not measured)."""
    return {
        "max_slip_at": None
        if m.max_slip_at is None
        else {"leg": m.max_slip_at[0], "touchdown_s": m.max_slip_at[1]},
        "max_foot_travel_m": m.max_foot_travel_m,
        "flagged_slip_m": m.flagged_slip_m,
        "touchdown_slide_m": m.touchdown_slide_m,
        "contact": {
            "threshold_n": CONTACT_THRESHOLD_N,
            "impact_s": IMPACT_S,
            "stances": m.contact_stances,
            "early_touchdowns": m.early_touchdowns,
            "early_touchdown_lead_s": m.early_touchdown_lead_s,
            "early_touchdown_force_n": m.early_touchdown_force_n,
        },
    }


def _fall_line(result: WalkResult) -> list[str]:
    """The fall, when and why (in the start-up or how far into the measured walk)."""
    t = result.fell_at_s
    if t is None:
        return []
    if t < START_S:
        when = f"during the start-up (the measured walk begins at {START_S:g} s: nothing measured)"
    else:
        when = f"{t - START_S:.3f} s into the measured walk"
    return [f"  FELL at t = {t:.3f} s, {when}: {result.fall_reason}"]


def _target_line(label: str, figure: str | None, target: str, verdict: bool | None) -> str:
    """``label: figure (target ...): verdict``, or ``label: not measured (target ...)``.

    The second form is used without a figure.
    """
    if figure is None:
        return f"  {label}: {NOT_MEASURED} (target {target})"
    return f"  {label}: {figure} (target {target}): {VERDICT[verdict]}"


def _mm(value_m: float | None) -> str | None:
    """A length in mm as text (None: not measured)."""
    return None if value_m is None else f"{1e3 * value_m:.2f} mm"


def _figures(m: WalkMetrics) -> dict[str, str | None]:
    """Target name -> its measured figure as text (None: not measured)."""
    out: dict[str, str | None] = dict.fromkeys(m.checks())
    if m.mean_speed_m_s is not None and m.speed_error is not None:
        out["speed"] = (
            f"{m.mean_speed_m_s:.4f} m/s vs commanded {m.commanded_speed_m_s:.4f} m/s, "
            f"{100 * m.speed_error:.2f} % off"
        )
    if m.max_roll_deg is not None and m.max_pitch_deg is not None:
        out["attitude"] = (
            f"|roll| <= {m.max_roll_deg:.3f} deg, |pitch| <= {m.max_pitch_deg:.3f} deg"
        )
    if m.height_error_m is not None:
        out["height"] = f"within {_mm(m.height_error_m)} of nominal"
    if m.max_slip_m is not None:
        where = (
            ""
            if m.max_slip_at is None
            else " ({}, touchdown at t = {:.3f} s)".format(*m.max_slip_at)
        )
        out["slip"] = f"<= {_mm(m.max_slip_m)}{where}"
    if m.saturated_fraction is not None:
        peak = NOT_MEASURED if m.peak_tau_n is None else f"{m.peak_tau_n.max():.0f} N"
        out["forces"] = (
            f"at the hydraulic limit {100 * m.saturated_fraction:.3f} % of the time, peak {peak}"
        )
    if m.recovered_speed_m_s is not None and m.recovery_error is not None:
        out["push recovery"] = (
            f"{m.recovered_speed_m_s:.4f} m/s, {100 * m.recovery_error:.2f} % off"
        )
    if m.command_errors:
        out["command"] = "; ".join(
            f"from {t:g} s: velocity {100 * e:.1f} % off, yaw rate {w:.3f} rad/s off"
            for t, e, w in m.command_errors
        )
    return out


def _target_lines(m: WalkMetrics) -> list[str]:
    """One line per target of the gait class: figure (or "not measured"), target, verdict."""
    speed, tilt, height, slip, sat = m.targets
    rows = {
        "speed": ("mean speed", f"<= {100 * speed:g} %"),
        "attitude": ("attitude", f"<= {tilt:g} deg"),
        "height": ("trunk height", f"{1e3 * height:g} mm"),
        "slip": (
            f"stance-foot slip (contact point, physical contact from {1e3 * IMPACT_S:g} ms "
            "after touchdown to lift-off)",
            f"{1e3 * slip:g} mm",
        ),
        "forces": ("cylinder forces", f"<= {100 * sat:g} % of the time at the limit"),
        "push recovery": (
            f"speed over the period ending {PUSH_RECOVERY_S:g} s after the push",
            f"<= {100 * PUSH_SPEED_TOLERANCE:g} % off",
        ),
        "command": (
            f"velocity command, each change's mean from {COMMAND_SETTLE_S:g} s after it "
            "(of max(|v_cmd|, 0.1 m/s))",
            f"<= {100 * COMMAND_SPEED_TOLERANCE:g} %, yaw rate <= "
            f"{COMMAND_YAW_RATE_TOLERANCE:g} rad/s",
        ),
    }
    figures, checks = _figures(m), m.checks()
    lines = []
    for name, (label, target) in rows.items():
        if name in checks:
            lines.append(_target_line(label, figures[name], target, checks[name]))
        if name == "slip":
            lines[-1] += (
                "; foot centre travel, rolling included: "
                f"{_mm(m.max_foot_travel_m) or NOT_MEASURED}"
            )
            lines += _contact_lines(m)
        if name == "forces":
            cap = m.qp_cap_fraction
            lines.append(
                f"  stance cylinders at the QP's cap ({100 * QPSettings().tau_margin:g} % of the "
                "hydraulic range; reported, not a target): "
                + (
                    NOT_MEASURED
                    if cap is None
                    else f"{100 * cap:.3f} % of the samples x stance cylinders"
                )
            )
    return lines


def _contact_lines(m: WalkMetrics) -> list[str]:
    """The physical stances: touchdown slide, the former slip measure, early touchdowns."""
    impact, former = _mm(m.touchdown_slide_m), _mm(m.flagged_slip_m)
    stances = f"  touchdowns (ground force > {CONTACT_THRESHOLD_N:g} N, bounces included): "
    if m.contact_stances is None or m.early_touchdowns is None:
        stances += NOT_MEASURED
    else:
        stances += (
            f"{m.contact_stances}, {m.early_touchdowns} early touchdowns (in contact, flagged "
            f"swing > {1e3 * EARLY_TOUCHDOWN_S:g} ms)"
        )
        if m.early_touchdown_lead_s is not None and m.early_touchdown_force_n is not None:
            stances += (
                f", mean lead {1e3 * m.early_touchdown_lead_s:.1f} ms, carrying up to "
                f"{m.early_touchdown_force_n:.0f} N"
            )
    lines = [
        f"  not judged: contact-point travel over the first {1e3 * IMPACT_S:g} ms of a stance "
        f"(the impact) {impact or NOT_MEASURED}; over the middle 80 % of the controller's "
        f"stance flags (the former measure) {former or NOT_MEASURED}",
        stances,
    ]
    if m.edge_stances:
        where = (
            ""
            if m.edge_slip_at is None
            else " ({}, touchdown at t = {:.3f} s)".format(*m.edge_slip_at)
        )
        lines.append(
            f"  stances at an edge of the ground (a kerb's, a tile's side; not judged): "
            f"{m.edge_stances}, their slip <= {_mm(m.edge_slip_m) or NOT_MEASURED}{where}"
        )
    return lines


def _force_lines(report: WalkReport) -> list[str]:
    """Peak |tau| per leg and cylinder and eta, beside the quasi-static trot's."""
    m, qs = report.metrics, report.peak_quasi_static_n
    lines = [
        "  peak |tau| [N], walk vs quasi-static whole-robot inverse dynamics of the same trot:"
    ]
    for k, leg in enumerate(LEG_NAMES):
        cells = ", ".join(
            c
            + (f" {NOT_MEASURED:>8}" if m.peak_tau_n is None else f" {m.peak_tau_n[k, j]:8.1f}")
            + ("" if qs is None else f" vs {qs[k, j]:8.1f}")
            for j, c in enumerate(CYLINDER_NAMES)
        )
        lines.append(f"    {leg}: {cells}")
    eta = NOT_MEASURED if report.eta is None else f"{report.eta:.4f}"
    eta_qs = (
        "" if report.eta_quasi_static is None else f" vs quasi-static {report.eta_quasi_static:.4f}"
    )
    lines.append(f"  energy index eta (|tau l_dot|, L1 travelled) {eta}{eta_qs}")
    return lines


def report_text(report: WalkReport) -> str:
    """The report as text: targets, forces and energy beside the quasi-static trot.

    Each target is met, missed or not measured.
    """
    r, m = report.result, report.metrics
    s = r.spec
    lines = [
        f"walk in MuJoCo: {s.trot.direction}, step {s.trot.step_m:g} m, lift {s.trot.lift_m:g} m, "
        f"period {s.trot.period_s:g} s; start-up {START_S:g} s, then {m.duration_s:.2f} s measured "
        f"(wall {r.wall_s:.1f} s, {r.simulation_s:.1f} s of it outside the controller)"
        + ("" if s.model == "precise" else f"; model {s.model}")
        + ("; hydraulic actuation" if s.actuation == "hydraulic" else ""),
        f"  ground {s.terrain}; the controller reads "
        + (
            "its sensors through its state estimator"
            if s.state == "estimated"
            else "the exact state"
        ),
    ]
    if s.command is not None:
        lines.append(f"  velocity command (T:VX:VY:WZ from the measured walk's start): {s.command}")
    if not s.change.neutral:
        lines.append(f"  the robot walked differs from the modelled one: {s.change.describe()}")
    for w in s.wrenches.wrenches:
        lines.append(
            f"  wrench: {tuple(w.force_n)} N at {tuple(w.point_m)} m (trunk frame) for "
            f"{w.duration_s:g} s at {w.start_s:g} s"
        )
    if s.push is not None:
        lines.append(
            f"  push: {s.push.force_n:g} N at {s.push.direction_deg:g} deg from the walking "
            f"direction for {s.push.duration_s:g} s at {s.push.start_s:g} s "
            f"({s.push.impulse_n_s:g} N s)"
        )
    lines += _fall_line(r) + _target_lines(m)
    lines += [
        f"  QP: {r.qp_solves} solved, {r.qp_fallbacks} fallbacks (static share)",
        "  loops: largest gap "
        + (NOT_MEASURED if r.loop_gap_max_m is None else f"{1e3 * r.loop_gap_max_m:.4f} mm"),
        f"  control step {1e6 * r.control_s / max(r.control_steps, 1):.0f} us (mean of "
        f"{r.control_steps})",
    ]
    lines += _force_lines(report)
    if report.hydraulics is not None:
        lines += report.hydraulics.lines()
    verdict = "all met" if m.met else ""
    if m.missed:
        verdict = "missed: " + ", ".join(m.missed)
    if m.not_measured:
        verdict += ("; " if verdict else "") + "not measured: " + ", ".join(m.not_measured)
    lines.append(f"  targets: {verdict}")
    return "\n".join(lines)


def csv_text(result: WalkResult) -> str:
    """The recorded walk as CSV (SI units).

    Contact forces as MuJoCo computed them, for the record.
    """
    cols = [
        "t",
        "trunk_x",
        "trunk_y",
        "trunk_z",
        "trunk_roll",
        "trunk_pitch",
        "trunk_yaw",
        "trunk_vx",
        "trunk_vy",
        "trunk_vz",
        "trunk_wx",
        "trunk_wy",
        "trunk_wz",
    ]
    parts = [
        result.t[:, None],
        result.trunk_position_m,
        result.trunk_rpy_rad,
        result.trunk_velocity_m_s,
        result.trunk_angular_velocity_rad_s,
    ]
    for k, leg in enumerate(LEG_NAMES):
        cols += (
            [f"foot_{leg}_{a}" for a in "xyz"]
            + [f"contact_{leg}_f{a}" for a in "xyz"]
            + [f"stance_{leg}"]
        )
        parts += [
            result.foot_position_m[:, k],
            result.contact_force_n[:, k],
            result.stance[:, k, None].astype(float),
        ]
    for k, leg in enumerate(LEG_NAMES):
        for j, c in enumerate(CYLINDER_NAMES):
            cols += [f"length_{leg}_{c}", f"rate_{leg}_{c}", f"tau_{leg}_{c}", f"power_{leg}_{c}"]
            l, v, f = result.lengths_m[:, k, j], result.rates_m_s[:, k, j], result.tau_n[:, k, j]
            parts.append(np.stack([l, v, f, f * v], axis=1))
    if result.hydraulics is not None:
        cols, parts = _hydraulic_columns(result, cols, parts)
    table = np.concatenate(parts, axis=1)
    rows = [",".join(cols)] + [",".join(f"{x:.9g}" for x in row) for row in table]
    return "\n".join(rows) + "\n"


def _hydraulic_columns(
    result: WalkResult, cols: list[str], parts: list[np.ndarray]
) -> tuple[list[str], list[np.ndarray]]:
    """The hydraulic columns appended, per leg and cylinder.

    Chamber pressures [Pa], spool [-], supply flow [m^3/s] and the force MuJoCo applied [N].
    """
    h = result.hydraulics
    assert h is not None
    for k, leg in enumerate(LEG_NAMES):
        for j, c in enumerate(CYLINDER_NAMES):
            cols = cols + [
                f"p_cap_{leg}_{c}",
                f"p_ann_{leg}_{c}",
                f"valve_{leg}_{c}",
                f"q_supply_{leg}_{c}",
                f"force_{leg}_{c}",
            ]
            columns = (
                h.pressures_pa[:, 0, k, j],
                h.pressures_pa[:, 1, k, j],
                h.spool[:, k, j],
                h.supply_flow_m3_s[:, k, j],
                h.force_n[:, k, j],
            )
            parts = parts + [np.stack(columns, axis=1)]
    return cols, parts


def write_walk_csv(
    result: WalkResult,
    path: Path,
    *,
    interrupted_at_s: float | None = None,
    interrupted_by: str = "Ctrl-C",
) -> Path:
    """Write the walk's time series (:func:`csv_text`; not a gait CSV) atomically.

    The file opens with comment lines, then :func:`csv_text`'s header and rows, unchanged:

    * for a walk stopped from outside, ``# interrupted at t = 3.420 s (Ctrl-C): the walk stopped
      before its end`` (the rows are every sample up to then);
    * always ``# units: s,m,m,m,rad,...``, each column's unit in column order, as the gait CSV's
      (:data:`leg_pin.motion.trajectory_csv.UNITS_LINE`): ``t`` s; trunk position and feet m,
      roll / pitch / yaw rad, trunk velocity m/s (world), angular velocity rad/s (trunk axes);
      contact forces N; ``stance_*`` 1 (a flag, 0 or 1); cylinder ``length_*`` m, ``rate_*`` m/s,
      ``tau_*`` N, ``power_*`` W; under hydraulic actuation chamber pressures ``p_cap_*``,
      ``p_ann_*`` Pa, ``valve_*`` 1 (spool, -1..1), ``q_supply_*`` m^3/s, ``force_*`` N.

    ``pandas.read_csv(path, comment="#")`` and ``numpy.loadtxt(path, delimiter=",", skiprows=...)``
    skip them.

    Args:
        result: The simulated walk (whole, up to a fall, or up to an interruption).
        path: Destination CSV; its folder must exist.
        interrupted_at_s: The simulated time the walk was stopped at [s] (None: it was not).
        interrupted_by: What stopped it (``"Ctrl-C"``, ``"SIGTERM"``), for the comment line.

    Returns:
        ``path``.

    Raises:
        OutputPathError: The destination cannot be written.
    """
    trunk = {"x": "m", "y": "m", "z": "m", "roll": "rad", "pitch": "rad", "yaw": "rad"}
    trunk.update({f"{q}{a}": u for q, u in (("v", "m/s"), ("w", "rad/s")) for a in "xyz"})
    exact = {"t": "s", **{f"trunk_{name}": unit for name, unit in trunk.items()}}
    prefixes = (
        ("foot_", "m"),
        ("contact_", "N"),
        ("stance_", "1"),
        ("length_", "m"),
        ("rate_", "m/s"),
        ("tau_", "N"),
        ("power_", "W"),
        ("p_cap_", "Pa"),
        ("p_ann_", "Pa"),
        ("valve_", "1"),
        ("q_supply_", "m^3/s"),
        ("force_", "N"),
    )
    text = csv_text(result)
    header = text.split("\n", 1)[0].split(",")
    found = [
        exact.get(c, next((u for prefix, u in prefixes if c.startswith(prefix)), None))
        for c in header
    ]
    if None in found:  # a bug: a column csv_text gained without a unit here
        raise RuntimeError(f"walk CSV column {header[found.index(None)]!r} has no unit")
    lines = [f"# units: {','.join(u for u in found if u is not None)}"]
    if interrupted_at_s is not None:
        lines.insert(
            0,
            f"# interrupted at t = {interrupted_at_s:.3f} s ({interrupted_by}): "
            "the walk stopped before its end",
        )
    write_atomic(path, "\n".join(lines) + "\n" + text)
    return path


def write_figure(report: WalkReport, path: Path) -> Path:
    """Trunk path, attitude and cylinder forces, written atomically; returns the path.

    Five panels: the trunk's path and the stance feet seen from above, the trunk's attitude, and
    one panel per cylinder (upper, lower, swing) with the four legs' forces. A leg keeps its colour
    in every panel and a cylinder its line style, so no two lines of a panel look alike; the
    start-up (and a push) are shaded; every legend sits right of its axes.

    Args:
        report: The walk (its record: a walk stopped early draws what it recorded).
        path: Destination ``.png``, ``.pdf`` or ``.svg`` (by its extension); its folder must exist.
    """
    from matplotlib.figure import Figure

    from ..._util.figures import legend_outside

    r = report.result
    fig = Figure(figsize=(11, 14))
    ax_path = fig.add_gridspec(1, 1, left=0.08, right=0.8, top=0.97, bottom=0.77).subplots()
    _walk_path_axes(ax_path, r)
    grid = fig.add_gridspec(4, 1, left=0.08, right=0.8, top=0.7, bottom=0.04, hspace=0.3)
    ax_att = fig.add_subplot(grid[0])
    force_axes = [fig.add_subplot(grid[k], sharex=ax_att) for k in (1, 2, 3)]
    time_axes = [ax_att, *force_axes]
    for i, (name, colour) in enumerate(_ATTITUDE_STYLES):
        ax_att.plot(r.t, np.degrees(r.trunk_rpy_rad[:, i]), color=colour, lw=1.0, label=name)
    ax_att.set(ylabel="trunk attitude angle [deg]", title="trunk attitude (roll, pitch, yaw)")
    for j, (c, style) in enumerate(zip(CYLINDER_NAMES, _CYLINDER_LINESTYLES, strict=True)):
        ax = force_axes[j]
        for k, leg in enumerate(LEG_NAMES):
            ax.plot(
                r.t,
                1e-3 * r.tau_n[:, k, j],
                color=_LEG_COLOURS[k],
                ls=style,
                lw=0.8,
                label=f"{leg} leg",
            )
        ax.set(ylabel=f"{c} cylinder force [kN]", title=f"{c} cylinder forces of the four legs")
    time_axes[-1].set_xlabel("time t [s]")
    for ax in time_axes:
        _walk_phases(ax, r)
        ax.grid(True, alpha=0.3)
        ax.ticklabel_format(axis="y", style="plain", useOffset=False)
        ax.label_outer()  # one time axis, under the last panel
    for ax in (ax_att, force_axes[0]):
        legend_outside(ax)
    save_figure(fig, path)
    return path


#: Colour of each leg in the walk figure (its stance feet and its cylinder forces).
_LEG_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red")
#: Line style of each cylinder's forces in the walk figure (upper, lower, swing).
_CYLINDER_LINESTYLES = ("-", "--", "-.")
#: (name, colour) of the trunk's roll, pitch and yaw curves (none of the legs' colours).
_ATTITUDE_STYLES = (("roll", "tab:purple"), ("pitch", "tab:brown"), ("yaw", "tab:olive"))


def _walk_path_axes(ax: Any, r: WalkResult) -> None:
    """The trunk's path and each leg's stance feet, seen from above (world X, Y)."""
    from ..._util.figures import legend_outside

    ax.plot(
        r.trunk_position_m[:, 0], r.trunk_position_m[:, 1], color="black", lw=1.2, label="trunk"
    )
    for k, leg in enumerate(LEG_NAMES):
        st = r.stance[:, k]
        ax.plot(
            r.foot_position_m[st, k, 0],
            r.foot_position_m[st, k, 1],
            ls="none",
            marker=".",
            ms=2,
            color=_LEG_COLOURS[k],
            label=f"{leg} foot in stance",
        )
    ax.set(
        xlabel="position x (world) [m]",
        ylabel="position y (world) [m]",
        title="trunk path and stance feet, seen from above",
    )
    ax.grid(True, alpha=0.3)
    legend_outside(ax, markerscale=4)


def _walk_phases(ax: Any, r: WalkResult) -> None:
    """Shade the start-up and a push (within the record) behind a time axis's curves."""
    if r.t.size == 0:
        return
    end = float(r.t[-1])
    ax.axvspan(0.0, min(START_S, end), color="0.9", zorder=0, label="start-up")
    push = r.spec.push
    if push is not None and START_S + push.start_s < end:
        first = START_S + push.start_s
        ax.axvspan(
            first,
            min(first + push.duration_s, end),
            color="tab:red",
            alpha=0.2,
            lw=0,
            zorder=0,
            label=f"push {push.force_n:g} N",
        )
