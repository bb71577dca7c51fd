"""The Markdown sections and the JSON summary of the quadruped's trot report (:mod:`.report`).

One comparison (trunk fixed against trunk moving,
:class:`~leg_pin.analysis.quadruped.trunk.TrunkComparison`) as JSON-ready numbers and as per-leg
tables; the sweep as one row per trot; the clearance at the nominal stance and along the main case.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from ...model.description import BARREL_RADIUS_M
from ...model.quadruped_description import LEG_NAMES
from ...motion.trot import TrotSpec
from ...quadruped.clearance import LEG_GAP_M, leg_clearance
from ...quadruped.dynamics import CYLINDERS, QuadrupedDynamics
from ...quadruped.trot import trot_motion
from .trunk import TrotDynamics, TrunkComparison, relative_change


def pct(value: float) -> str:
    """A relative change as a signed percentage, "-" where it is undefined."""
    return "-" if not math.isfinite(value) else f"{100.0 * value:+.2f} %"


def triple(values: Iterable[float], fmt: str = "{:.0f}") -> str:
    """Values joined by " / " (upper / lower / swing cylinder, or wrench components)."""
    return " / ".join(fmt.format(v) for v in values)


def case(trot: TrotSpec) -> str:
    """One line naming a trot: direction, step, lift, period."""
    return (
        f"{trot.direction}, step {trot.step_m:g} m, lift {trot.lift_m:g} m, "
        f"period {trot.period_s:g} s"
    )


def summary_dict(comparison: TrunkComparison) -> dict:
    """JSON-ready numbers of one comparison (SI units)."""

    def one(d: TrotDynamics) -> dict:
        return {
            "peak_tau_n": {
                leg: dict(zip(CYLINDERS, map(float, d.peak_tau_n[k]), strict=True))
                for k, leg in enumerate(LEG_NAMES)
            },
            "peak_phase": {
                leg: dict(zip(CYLINDERS, map(str, d.peak_phase[k]), strict=True))
                for k, leg in enumerate(LEG_NAMES)
            },
            "leg_energy_abs_J": {
                leg: dict(zip(CYLINDERS, map(float, d.leg_abs_J[k]), strict=True))
                for k, leg in enumerate(LEG_NAMES)
            },
            "energy_abs_J": d.energy_abs_J,
            "energy_signed_J": d.energy_signed_J,
            "eta": d.eta,
            "eta_travelled": d.eta_travelled,
            "distance_per_period_m": d.distance_per_period_m,
            "base_force_peak_n": d.base_force_peak_n,
            "base_moment_peak_nm": d.base_moment_peak_nm,
            "base_force_rms_n": d.base_force_rms_n,
            "base_moment_rms_nm": d.base_moment_rms_nm,
            "base_wrench_peak": [float(x) for x in d.base_wrench_peak],
            "base_wrench_mean": [float(x) for x in d.base_wrench_mean],
        }

    t = comparison.fixed.trot
    return {
        "direction": t.direction,
        "step_m": t.step_m,
        "lift_m": t.lift_m,
        "period_s": t.period_s,
        "height_m": t.height_m,
        "load_n": t.load_n,
        "weight_n": t.weight,
        "fixed": one(comparison.fixed),
        "moving": one(comparison.moving),
        "peak_change": [float(x) for x in comparison.peak_change],
        "eta_change": comparison.eta_change,
    }


def main_case_markdown(c: TrunkComparison) -> str:
    """Per-leg tables of one trot, trunk fixed against trunk moving."""
    f, m = c.fixed, c.moving
    lines = [
        f"### Main case: {case(f.trot)}",
        "",
        "Peak |cylinder force| per leg over one period [N] (upper AB / lower CD / swing KN), and "
        "where in the leg's own cycle it occurs:",
        "",
        "| leg | trunk fixed (hips fixed) | at | trunk moving | at | change |",
        "|---|---|---|---|---|---|",
    ]
    for k, leg in enumerate(LEG_NAMES):
        change = relative_change(m.peak_tau_n[k], f.peak_tau_n[k])
        shown = np.isfinite(change)  # negligible (round-off) peaks have no meaningful instant
        at_f = " / ".join(p if ok else "-" for p, ok in zip(f.peak_phase[k], shown, strict=True))
        at_m = " / ".join(p if ok else "-" for p, ok in zip(m.peak_phase[k], shown, strict=True))
        lines.append(
            f"| {leg} | {triple(f.peak_tau_n[k])} | {at_f} | {triple(m.peak_tau_n[k])} "
            f"| {at_m} | {' / '.join(pct(x) for x in change)} |"
        )
    lines += [
        "",
        "Energy per leg, int |tau l_dot| dt over one period [J] (upper / lower / swing):",
        "",
        "| leg | trunk fixed | trunk moving |",
        "|---|---|---|",
    ]
    for k, leg in enumerate(LEG_NAMES):
        lines.append(
            f"| {leg} | {triple(f.leg_abs_J[k], '{:.2f}')} | {triple(m.leg_abs_J[k], '{:.2f}')} |"
        )
    lines += [
        "",
        f"* PE (four legs, |tau l_dot|): fixed {f.energy_abs_J:.2f} J, moving "
        f"{m.energy_abs_J:.2f} J ({pct(m.energy_abs_J / f.energy_abs_J - 1.0)}); signed: fixed "
        f"{f.energy_signed_J:.3f} J, moving {m.energy_signed_J:.3f} J.",
        f"* eta = PE / (m g lambda), m g = {f.trot.weight:g} N: fixed {f.eta:.4f}, moving "
        f"{m.eta:.4f} ({pct(c.eta_change)}). Per distance the trunk really travels "
        f"({m.distance_per_period_m:g} m per period = 2 lambda): eta = {m.eta_travelled:.4f}.",
        "* Unbalanced base wrench over the period (trunk moving): peak |force| "
        f"{m.base_force_peak_n:.1f} N (RMS {m.base_force_rms_n:.1f} N), peak |moment about the "
        f"trunk origin| {m.base_moment_peak_nm:.1f} N m (RMS {m.base_moment_rms_nm:.1f} N m); peak "
        f"per component (Fx, Fy, Fz [N]; Mx, My, Mz [N m]) {triple(m.base_wrench_peak, '{:.1f}')}; "
        f"mean {triple(m.base_wrench_mean, '{:.2f}')}.",
        f"* With the trunk held still: peak |force| {f.base_force_peak_n:.1f} N, peak |moment| "
        f"{f.base_moment_peak_nm:.1f} N m (per component {triple(f.base_wrench_peak, '{:.1f}')}).",
    ]
    return "\n".join(lines) + "\n"


def sweep_markdown(rows: list[tuple[TrotSpec, TrunkComparison | str]]) -> str:
    """One row per trot: peaks and eta with the trunk fixed and moving, and the base wrench."""
    lines = [
        "| gait | step [m] | lift [m] | peak force fixed [N] | peak force moving [N] | change | "
        "eta fixed | eta moving | change | eta per distance travelled | peak unbalanced force [N] "
        "| peak unbalanced moment [N m] |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for trot, c in rows:
        head = f"| {trot.direction} | {trot.step_m:g} | {trot.lift_m:g} "
        if isinstance(c, str):
            lines.append(head + f"| not walkable: {c} |" + " |" * 8)
            continue
        f, m = c.fixed, c.moving
        lines.append(
            head + f"| {triple(f.peak_cylinder_n)} | {triple(m.peak_cylinder_n)} "
            f"| {' / '.join(pct(x) for x in c.peak_change)} | {f.eta:.4f} | {m.eta:.4f} | "
            f"{pct(c.eta_change)} | {m.eta_travelled:.4f} | {m.base_force_peak_n:.0f} | "
            f"{m.base_moment_peak_nm:.0f} |"
        )
    return "\n".join(lines) + "\n"


def clearance_markdown(dynamics: QuadrupedDynamics, trot: TrotSpec) -> str:
    """Clearance at the nominal stance and along one period of the trot."""
    params = dynamics.params
    nominal = leg_clearance(params)
    t = np.linspace(0.0, trot.period_s, 101)
    motion = trot_motion(trot, t, params, check=False)
    along = leg_clearance(params, {leg: motion.feet[leg].p for leg in LEG_NAMES})
    thick = leg_clearance(params, link_radius_m=BARREL_RADIUS_M)
    pairs = ", ".join(
        f"{a}-{b} {d:.3f} m ({pa} / {pb})" for (a, b), (d, pa, pb) in nominal.leg_distance_m.items()
    )
    lines = [
        "Link centre lines (segments between mechanism points) against the trunk box and between "
        f"legs (leg_pin.quadruped.clearance; legs must stay {LEG_GAP_M:g} m apart, nothing may "
        "enter the trunk box):",
        "",
        f"* nominal stance: {'clear' if nominal.clear else 'INTERFERENCE'}; deepest part in the "
        f"trunk {nominal.max_trunk_depth_m:.4f} m (0 = lying in a face); closest legs: {pairs}.",
        "* along one period of the main case (101 instants): "
        f"{'clear' if along.clear else 'INTERFERENCE'}; deepest {along.max_trunk_depth_m:.4f} m, "
        f"closest legs {along.min_leg_distance_m:.3f} m"
        + ("" if along.clear else ": " + "; ".join(i.describe() for i in along.interferences[:4]))
        + ".",
        f"* the hips sit on the trunk's side faces (hip y {params.hip_y:g} m = half the trunk "
        f"width {params.trunk_size[1] / 2:g} m), so each leg plane lies in a side face: with links "
        f"{BARREL_RADIUS_M:g} m thick in radius (the barrels) {len(thick.interferences)} "
        "part/trunk contacts are reported at the nominal stance. The check treats centre lines; a "
        "real build needs the hips moved out by a link radius.",
    ]
    return "\n".join(lines) + "\n"
