"""The Markdown report of a design run: one function per section, every number from the run.

The paper's design against a few chosen Pareto designs (a table, and every constraint the
paper's design breaks named per cylinder), the variables, the cross-check of each chosen design
with the Pinocchio model of its own URDF, the MuJoCo virtual prototype's check, the files and the
timings.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from ..hydraulics.spec import L_PER_MIN
from ..model.urdf import SIDECAR_NAME, URDF_NAME
from ._checks import CrossCheck, PrototypeCheck
from ._files import CROSSCHECK_RTOL, FRONT_PNG, PARAMS_NAME, PARETO_CSV
from .evaluate import DesignEvaluation
from .nsga2 import DesignRun
from .problem import DesignProblem


def _hydraulic_columns(problem: DesignProblem) -> bool:
    """Whether the table shows the supply flow and power (measured when one of them is chosen)."""
    return bool({"peak_supply_flow_m3_s", "mean_hydraulic_power_w"} & set(problem.objectives))


def _decimals(values: Sequence[float], least: int, most: int = 8) -> int:
    """The fewest decimals, from ``least`` to ``most``, at which distinct values print distinctly.

    Two Pareto designs may differ in an objective's fifth digit only: the table then shows it.
    """
    distinct = {float(v) for v in values}
    for digits in range(least, most + 1):
        if len({f"{v:.{digits}f}" for v in distinct}) == len(distinct):
            return digits
    return most


def _row(
    label: str,
    e: DesignEvaluation,
    hydraulic: bool = False,
    digits: Mapping[str, int] | None = None,
) -> str:
    """One design's row of the comparison table; ``digits``: decimals of the peak force and eta."""
    m = e.metrics
    force, eta = (digits or {}).get("peak_force_n", 0), (digits or {}).get("eta", 4)
    status = "yes" if e.feasible else "no (" + ", ".join(e.violated) + ")"
    supply = (
        f"{m['peak_supply_flow_m3_s'] / L_PER_MIN:.2f} | {m['mean_hydraulic_power_w'] / 1e3:.3f} | "
        if hydraulic
        else ""
    )
    return (
        f"| {label} | {m['peak_force_n']:,.{force}f} | {m['peak_force_upper_n']:,.0f} / "
        f"{m['peak_force_lower_n']:,.0f} / {m['peak_force_swing_n']:,.0f} | {m['eta']:.{eta}f} | "
        f"{supply}{100 * m['min_hydraulic_margin']:.1f} % | "
        f"{m['min_transmission_angle_upper_deg']:.2f} / "
        f"{m['min_transmission_angle_lower_deg']:.2f} / "
        f"{m['min_transmission_angle_swing_deg']:.2f} deg | "
        f"{m['gait_min_transmission_angle_deg']:.1f} deg | "
        f"{1e3 * m['min_stroke_distance_m']:.1f} mm | {1e3 * m['workspace_x_extent_m']:.0f} x "
        f"{1e3 * m['workspace_z_extent_m']:.0f} mm | {status} |"
    )


def _objectives_sentence(problem: DesignProblem) -> str:
    """The sentence "Objectives (minimised): ...", each chosen objective with its gaits."""
    pg = problem.peak_gaits
    trots = ", ".join(f"{d} {s:g} m / lift {h:g} m" for d, s, h in problem.trots.cases)
    gait_set = (
        "(straight steps "
        f"{', '.join(f'{s:g}' for s in pg.straight_steps_m)} m at {pg.straight_lift_m:g} m "
        f"lift, lateral steps {', '.join(f'{s:g}' for s in pg.lateral_steps_m)} m at "
        f"{pg.lateral_lift_m:g} m lift, {pg.samples} instants per cycle, hand model)"
    )
    parts = [f"{o.description} {trots if o.trots else gait_set}" for o in problem.objective_specs]
    return f"Objectives (minimised): {', '.join(parts[:-1])} and {parts[-1]}."


def _cylinder_text(problem: DesignProblem) -> str:
    """The cylinder of the hydraulic margin: the starting leg's, or each design's own."""
    cyl = problem.cylinder
    packaged = (
        f"{cyl.supply_pa / 1e6:g} MPa, {1e3 * cyl.bore_m:g} mm bore / {1e3 * cyl.rod_m:g} mm rod"
    )
    if not problem.hydraulic_names:
        return f"at {packaged}."
    varied = ", ".join(
        name.removeprefix("hydraulics.cylinder.") for name in problem.hydraulic_names
    )
    return (
        f"with each design's own cylinder (its parameters' hydraulics.cylinder; {varied} varied, "
        f"the starting design's {packaged})."
    )


def _setup_section(run: DesignRun) -> list[str]:
    """Title, the run, the objectives and the constraints."""
    problem = run.problem
    c = problem.constraints
    return [
        "# Design of the hybrid leg: NSGA-II on the paper's gait set",
        "",
        f"{len(run.evaluations)} evaluations (budget {run.budget}), seed {run.seed}, "
        f"{run.generations} generations, "
        f"population {max(2, min(problem.pop_size, run.budget))}, on {run.backend}; "
        f"{run.seconds:.2f} s."
        + (
            " **Interrupted (Ctrl-C): results of the evaluations that finished.**"
            if run.interrupted
            else ""
        ),
        f"Feasible designs: {sum(e.feasible for e in run.evaluations)}; "
        f"Pareto set: {len(run.pareto_indices())}.",
        "",
        _objectives_sentence(problem),
        f"Constraints: stroke margin >= {1e3 * c.stroke_margin_m:g} mm along every gait; "
        f"transmission angle >= {c.min_transmission_angle_deg:g} deg over every whole stroke "
        f"(distance from the dead points); workspace >= {1e3 * c.workspace_x_extent_m:g} mm "
        f"along X and >= {1e3 * c.workspace_z_extent_m:g} mm of height; hydraulic "
        f"force margin >= {c.min_hydraulic_margin:g} {_cylinder_text(problem)}",
        "",
    ]


def _comparison_section(
    run: DesignRun,
    baseline: DesignEvaluation,
    chosen: Sequence[tuple[str, int]],
    files: Mapping[int, Path],
) -> list[str]:
    """The starting design against the chosen designs, what it breaks, and the variables.

    The starting design is the paper's when the problem starts from the packaged leg, else the
    user's own leg (``--params``), and the text says which.
    """
    start = run.problem.starting_design
    name, label = (
        start[0].upper() + start[1:],
        ("paper" if run.problem.starts_from_paper else "start"),
    )
    hydraulic = _hydraulic_columns(run.problem)
    shown = [baseline, *(run.evaluations[i] for _, i in chosen)]
    digits = {
        key: _decimals([e.metrics[key] for e in shown], least)
        for key, least in (("peak_force_n", 0), ("eta", 4))
    }
    supply = "peak supply flow [L/min] | mean hydraulic power [kW] | " if hydraulic else ""
    lines = [
        f"## {name} against the chosen Pareto designs",
        "",
        "| design | peak force [N] | upper / lower / swing peak [N] | eta | "
        f"{supply}hydraulic margin "
        "| transmission angle upper / lower / swing (whole stroke) "
        "| transmission angle (gaits) | stroke margin | workspace X x Z | "
        "feasible |",
        "|---|---|---|---|---|---|---|---|---|---|" + ("---|---|" if hydraulic else ""),
        _row(label, baseline, hydraulic, digits),
    ]
    for chosen_label, i in chosen:  # not ``label``: the variables table heads its column with it
        folder = files[i].parent.name
        lines.append(
            _row(
                f"{chosen_label} ([{folder}]({folder}/{PARAMS_NAME}))",
                run.evaluations[i],
                hydraulic,
                digits,
            )
        )
    lines += ["", f"{name} " + ("meets every constraint." if baseline.feasible else "breaks:"), ""]
    lines += [f"* {text}" for text in baseline.violations]
    chosen_cols = " | ".join(label for label, _ in chosen)
    lines += ["", "## Variables", "", f"| variable | bounds | {label} | {chosen_cols} |"]
    lines.append("|---|---|---|" + "---|" * len(chosen))
    for k, v in enumerate(run.problem.variables):
        row = [baseline.x[k], *(run.evaluations[i].x[k] for _, i in chosen)]
        # pressures in whole pascals; every value with the digits that tell the designs apart
        fmt = f",.{_decimals(row, 0 if v.unit == 'Pa' else 4)}f"
        values = " | ".join(f"{run.evaluations[i].x[k]:{fmt}}" for _, i in chosen)
        lines.append(
            f"| {v.name} | [{v.lower:g}, {v.upper:g}] | {baseline.x[k]:{fmt}} | {values} |"
        )
    return lines


def _crosscheck_section(
    chosen: Sequence[tuple[str, int]], checks: Sequence[Sequence[CrossCheck]]
) -> list[str]:
    """Each chosen design's forces by the hand model against the models of its own URDF."""
    lines = [
        "",
        "## Cross-check of each chosen design",
        "",
        "Forces of the gait set and the trots by the hand model against the Pinocchio model "
        f"built from the design's own generated URDF (`{URDF_NAME}` in its folder); "
        "accepted if the largest difference is <= "
        f"{CROSSCHECK_RTOL:g} of the largest force.",
        "",
        "| design | model | samples | max relative difference | passed |",
        "|---|---|---|---|---|",
    ]
    for (label, _), design_checks in zip(chosen, checks, strict=True):
        for check in design_checks:
            lines.append(
                f"| {label} | {check.model} | {check.samples} | {check.max_rel_error:.2e} | "
                f"{'yes' if check.passed else 'NO'} |"
            )
    return lines


def _prototype_section(
    chosen: Sequence[tuple[str, int]], prototypes: Sequence[Sequence[PrototypeCheck]] | None
) -> list[str]:
    """Each chosen design's validation and straight gaits through the MuJoCo virtual prototype."""
    lines = [
        "",
        "## The MuJoCo virtual prototype (the paper's ADAMS check) of each chosen design",
        "",
    ]
    if prototypes is None:
        return [*lines, "Not run (`--no-virtual-prototype`)."]
    lines += [
        "Each chosen design's validation gait and straight gait (step 0.6 m, lift 0.15 m), "
        "at its own nominal stance height, simulated in MuJoCo with servoed cylinders "
        "(`leg-pin simulate`); largest |tau_MuJoCo - tau_hand| per cylinder away from the "
        "gait's jumps, against the 17 N target (the paper's ADAMS range "
        "-17.31..17.74 N), and the largest foot path error (target 1 mm).",
        "",
        "| design | gait | upper [N] | lower [N] | swing [N] | foot path [mm] | targets met |",
        "|---|---|---|---|---|---|---|",
    ]
    for (label, _), rows in zip(chosen, prototypes, strict=True):
        for r in rows:
            d = r.max_force_difference_n
            lines.append(
                f"| {label} | {r.gait} | {d[0]:.2f} | {d[1]:.2f} | {d[2]:.2f} | "
                f"{1e3 * r.max_path_error_m:.3f} | "
                f"{'yes' if r.meets_targets else 'NO'} |"
            )
    return lines


def _files_section(timings: Mapping[str, float]) -> list[str]:
    """The files of the output folder and the measured timings."""
    return [
        "",
        "## Files",
        "",
        f"`{PARETO_CSV}` (the Pareto set), `{FRONT_PNG}` (the front, the starting design marked), "
        "one folder per "
        f"Pareto design with `{PARAMS_NAME}` (for `--params`), `{URDF_NAME}` and `{SIDECAR_NAME}`.",
        "",
        "## Timings (this machine, shared)",
        "",
        *(f"* {name}: {seconds:.2f} s" for name, seconds in timings.items()),
    ]


def design_report_markdown(
    run: DesignRun,
    baseline: DesignEvaluation,
    chosen: Sequence[tuple[str, int]],
    checks: Sequence[Sequence[CrossCheck]],
    files: Mapping[int, Path],
    timings: Mapping[str, float],
    prototypes: Sequence[Sequence[PrototypeCheck]] | None = None,
) -> str:
    """The Markdown report of a run (see the module docstring).

    Args:
        run: The optimisation run.
        baseline: The evaluation of the paper's design.
        chosen: (label, index into ``run.evaluations``) of the chosen designs.
        checks: Per chosen design, its cross-checks.
        files: By evaluation index, the design's parameter file (in its folder).
        timings: Stage -> wall time [s], as measured.
        prototypes: Per chosen design, its virtual prototype checks (None: not run).

    Returns:
        The report, ending with a newline.
    """
    lines = [
        *_setup_section(run),
        *_comparison_section(run, baseline, chosen, files),
        *_crosscheck_section(chosen, checks),
        *_prototype_section(chosen, prototypes),
        *_files_section(timings),
    ]
    return "\n".join(lines) + "\n"
