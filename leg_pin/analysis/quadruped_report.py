"""The quadruped's trot report, as Markdown and as a JSON-ready summary (:func:`build_report`).

It sets the fixed-hip single-leg analysis against the whole-robot inverse dynamics with the trunk
carried, and adds the Fig. 6a / 7a energy sweeps, the clearance and the HyQ serial-leg baseline.

Main case: per-leg peak cylinder forces and energies with the trunk fixed (hips fixed, the paper's
analysis) and moving (stance feet not slipping), the energy index eta and the unbalanced base
wrench. Sweep: the energy sweeps of Fig. 6a (straight, lift 0.10 m, steps 0.1-0.9 m) and Fig. 7a
(lateral, lift 0.05 m, steps 0.05-0.25 m). HyQ: ``leg_pin.baselines.hyq.compare_with_hybrid`` on
the same sweeps.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from ..errors import LegPinError
from ..model.quadruped import ClosedLoopQuadruped
from ..model.quadruped_description import LEG_NAMES
from ..motion.quadrature import DEFAULT_NODES
from ..motion.trot import TrotSpec
from ..quadruped.clearance import LEG_GAP_M, leg_clearance
from ..quadruped.dynamics import CYLINDERS, PEAK_SAMPLES, QuadrupedDynamics
from ..quadruped.trot import trot_motion
from .quadruped.trunk import TrotDynamics, TrunkComparison, compare_trunk_motion, relative_change

REPORT_NAME = "quadruped_report.md"
SUMMARY_NAME = "quadruped_summary.json"
#: Link radius of the optional contact count at the nominal stance: the cylinder barrels' radius in
#: the URDF visuals [m].
BARREL_RADIUS_M = 0.028


def sweep_trots(period_s: float = 1.0, height_m: float = 0.80) -> list[TrotSpec]:
    """The energy sweeps of Fig. 6a and Fig. 7a as trots.

    Fig. 6a: straight, lift 0.10 m, step 0.1-0.9 m; Fig. 7a: lateral, lift 0.05 m, step 0.05-0.25 m.

    Args:
        period_s: Period of every trot [s].
        height_m: Nominal stance height of every trot [m] (the foot path is centred on (0, 0, -height)).

    Returns:
        The 9 straight trots, then the 5 lateral ones.
    """
    straight = [TrotSpec("straight", round(0.1 * k, 10), 0.10, period_s, height_m=height_m) for k in range(1, 10)]
    lateral = [TrotSpec("lateral", round(0.05 * k, 10), 0.05, period_s, height_m=height_m) for k in range(1, 6)]
    return straight + lateral


def _model_source(robot: ClosedLoopQuadruped) -> str:
    """The model's URDF file name, or what it was generated from."""
    name = robot.urdf_path.name
    return name if name != "<generated>" else "the URDF generated in memory from the parameters"


def _pct(value: float) -> str:
    return "-" if not math.isfinite(value) else f"{100.0 * value:+.2f} %"


def _triple(values, fmt: str = "{:.0f}") -> str:
    return " / ".join(fmt.format(v) for v in values)


def _case(trot: TrotSpec) -> str:
    return f"{trot.direction}, step {trot.step_m:g} m, lift {trot.lift_m:g} m, period {trot.period_s:g} s"


def summary_dict(comparison: TrunkComparison) -> dict:
    """JSON-ready numbers of one comparison (SI units)."""

    def one(d: TrotDynamics) -> dict:
        return {
            "peak_tau_n": {leg: dict(zip(CYLINDERS, map(float, d.peak_tau_n[k]), strict=True)) for k, leg in
                           enumerate(LEG_NAMES)},
            "peak_phase": {leg: dict(zip(CYLINDERS, map(str, d.peak_phase[k]), strict=True)) for k, leg in
                           enumerate(LEG_NAMES)},
            "leg_energy_abs_J": {leg: dict(zip(CYLINDERS, map(float, d.leg_abs_J[k]), strict=True)) for k, leg in
                                 enumerate(LEG_NAMES)},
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
        }  # fmt: skip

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
        f"### Main case: {_case(f.trot)}",
        "",
        "Peak |cylinder force| per leg over one period [N] (upper AB / lower CD / swing KN), and where in the "
        "leg's own cycle it occurs:",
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
            f"| {leg} | {_triple(f.peak_tau_n[k])} | {at_f} | {_triple(m.peak_tau_n[k])} "
            f"| {at_m} | {' / '.join(_pct(x) for x in change)} |"
        )
    lines += [
        "",
        "Energy per leg, int |tau l_dot| dt over one period [J] (upper / lower / swing):",
        "",
        "| leg | trunk fixed | trunk moving |",
        "|---|---|---|",
    ]
    for k, leg in enumerate(LEG_NAMES):
        lines.append(f"| {leg} | {_triple(f.leg_abs_J[k], '{:.2f}')} | {_triple(m.leg_abs_J[k], '{:.2f}')} |")
    lines += [
        "",
        f"* PE (four legs, |tau l_dot|): fixed {f.energy_abs_J:.2f} J, moving {m.energy_abs_J:.2f} J "
        f"({_pct(m.energy_abs_J / f.energy_abs_J - 1.0)}); signed: fixed {f.energy_signed_J:.3f} J, moving "
        f"{m.energy_signed_J:.3f} J.",
        f"* eta = PE / (m g lambda), m g = {f.trot.weight:g} N: fixed {f.eta:.4f}, moving {m.eta:.4f} "
        f"({_pct(c.eta_change)}). Per distance the trunk really travels ({m.distance_per_period_m:g} m per "
        f"period = 2 lambda): eta = {m.eta_travelled:.4f}.",
        f"* Unbalanced base wrench over the period (trunk moving): peak |force| {m.base_force_peak_n:.1f} N "
        f"(RMS {m.base_force_rms_n:.1f} N), peak |moment about the trunk origin| {m.base_moment_peak_nm:.1f} N m "
        f"(RMS {m.base_moment_rms_nm:.1f} N m); peak per component (Fx, Fy, Fz [N]; Mx, My, Mz [N m]) "
        f"{_triple(m.base_wrench_peak, '{:.1f}')}; mean {_triple(m.base_wrench_mean, '{:.2f}')}.",
        f"* With the trunk held still: peak |force| {f.base_force_peak_n:.1f} N, peak |moment| "
        f"{f.base_moment_peak_nm:.1f} N m (per component {_triple(f.base_wrench_peak, '{:.1f}')}).",
    ]
    return "\n".join(lines) + "\n"


def sweep_markdown(rows: list[tuple[TrotSpec, TrunkComparison | str]]) -> str:
    """One row per trot: peaks and eta with the trunk fixed and moving, and the base wrench."""
    lines = [
        "| gait | step [m] | lift [m] | peak force fixed [N] | peak force moving [N] | change "
        "| eta fixed | eta moving | change | eta per distance travelled | peak unbalanced force [N] "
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
            head + f"| {_triple(f.peak_cylinder_n)} | {_triple(m.peak_cylinder_n)} "
            f"| {' / '.join(_pct(x) for x in c.peak_change)} | {f.eta:.4f} | {m.eta:.4f} | {_pct(c.eta_change)} "
            f"| {m.eta_travelled:.4f} | {m.base_force_peak_n:.0f} | {m.base_moment_peak_nm:.0f} |"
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
    pairs = ", ".join(f"{a}-{b} {d:.3f} m ({pa} / {pb})" for (a, b), (d, pa, pb) in nominal.leg_distance_m.items())
    lines = [
        "Link centre lines (segments between mechanism points) against the trunk box and between legs "
        f"(leg_pin.quadruped.clearance; legs must stay {LEG_GAP_M:g} m apart, nothing may enter the trunk box):",
        "",
        f"* nominal stance: {'clear' if nominal.clear else 'INTERFERENCE'}; deepest part in the trunk "
        f"{nominal.max_trunk_depth_m:.4f} m (0 = lying in a face); closest legs: {pairs}.",
        f"* along one period of the main case (101 instants): {'clear' if along.clear else 'INTERFERENCE'}; "
        f"deepest {along.max_trunk_depth_m:.4f} m, closest legs {along.min_leg_distance_m:.3f} m"
        + ("" if along.clear else ": " + "; ".join(i.describe() for i in along.interferences[:4]))
        + ".",
        f"* the hips sit on the trunk's side faces (hip y {params.hip_y:g} m = half the trunk width "
        f"{params.trunk_size[1] / 2:g} m), so each leg plane lies in a side face: with links {BARREL_RADIUS_M:g} m "
        f"thick in radius (the barrels) {len(thick.interferences)} part/trunk contacts are reported at the nominal "
        "stance. The check treats centre lines; a real build needs the hips moved out by a link radius.",
    ]
    return "\n".join(lines) + "\n"


def build_report(
    robot: ClosedLoopQuadruped,
    main_trot: TrotSpec,
    *,
    nodes: int = DEFAULT_NODES,
    peak_instants: int = PEAK_SAMPLES,
    sweep: bool = True,
    hyq: bool = True,
    progress: Callable[[str], object] | None = None,
) -> tuple[str, dict[str, Any]]:
    """Run every analysis of the report: the main case, the sweeps and the HyQ baseline.

    Args:
        robot: The quadruped (files or built in memory from parameters).
        main_trot: The main case's trot (step [m], lift [m], period [s], load [N], height [m]).
        nodes: Gauss quadrature nodes per period of the energies (multiple of 8).
        peak_instants: Equally spaced instants per period of the peak search and wrench statistics.
        sweep: Run the Fig. 6a / 7a energy sweeps (a trot that cannot be walked is reported in its row).
        hyq: Run the HyQ serial-leg baseline (reported as unavailable if it cannot be loaded).
        progress: Called with one line of progress per finished stage (``None``: silent).

    Returns:
        (Markdown report, JSON-ready summary: ``main``, ``sweep``, ``energy_samples``, ``peak_samples``).

    Raises:
        LegPinError: The main case cannot be run (outside the workspace, legs interfering, bad trot).
    """
    say = progress or (lambda text: None)
    energy_samples, peak_samples = nodes, peak_instants
    dynamics = QuadrupedDynamics(robot)
    params = dynamics.params
    start = time.perf_counter()
    main = compare_trunk_motion(main_trot, dynamics, energy_samples, peak_samples)
    say(f"main case ({_case(main_trot)}) in {time.perf_counter() - start:.1f} s")
    summary: dict[str, Any] = {"main": summary_dict(main), "sweep": [], "energy_samples": energy_samples,
               "peak_samples": peak_samples}  # fmt: skip
    sweep_rows: list[tuple[TrotSpec, TrunkComparison | str]] = []
    if sweep:
        trots = sweep_trots(main_trot.period_s, main_trot.height_m)
        for k, trot in enumerate(trots):
            try:
                c = compare_trunk_motion(trot, dynamics, energy_samples, peak_samples)
                sweep_rows.append((trot, c))
                summary["sweep"].append(summary_dict(c))
            except LegPinError as exc:
                reason = " ".join(str(exc).split())
                sweep_rows.append((trot, f"{type(exc).__name__}: {reason[:200]}"))
                summary["sweep"].append({"direction": trot.direction, "step_m": trot.step_m, "lift_m": trot.lift_m,
                                         "error": reason})  # fmt: skip
            say(f"sweep {k + 1}/{len(trots)}: {_case(trot)} ({time.perf_counter() - start:.1f} s)")
    m = main.moving
    sx, sy, sz = params.trunk_size
    parts = [
        "# Quadruped trot: whole-robot cylinder forces, energy index and base wrench",
        "",
        f"Robot: trunk box {sx:g} x {sy:g} x {sz:g} m, robot + payload weight m g = {params.robot_weight:g} N "
        f"(trunk {params.trunk_mass:.2f} kg, each leg {params.leg.inertia.total_mass():.2f} kg), hips at "
        f"(+-{params.hip_x:g}, +-{params.hip_y:g}, {params.hip_z:g}) m; right legs mirrored. Model: "
        f"{_model_source(robot)} with a free-flyer base and the 24 loop closures.",
        "",
        "## The trot",
        "",
        f"* Period {main_trot.period_s:g} s: each leg swings for {main_trot.period_s / 2:g} s then stands for "
        f"{main_trot.period_s / 2:g} s; the diagonal pairs lf + rh and rf + lh alternate half a period apart, so "
        "exactly one pair is on the ground at every instant. Every foot follows the leg gait (eq. 105-106, "
        f"parabolic stance back by lambda) in its own hip frame; each stance foot carries (0, 0, "
        f"{main_trot.load_n:g}) N in the world (m g = {main_trot.weight:g} N shared by the two stance feet).",
        "* Trunk level at constant height, carried so that the stance feet do not slip: its velocity is minus the "
        "stance foot's velocity relative to the hip. With the paper's parabolic stance profile (at rest at "
        "touchdown and lift-off) the trunk advances **stop-and-go**: it stops at every touchdown, reaches "
        f"2 lambda / (T/2) at mid-stance ({4 * main_trot.step_m / main_trot.period_s:g} m/s in the main case) and "
        f"accelerates at +-4 lambda / (T/2)^2 ({16 * main_trot.step_m / main_trot.period_s**2:g} m/s^2).",
        f"* The trunk travels 2 lambda per period (two stances of lambda each), {m.distance_per_period_m:g} m in the "
        "main case. The single-leg energy index (leg_pin.analysis.energy) divides by L1 = lambda per period; "
        "both are shown.",
        "* Trunk fixed = the paper's analysis: the hips held still, each leg the single leg on the gait (the feet "
        "slide back in stance); the whole-robot model then reproduces the single-leg forces and eta (tested to "
        "<= 1e-6 relative). Trunk moving = the same foot paths relative to the hips with the trunk carried; a trunk "
        "that only translates acts on the legs as gravity g - a_trunk.",
        "* Right legs are mirror images: a right leg walking path p has the single leg's forces on the mirrored "
        "path S p. In straight walking S p = p. In lateral walking the mirrored path of this gait is the original "
        "run backwards in time, so a right leg's forces are a left leg's at the time-reversed instant (rates "
        "reversed): the same peaks and the same energy.",
        "",
        "## Clearance",
        "",
        clearance_markdown(dynamics, main_trot),
        "## Trunk fixed against trunk moving",
        "",
        main_case_markdown(main),
    ]
    if sweep_rows:
        parts += [
            "### Energy sweeps (Fig. 6a straight, lift 0.10 m; Fig. 7a lateral, lift 0.05 m)",
            "",
            "Peak forces: max over the four legs per cylinder (upper / lower / swing). eta = PE / (m g lambda) "
            "(L1 = lambda, as the single-leg analysis); 'per distance travelled' divides by the trunk's 2 lambda. "
            "Unbalanced wrench: with the trunk moving, peak over the period.",
            "",
            sweep_markdown(sweep_rows),
        ]
    parts += [
        "## The base wrench the per-leg load leaves unbalanced",
        "",
        "The free-flyer rows of the whole-robot inverse dynamics, rnea(q, v, a) - sum_feet J_foot^T F, are the "
        "wrench an external agent would have to apply to the trunk for it to follow the prescribed motion with the "
        "prescribed foot forces: W = m a_com - m g - sum F (force) and the matching moment. Vertically the two "
        "stance feet carry exactly m g, so only the legs' own vertical accelerations remain; horizontally nothing "
        "balances the trunk's stop-and-go acceleration (about m x 4 lambda / (T/2)^2); and the two vertical forces "
        "at the diagonal feet, displaced by the stance foot's position along the walking direction, leave a pitch "
        "(straight) or roll (lateral) moment. A physically consistent trot needs horizontal ground forces and "
        "unequal vertical ones; the paper's (0, 0, 1200) N per stance leg is that far from it.",
        "",
    ]
    if hyq:
        parts += ["## Serial-leg baseline: HyQ (fixed hip) against the hybrid leg (fixed hip)", ""]
        try:
            from ..baselines.hyq import compare_with_hybrid, comparison_markdown

            hyq_start = time.perf_counter()
            parts.append(comparison_markdown(compare_with_hybrid()))
            say(f"HyQ baseline in {time.perf_counter() - hyq_start:.1f} s")
        except (LegPinError, ImportError) as exc:
            parts.append(f"HyQ baseline not available: {' '.join(str(exc).split())}\n")
    parts.append(
        f"Numerics: energies on {energy_samples} Gauss nodes per period "
        "(leg_pin.motion.quadrature); peaks on "
        f"{peak_samples} instants per period plus both one-sided states at the switch instants; wrench "
        f"statistics on the {peak_samples} instants.\n"
    )
    return "\n".join(parts), summary
