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

import time
from collections.abc import Callable
from dataclasses import replace
from typing import Any

from ...errors import LegPinError
from ...model.params import LegParameters
from ...model.quadruped import ClosedLoopQuadruped
from ...model.quadruped_description import QuadrupedParameters
from ...motion.quadrature import DEFAULT_NODES
from ...motion.trot import TrotSpec
from ...quadruped.dynamics import PEAK_SAMPLES, QuadrupedDynamics
from ._sections import case, clearance_markdown, main_case_markdown, summary_dict, sweep_markdown
from .trunk import TrunkComparison, compare_trunk_motion

REPORT_NAME = "quadruped_report.md"
SUMMARY_NAME = "quadruped_summary.json"

#: How the report's sweep rows read: a comparison, or why the trot cannot be walked.
SweepRow = tuple[TrotSpec, TrunkComparison | str]


def sweep_trots(period_s: float = 1.0, height_m: float = 0.80) -> list[TrotSpec]:
    """The energy sweeps of Fig. 6a and Fig. 7a as trots.

    Fig. 6a: straight, lift 0.10 m, step 0.1-0.9 m; Fig. 7a: lateral, lift 0.05 m, step 0.05-0.25 m.

    Args:
        period_s: Period of every trot [s].
        height_m: Nominal stance height of every trot [m] (the foot path is centred on (0, 0,
            -height)).

    Returns:
        The 9 straight trots, then the 5 lateral ones.
    """
    straight = [
        TrotSpec("straight", round(0.1 * k, 10), 0.10, period_s, height_m=height_m)
        for k in range(1, 10)
    ]
    lateral = [
        TrotSpec("lateral", round(0.05 * k, 10), 0.05, period_s, height_m=height_m)
        for k in range(1, 6)
    ]
    return straight + lateral


def _model_source(robot: ClosedLoopQuadruped) -> str:
    """The model's URDF file name, or what it was generated from."""
    name = robot.urdf_path.name
    return name if name != "<generated>" else "the URDF generated in memory from the parameters"


def _robot_markdown(robot: ClosedLoopQuadruped, params: QuadrupedParameters) -> str:
    """The report's title and the robot it describes."""
    sx, sy, sz = params.trunk_size
    return (
        "# Quadruped trot: whole-robot cylinder forces, energy index and base wrench\n\n"
        f"Robot: trunk box {sx:g} x {sy:g} x {sz:g} m, robot + payload weight m g = "
        f"{params.robot_weight:g} N (trunk {params.trunk_mass:.2f} kg, each leg "
        f"{params.leg.inertia.total_mass():.2f} kg), hips at (+-{params.hip_x:g}, "
        f"+-{params.hip_y:g}, {params.hip_z:g}) m; right legs mirrored. Model: "
        f"{_model_source(robot)} with a free-flyer base and the 24 loop closures.\n"
    )


def _trot_markdown(trot: TrotSpec, distance_per_period_m: float) -> str:
    """What the trot is: schedule, trunk stop-and-go, the two trunk cases, the mirrored legs."""
    half = trot.period_s / 2
    lines = [
        "## The trot",
        "",
        f"* Period {trot.period_s:g} s: each leg swings for {half:g} s then stands for {half:g} s; "
        "the diagonal pairs lf + rh and rf + lh alternate half a period apart, so exactly one pair "
        "is on the ground at every instant. Every foot follows the leg gait (eq. 105-106, "
        "parabolic stance back by lambda) in its own hip frame; each stance foot carries (0, 0, "
        f"{trot.load_n:g}) N in the world (m g = {trot.weight:g} N shared by the two stance feet).",
        "* Trunk level at constant height, carried so that the stance feet do not slip: its "
        "velocity is minus the stance foot's velocity relative to the hip. With the paper's "
        "parabolic stance profile (at rest at touchdown and lift-off) the trunk advances "
        "**stop-and-go**: it stops at every touchdown, reaches 2 lambda / (T/2) at mid-stance "
        f"({4 * trot.step_m / trot.period_s:g} m/s in the main case) and accelerates at +-4 lambda "
        f"/ (T/2)^2 ({16 * trot.step_m / trot.period_s**2:g} m/s^2).",
        "* The trunk travels 2 lambda per period (two stances of lambda each), "
        f"{distance_per_period_m:g} m in the main case. The single-leg energy index "
        "(leg_pin.analysis.energy) divides by L1 = lambda per period; both are shown.",
        "* Trunk fixed = the paper's analysis: the hips held still, each leg the single leg on the "
        "gait (the feet slide back in stance); the whole-robot model then reproduces the "
        "single-leg forces and eta (tested to <= 1e-6 relative). Trunk moving = the same foot "
        "paths relative to the hips with the trunk carried; a trunk that only translates acts on "
        "the legs as gravity g - a_trunk.",
        "* Right legs are mirror images: a right leg walking path p has the single leg's forces on "
        "the mirrored path S p. In straight walking S p = p. In lateral walking the mirrored path "
        "of this gait is the original run backwards in time, so a right leg's forces are a left "
        "leg's at the time-reversed instant (rates reversed): the same peaks and the same energy.",
        "",
    ]
    return "\n".join(lines)


#: Why the prescribed trot leaves a base wrench unbalanced (the section after the sweeps).
_WRENCH_MARKDOWN = (
    "## The base wrench the per-leg load leaves unbalanced\n\n"
    "The free-flyer rows of the whole-robot inverse dynamics, rnea(q, v, a) - sum_feet J_foot^T F, "
    "are the wrench an external agent would have to apply to the trunk for it to follow the "
    "prescribed motion with the prescribed foot forces: W = m a_com - m g - sum F (force) and the "
    "matching moment. Vertically the two stance feet carry exactly m g, so only the legs' own "
    "vertical accelerations remain; horizontally nothing balances the trunk's stop-and-go "
    "acceleration (about m x 4 lambda / (T/2)^2); and the two vertical forces at the diagonal "
    "feet, displaced by the stance foot's position along the walking direction, leave a pitch "
    "(straight) or roll (lateral) moment. A physically consistent trot needs horizontal ground "
    "forces and unequal vertical ones; the paper's (0, 0, 1200) N per stance leg is that far from "
    "it.\n"
)


def _sweep_markdown(rows: list[SweepRow]) -> str:
    """The sweep section: how to read it, then its table."""
    return (
        "### Energy sweeps (Fig. 6a straight, lift 0.10 m; Fig. 7a lateral, lift 0.05 m)\n\n"
        "Peak forces: max over the four legs per cylinder (upper / lower / swing). eta = PE / (m g "
        "lambda) (L1 = lambda, as the single-leg analysis); 'per distance travelled' divides by "
        "the trunk's 2 lambda. "
        "Unbalanced wrench: with the trunk moving, peak over the period.\n\n" + sweep_markdown(rows)
    )


def _run_sweep(
    main_trot: TrotSpec,
    dynamics: QuadrupedDynamics,
    energy_samples: int,
    peak_samples: int,
    say: Callable[[str], object],
    start: float,
) -> tuple[list[SweepRow], list[dict[str, Any]]]:
    """Compare the trunk cases on every sweep trot.

    A trot that cannot be walked gets its reason instead.
    """
    rows: list[SweepRow] = []
    summaries: list[dict[str, Any]] = []
    trots = sweep_trots(main_trot.period_s, main_trot.height_m)
    for k, trot in enumerate(trots):
        try:
            c = compare_trunk_motion(trot, dynamics, energy_samples, peak_samples)
            rows.append((trot, c))
            summaries.append(summary_dict(c))
        except LegPinError as exc:
            reason = " ".join(str(exc).split())
            rows.append((trot, f"{type(exc).__name__}: {reason[:200]}"))
            summaries.append(
                {
                    "direction": trot.direction,
                    "step_m": trot.step_m,
                    "lift_m": trot.lift_m,
                    "error": reason,
                }
            )
        say(f"sweep {k + 1}/{len(trots)}: {case(trot)} ({time.perf_counter() - start:.1f} s)")
    return rows, summaries


def _hyq_markdown(say: Callable[[str], object], leg: LegParameters) -> str:
    """The HyQ baseline section against this report's hybrid leg.

    Unavailable, with the reason, if it cannot run.

    Args:
        say: Progress callback (one line).
        leg: The report's hybrid leg: its own actuators and nominal height, not the packaged leg's.
    """
    head = "## Serial-leg baseline: HyQ (fixed hip) against the hybrid leg (fixed hip)\n\n"
    try:
        from ...baselines.hyq import compare_with_hybrid, comparison_markdown, energy_sweep_specs
        from ...dynamics import get_model

        hand = get_model("hand", leg)

        def actuators(traj):  # the report's leg, on the sweeps at its own nominal height
            result = hand.inverse_dynamics(traj.p, traj.v, traj.a, traj.f_ground)
            return result.tau, result.ldot

        specs = [
            replace(s, height_m=leg.nominal_height)
            for sweep in energy_sweep_specs().values()
            for s in sweep
        ]
        hyq_start = time.perf_counter()
        text = comparison_markdown(compare_with_hybrid(specs, hybrid=actuators))
        say(f"HyQ baseline in {time.perf_counter() - hyq_start:.1f} s")
    except (LegPinError, ImportError) as exc:
        text = f"HyQ baseline not available: {' '.join(str(exc).split())}\n"
    return head + text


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
        sweep: Run the Fig. 6a / 7a energy sweeps (a trot that cannot be walked is reported in its
            row).
        hyq: Run the HyQ serial-leg baseline (reported as unavailable if it cannot be loaded).
        progress: Called with one line of progress per finished stage (``None``: silent).

    Returns:
        (Markdown report, JSON-ready summary: ``main``, ``sweep``, ``energy_samples``,
        ``peak_samples``).

    Raises:
        LegPinError: The main case cannot be run (outside the workspace, legs interfering, bad
            trot).
    """
    say = progress or (lambda text: None)
    energy_samples, peak_samples = nodes, peak_instants
    dynamics = QuadrupedDynamics(robot)
    start = time.perf_counter()
    main = compare_trunk_motion(main_trot, dynamics, energy_samples, peak_samples)
    say(f"main case ({case(main_trot)}) in {time.perf_counter() - start:.1f} s")
    summary: dict[str, Any] = {
        "main": summary_dict(main),
        "sweep": [],
        "energy_samples": energy_samples,
        "peak_samples": peak_samples,
    }
    sweep_rows: list[SweepRow] = []
    if sweep:
        sweep_rows, summary["sweep"] = _run_sweep(
            main_trot, dynamics, energy_samples, peak_samples, say, start
        )
    parts = [
        _robot_markdown(robot, dynamics.params),
        _trot_markdown(main_trot, main.moving.distance_per_period_m),
        "## Clearance",
        "",
        clearance_markdown(dynamics, main_trot),
        "## Trunk fixed against trunk moving",
        "",
        main_case_markdown(main),
    ]
    if sweep_rows:
        parts.append(_sweep_markdown(sweep_rows))
    parts.append(_WRENCH_MARKDOWN)
    if hyq:
        parts.append(_hyq_markdown(say, dynamics.params.leg))
    parts.append(
        f"Numerics: energies on {energy_samples} Gauss nodes per period "
        f"(leg_pin.motion.quadrature); peaks on {peak_samples} instants per period plus both "
        f"one-sided states at the switch instants; wrench statistics on the {peak_samples} "
        "instants.\n"
    )
    return "\n".join(parts), summary
