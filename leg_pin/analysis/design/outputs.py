"""What a design run writes: Pareto CSV, front PNG, parameter YAML, URDF, report and JSON summary.

The Pareto set (CSV), the front (PNG), each design's parameter YAML, URDF and loop sidecar,
``report.md`` and the JSON summary.

Every file is written atomically (:func:`leg_pin._atomic.write_atomic` / ``save_figure``). The
report compares the paper's design with two or three chosen Pareto designs (least peak force,
least eta, and the compromise closest to the ideal point of the normalised front) and cross-checks
each chosen design's forces with the Pinocchio model built from its own generated URDF
(:func:`leg_pin.dynamics.get_model`, ``"pinocchio"``). The MuJoCo virtual prototype joins the
cross-check once a ``"mujoco"`` model is registered (:data:`VIRTUAL_PROTOTYPE_MODEL`).
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..._atomic import save_figure, write_atomic
from ...dynamics.registry import available_models, get_model
from ...errors import OutputPathError
from ...model.urdf import SIDECAR_NAME, URDF_NAME, build_sidecar, build_urdf
from ._params_yaml import parameters_yaml
from .evaluate import DesignEvaluation, _template, evaluate_design
from .optimise import DesignRun
from .problem import CONSTRAINT_NAMES, DesignProblem

PARETO_CSV = "pareto.csv"
FRONT_PNG = "front.png"
REPORT_NAME = "report.md"
PARAMS_NAME = "params.yaml"
#: Largest relative force difference accepted between the hand and the Pinocchio model.
CROSSCHECK_RTOL = 1e-9
#: Registry name of the virtual prototype model used when it is registered.
VIRTUAL_PROTOTYPE_MODEL = "mujoco"


@dataclass(frozen=True)
class CrossCheck:
    """Forces of one design by the hand model and another model on the same samples.

    Attributes:
        model: The other model's registry name.
        samples: Samples compared.
        max_rel_error: max |tau_other - tau_hand| / max |tau_hand| [-].
        passed: Whether it is <= :data:`CROSSCHECK_RTOL`.
    """

    model: str
    samples: int
    max_rel_error: float
    passed: bool


def output_folder(path: Path) -> Path:
    """Create (if needed) and return the output folder.

    Raises:
        OutputPathError: The path exists and is not a folder, or cannot be created.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise OutputPathError(f"output folder {path} exists and is not a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputPathError(f"cannot create output folder {path}: {exc}") from exc
    return path


def crosscheck(problem: DesignProblem, x, model: str = "pinocchio") -> CrossCheck:
    """Forces of design ``x`` over its gait set and trots: hand model against ``model``.

    Args:
        problem: The design problem.
        x: A design whose every gait sample is inside the workspace.
        model: Registry name of the model to compare (built from the design's generated URDF).
    """
    params = problem.parameters(x)
    tpl = _template(problem.peak_gaits, problem.trots)
    p = np.array(tpl.p)
    p[:, 2] += 1.0 - params.nominal_height
    hand = get_model("hand", params).inverse_dynamics(p, tpl.v, tpl.a, tpl.f_ground).tau
    other = get_model(model, params).inverse_dynamics(p, tpl.v, tpl.a, tpl.f_ground).tau
    err = float(np.abs(np.asarray(other) - hand).max() / np.abs(hand).max())
    return CrossCheck(model, len(p), err, err <= CROSSCHECK_RTOL)


def chosen_designs(run: DesignRun) -> list[tuple[str, int]]:
    """(label, index into ``run.evaluations``) of up to three distinct Pareto designs."""
    front = run.pareto_indices()
    if not front:
        return []
    F = np.array([run.evaluations[i].F for i in front])
    span = np.where(F.max(axis=0) > F.min(axis=0), F.max(axis=0) - F.min(axis=0), 1.0)
    knee = int(np.argmin(np.linalg.norm((F - F.min(axis=0)) / span, axis=1)))
    picks = [("least peak force", 0), ("least eta", int(np.argmin(F[:, 1]))), ("compromise", knee)]
    out: list[tuple[str, int]] = []
    taken: list[int] = []
    for label, k in picks:
        # a pick within 5 % of the front's span of one already chosen adds nothing to the comparison
        if all(np.linalg.norm((F[k] - F[j]) / span) > 0.05 for j in taken):
            taken.append(k)
            out.append((label, front[k]))
    return out


def _design_summary(problem: DesignProblem, e: DesignEvaluation) -> dict:
    m = e.metrics
    out = {
        "peak_force_n": float(e.F[0]),
        "eta": float(e.F[1]),
        "feasible": e.feasible,
        "violated": list(e.violated),
        "min_hydraulic_margin": m.get("min_hydraulic_margin"),
        "min_transmission_angle_deg": m.get("min_transmission_angle_deg"),
        "gait_min_transmission_angle_deg": m.get("gait_min_transmission_angle_deg"),
        "min_stroke_distance_m": m.get("min_stroke_distance_m"),
        "workspace_x_extent_m": m.get("workspace_x_extent_m"),
        "workspace_z_extent_m": m.get("workspace_z_extent_m"),
        "variables": dict(zip(problem.names, map(float, e.x), strict=True)),
    }
    return out


def _write_design(problem: DesignProblem, e: DesignEvaluation, folder: Path, label: str) -> Path:
    folder.mkdir(exist_ok=True)
    params = problem.parameters(e.x)
    exact = {v.key: float(value) for v, value in zip(problem.variables, e.x, strict=True)}
    header = (
        f"leg_pin design: {label}\n"
        f"peak force {e.F[0]:.1f} N, eta {e.F[1]:.5f} (problem {problem.source})\n"
        "Parameter file for --params (the paper's masses and strokes, this geometry)."
    )
    write_atomic(folder / PARAMS_NAME, parameters_yaml(params, exact, header))
    write_atomic(folder / URDF_NAME, build_urdf(params))
    write_atomic(folder / SIDECAR_NAME, build_sidecar())
    return folder / PARAMS_NAME


def _front_figure(run: DesignRun, baseline: DesignEvaluation, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    feasible = np.array([e.F for e in run.evaluations if e.feasible]).reshape(-1, 2)
    front = np.array([e.F for e in run.pareto()]).reshape(-1, 2)
    fig, ax = plt.subplots(figsize=(7, 5))
    if len(feasible):
        ax.scatter(feasible[:, 0] / 1e3, feasible[:, 1], s=8, c="0.7", label="feasible designs")
    if len(front):
        ax.plot(front[:, 0] / 1e3, front[:, 1], "o-", c="tab:blue", ms=5, label="Pareto front")
    status = "feasible" if baseline.feasible else "infeasible: " + ", ".join(baseline.violated)
    ax.plot(baseline.F[0] / 1e3, baseline.F[1], "r*", ms=14, label=f"paper's design ({status})")
    ax.set_xlabel("peak cylinder force over the Fig. 5 gait set [kN]")
    ax.set_ylabel("eta, mean of the nominal trots [-]")
    ax.set_title(f"NSGA-II, {len(run.evaluations)} evaluations, seed {run.seed}")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)


def _pareto_csv(run: DesignRun, files: dict[int, Path], out: Path) -> str:
    problem = run.problem
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    metric_names = sorted(run.pareto()[0].metrics) if run.pareto() else []
    writer.writerow(["evaluation", *problem.names, "peak_force_n", "eta", *metric_names, "params_file"])
    for i in run.pareto_indices():
        e = run.evaluations[i]
        path = files.get(i)
        writer.writerow(
            [i, *(repr(float(v)) for v in e.x), repr(float(e.F[0])), repr(float(e.F[1]))]
            + [repr(float(e.metrics[k])) for k in metric_names]
            + ["" if path is None else str(path.relative_to(out))]
        )
    return buffer.getvalue()


def _row(label: str, e: DesignEvaluation) -> str:
    m = e.metrics
    status = "yes" if e.feasible else "no (" + ", ".join(e.violated) + ")"
    return (
        f"| {label} | {e.F[0]:,.0f} | {m['peak_force_upper_n']:,.0f} / {m['peak_force_lower_n']:,.0f} / "
        f"{m['peak_force_swing_n']:,.0f} | {e.F[1]:.4f} | {100 * m['min_hydraulic_margin']:.1f} % | "
        f"{m['min_transmission_angle_deg']:.2f} deg | {m['gait_min_transmission_angle_deg']:.1f} deg | "
        f"{1e3 * m['min_stroke_distance_m']:.1f} mm | {1e3 * m['workspace_x_extent_m']:.0f} x "
        f"{1e3 * m['workspace_z_extent_m']:.0f} mm | {status} |"
    )


def report_markdown(run: DesignRun, baseline: DesignEvaluation, chosen, checks, files, timings) -> str:
    """The Markdown report of a run (see the module docstring)."""
    problem = run.problem
    c, pg = problem.constraints, problem.peak_gaits
    lines = [
        "# Design of the hybrid leg: NSGA-II on the paper's gait set",
        "",
        f"{len(run.evaluations)} evaluations (budget {run.budget}), seed {run.seed}, {run.generations} generations, "
        f"population {max(2, min(problem.pop_size, run.budget))}, on {run.backend}; {run.seconds:.2f} s."
        + (" **Interrupted (Ctrl-C): results of the evaluations that finished.**" if run.interrupted else ""),
        f"Feasible designs: {sum(e.feasible for e in run.evaluations)}; Pareto set: {len(run.pareto_indices())}.",
        "",
        "Objectives (minimised): the peak |cylinder force| over the Fig. 5 gait set (straight steps "
        f"{', '.join(f'{s:g}' for s in pg.straight_steps_m)} m at {pg.straight_lift_m:g} m "
        f"lift, lateral steps {', '.join(f'{s:g}' for s in pg.lateral_steps_m)} m at "
        f"{pg.lateral_lift_m:g} m lift, {pg.samples} instants per cycle, hand model) and "
        "the mean energy index eta (|tau ldot|) of the nominal trots "
        + ", ".join(f"{d} {s:g} m / lift {h:g} m" for d, s, h in problem.trots.cases)
        + ".",
        f"Constraints: stroke margin >= {1e3 * c.stroke_margin_m:g} mm along every gait; transmission angle >= "
        f"{c.min_transmission_angle_deg:g} deg over every whole stroke (distance from the dead points); workspace >= "
        f"{1e3 * c.workspace_x_extent_m:g} mm along X and >= {1e3 * c.workspace_z_extent_m:g} mm of height; hydraulic "
        f"force margin >= {c.min_hydraulic_margin:g} at {problem.cylinder.supply_pa / 1e6:g} MPa, "
        f"{1e3 * problem.cylinder.bore_m:g} mm bore / {1e3 * problem.cylinder.rod_m:g} mm rod.",
        "",
        "## The paper's design against the chosen Pareto designs",
        "",
        "| design | peak force [N] | upper / lower / swing peak [N] | eta | hydraulic margin | transmission angle "
        "(whole stroke) | transmission angle (gaits) | stroke margin | workspace X x Z | feasible |",
        "|---|---|---|---|---|---|---|---|---|---|",
        _row("paper", baseline),
    ]
    for label, i in chosen:
        lines.append(
            _row(f"{label} ([{files[i].parent.name}]({files[i].parent.name}/{PARAMS_NAME}))", run.evaluations[i])
        )
    lines += [
        "",
        "## Variables",
        "",
        "| variable | bounds | paper | " + " | ".join(label for label, _ in chosen) + " |",
    ]
    lines.append("|---|---|---|" + "---|" * len(chosen))
    for k, v in enumerate(problem.variables):
        values = " | ".join(f"{run.evaluations[i].x[k]:.4f}" for _, i in chosen)
        lines.append(f"| {v.name} | [{v.lower:g}, {v.upper:g}] | {baseline.x[k]:.4f} | {values} |")
    lines += ["", "## Cross-check of each chosen design", ""]
    lines.append(
        f"Forces of the gait set and the trots by the hand model against the Pinocchio model built from the design's "
        f"own generated URDF (`{URDF_NAME}` in its folder); accepted if the largest difference is <= "
        f"{CROSSCHECK_RTOL:g} of the largest force."
    )
    lines += ["", "| design | model | samples | max relative difference | passed |", "|---|---|---|---|---|"]
    for (label, _), design_checks in zip(chosen, checks, strict=True):
        for check in design_checks:
            lines.append(
                f"| {label} | {check.model} | {check.samples} | {check.max_rel_error:.2e} | "
                f"{'yes' if check.passed else 'NO'} |"
            )
    if VIRTUAL_PROTOTYPE_MODEL not in available_models():
        lines += [
            "",
            f"The MuJoCo virtual prototype (model `{VIRTUAL_PROTOTYPE_MODEL}`) is not registered yet: not run.",
        ]
    lines += [
        "",
        "## Files",
        "",
        f"`{PARETO_CSV}` (the Pareto set), `{FRONT_PNG}` (the front, paper's design marked), ",
    ]
    lines[-1] += (
        f"one folder per Pareto design with `{PARAMS_NAME}` (for `--params`), `{URDF_NAME}` and `{SIDECAR_NAME}`."
    )
    lines += ["", "## Timings (this machine, shared)", ""]
    lines += [f"* {name}: {seconds:.2f} s" for name, seconds in timings.items()]
    return "\n".join(lines) + "\n"


def write_outputs(run: DesignRun, out: Path, crosscheck_models: tuple[str, ...] = ("pinocchio",)) -> dict:
    """Write every output of a run into ``out`` and return the JSON summary.

    Returns:
        ``{"baseline": {...}, "pareto": [{"params_file": ..., "peak_force_n": ..., ...}], "evaluations": N, ...}``.
    """
    import time

    out = output_folder(out)
    problem = run.problem
    timings = {"optimisation": run.seconds}
    t0 = time.perf_counter()
    baseline = evaluate_design(problem, problem.baseline_x())
    front = run.pareto_indices()
    width = max(2, len(str(len(front))))
    files = {
        i: _write_design(problem, run.evaluations[i], out / f"design_{k:0{width}d}", f"Pareto design {k}")
        for k, i in enumerate(front)
    }
    write_atomic(out / PARETO_CSV, _pareto_csv(run, files, out))
    _front_figure(run, baseline, out / FRONT_PNG)
    timings["files and figure"] = time.perf_counter() - t0
    chosen = chosen_designs(run)
    t0 = time.perf_counter()
    models = tuple(crosscheck_models) + (
        (VIRTUAL_PROTOTYPE_MODEL,) if VIRTUAL_PROTOTYPE_MODEL in available_models() else ()
    )
    checks = [[crosscheck(problem, run.evaluations[i].x, m) for m in models] for _, i in chosen]
    timings["cross-checks"] = time.perf_counter() - t0
    write_atomic(out / REPORT_NAME, report_markdown(run, baseline, chosen, checks, files, timings))
    pareto = []
    for i in front:
        entry = {"params_file": str(files[i]), **_design_summary(problem, run.evaluations[i])}
        entry["chosen"] = next((label for label, j in chosen if j == i), None)
        pareto.append(entry)
    chosen_checks = {
        label: [{"model": ch.model, "max_rel_error": ch.max_rel_error, "passed": ch.passed} for ch in design_checks]
        for (label, _), design_checks in zip(chosen, checks, strict=True)
    }
    return {
        "baseline": _design_summary(problem, baseline),
        "pareto": pareto,
        "evaluations": len(run.evaluations),
        "feasible_evaluations": sum(e.feasible for e in run.evaluations),
        "budget": run.budget,
        "seed": run.seed,
        "generations": run.generations,
        "interrupted": run.interrupted,
        "backend": run.backend,
        "seconds": run.seconds,
        "crosscheck": chosen_checks,
        "report": str(out / REPORT_NAME),
        "constraints": list(CONSTRAINT_NAMES),
    }
