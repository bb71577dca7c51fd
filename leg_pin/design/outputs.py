"""What a design run writes: Pareto CSV, front PNG, parameter YAML, URDF, report and JSON summary.

The Pareto set (CSV, columns of :func:`pareto_columns`, each once), the front (PNG), each design's
parameter YAML, URDF and loop sidecar, ``report.md`` (its text: :mod:`.report`) and the JSON
summary (per design its violated constraints and, per cylinder, every violation's sentence).

Every file is written atomically (:func:`leg_pin._util.atomic.write_atomic` / ``save_figure``). The
report compares the paper's design with a few chosen Pareto designs (the least of each objective,
e.g. least peak force and least eta, and the compromise closest to the ideal point of the
normalised front) and cross-checks
each chosen design's forces with the Pinocchio model built from its own generated URDF
(:func:`leg_pin.dynamics.get_model`, ``"pinocchio"``, to 1e-9) and, on request, runs each
chosen design's validation and straight gaits through the MuJoCo virtual prototype
(:func:`prototype_checks`: the paper's ADAMS check, 17 N and 1 mm targets).
"""

from __future__ import annotations

import csv
import dataclasses
import io
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .._util.atomic import save_figure, write_atomic
from .._util.figures import legend_outside
from ..analysis.validation.compare import compare_models
from ..errors import OutputPathError
from ..model.params import parameters_yaml
from ..model.urdf import SIDECAR_NAME, URDF_NAME, build_sidecar, build_urdf
from ._checks import CrossCheck, PrototypeCheck
from ._constraints import CYLINDERS
from ._files import (
    CROSSCHECK_RTOL,
    DESIGN_FOLDER_PATTERN,
    FRONT_PNG,
    PARAMS_NAME,
    PARETO_CSV,
    REPORT_NAME,
)
from .evaluate import DesignEvaluation, _template, evaluate_design
from .nsga2 import DesignRun
from .problem import CONSTRAINT_NAMES, DesignProblem
from .report import design_report_markdown

__all__ = [
    "CROSSCHECK_RTOL",
    "DESIGN_FOLDER_PATTERN",
    "FRONT_PNG",
    "PARAMS_NAME",
    "PARETO_CSV",
    "REPORT_NAME",
    "CrossCheck",
    "PrototypeCheck",
    "chosen_designs",
    "crosscheck",
    "design_report_markdown",
    "make_output_folder",
    "pareto_columns",
    "prototype_checks",
    "write_outputs",
]
#: Instants per period of the virtual prototype's gaits in the report.
VIRTUAL_PROTOTYPE_INSTANTS = 2001


def make_output_folder(path: Path) -> Path:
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
    err = compare_models(
        p, tpl.v, tpl.a, tpl.f_ground, params=params, other=model
    ).relative_force_difference
    return CrossCheck(model, len(p), err, err <= CROSSCHECK_RTOL)


def prototype_checks(
    problem: DesignProblem,
    x: Sequence[float] | np.ndarray,
    instants: int = VIRTUAL_PROTOTYPE_INSTANTS,
) -> list[PrototypeCheck]:
    """The paper's ADAMS check of design ``x``, redone with the MuJoCo virtual prototype.

    Args:
        problem: The design problem.
        x: A design whose gaits are inside the workspace.
        instants: Instants per gait period of the simulated gaits.
    """
    from ..analysis.validation.virtual_prototype import STRAIGHT_GAIT, run_check
    from ..dynamics.mujoco import MujocoModel
    from ..motion.gait import GaitSpec

    params = problem.parameters(x)
    model = MujocoModel(params)
    out = []
    for name, spec in (("validation", GaitSpec()), ("straight", STRAIGHT_GAIT)):
        check = run_check(
            name, dataclasses.replace(spec, height_m=params.nominal_height), instants, params, model
        )
        diff = check.max_force_difference_n
        out.append(
            PrototypeCheck(
                name,
                (float(diff[0]), float(diff[1]), float(diff[2])),
                check.max_path_error_m,
                check.meets_targets,
            )
        )
    return out


def chosen_designs(run: DesignRun) -> list[tuple[str, int]]:
    """(label, index into ``run.evaluations``) of distinct Pareto designs.

    The least of each objective (``"least peak force"``, ``"least eta"``, ...) and the compromise:
    up to one more than there are objectives.
    """
    front = run.pareto_indices()
    if not front:
        return []
    F = np.array([run.evaluations[i].F for i in front])
    span = np.where(F.max(axis=0) > F.min(axis=0), F.max(axis=0) - F.min(axis=0), 1.0)
    knee = int(np.argmin(np.linalg.norm((F - F.min(axis=0)) / span, axis=1)))
    labels = [o.label for o in run.problem.objective_specs]
    picks = [(f"least {labels[0]}", 0)]  # the front is sorted by the first objective
    picks += [(f"least {label}", int(np.argmin(F[:, k]))) for k, label in enumerate(labels) if k]
    picks.append(("compromise", knee))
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
        **{name: float(value) for name, value in zip(problem.objectives, e.F, strict=True)},
        "feasible": e.feasible,
        "violated": list(e.violated),
        "violations": list(e.violations),
        "min_hydraulic_margin": m.get("min_hydraulic_margin"),
        "min_transmission_angle_deg": m.get("min_transmission_angle_deg"),
        **{
            f"min_transmission_angle_{c}_deg": m.get(f"min_transmission_angle_{c}_deg")
            for c in CYLINDERS
        },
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
    values = ", ".join(
        o.header_text(float(f)) for o, f in zip(problem.objective_specs, e.F, strict=True)
    )
    sized = " and cylinder" if problem.hydraulic_names else ""
    header = (
        f"leg_pin design: {label}\n"
        f"{values} (problem {problem.source})\n"
        "Parameter file for --params (the starting leg's masses and strokes, "
        f"this geometry{sized})."
    )
    write_atomic(folder / PARAMS_NAME, parameters_yaml(params, exact, header))
    write_atomic(folder / URDF_NAME, build_urdf(params))
    write_atomic(folder / SIDECAR_NAME, build_sidecar())
    return folder / PARAMS_NAME


def _front_figure(run: DesignRun, baseline: DesignEvaluation, path: Path) -> None:
    """The front (the first two objectives), the feasible designs and the starting design.

    Written as PNG, PDF or SVG by the path's extension; the legend sits below the axes.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # the first two objectives (a front of three or four is shown as its projection: no line)
    ox, oy = run.problem.objective_specs[:2]
    n = len(run.problem.objectives)
    feasible = np.array([e.F for e in run.evaluations if e.feasible]).reshape(-1, n)
    front = np.array([e.F for e in run.pareto()]).reshape(-1, n)
    dx, dy = ox.axis_divisor, oy.axis_divisor
    fig, ax = plt.subplots(figsize=(7, 5.6))
    if len(feasible):
        ax.scatter(feasible[:, 0] / dx, feasible[:, 1] / dy, s=8, c="0.7", label="feasible designs")
    if len(front):
        style = "o-" if n == 2 else "o"
        ax.plot(front[:, 0] / dx, front[:, 1] / dy, style, c="tab:blue", ms=5, label="Pareto front")
    status = "feasible" if baseline.feasible else "infeasible: " + ", ".join(baseline.violated)
    ax.plot(
        baseline.F[0] / dx,
        baseline.F[1] / dy,
        "r*",
        ms=14,
        label=f"{run.problem.starting_design.removeprefix('the ')} ({status})",
    )
    ax.set_xlabel(ox.axis)
    ax.set_ylabel(oy.axis)
    shown = f"; the first 2 of {n} objectives" if n > 2 else ""
    ax.set_title(f"NSGA-II, {len(run.evaluations)} evaluations, seed {run.seed}{shown}")
    ax.grid(True, alpha=0.3)
    legend_outside(ax, "below", ncol=2)
    fig.subplots_adjust(left=0.12, right=0.97, top=0.93, bottom=0.24)
    save_figure(fig, path)
    plt.close(fig)


def pareto_columns(run: DesignRun) -> list[str]:
    """The columns of ``pareto.csv``, each once.

    ``evaluation``, the design variables (the problem file's names), the problem's objectives (by
    default ``peak_force_n`` and ``eta``), every other measure of
    :func:`~leg_pin.design.evaluate.evaluate_design` (sorted by name; the objectives are measures
    too and are not repeated), ``params_file``.

    Args:
        run: The optimisation run.
    """
    front = run.pareto()
    objectives = run.problem.objectives
    metrics = sorted(set(front[0].metrics) - set(objectives)) if front else []
    return ["evaluation", *run.problem.names, *objectives, *metrics, "params_file"]


#: Unit of a column by the suffix of its name (the project names quantities with their units).
_UNIT_SUFFIXES = (("_m3_s", "m^3/s"), ("_deg", "deg"), ("_m", "m"), ("_n", "N"), ("_w", "W"))


def column_unit(name: str) -> str:
    """The unit of a ``pareto.csv`` column, from its name's suffix.

    ``_m`` metres, ``_deg`` degrees, ``_n`` newtons, ``_w`` watts, ``_m3_s`` cubic metres per
    second; ``evaluation`` and ``params_file`` are labels (``-``); a name with none of these
    suffixes is a ratio (``1``: eta, the margins and fractions).

    Args:
        name: The column's name.
    """
    if name in ("evaluation", "params_file"):
        return "-"
    return next((unit for suffix, unit in _UNIT_SUFFIXES if name.endswith(suffix)), "1")


def _pareto_csv(run: DesignRun, files: dict[int, Path], out: Path) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    columns = pareto_columns(run)
    metric_names = columns[1 + len(run.problem.names) + len(run.problem.objectives) : -1]
    buffer.write("# units: " + ",".join(column_unit(c) for c in columns) + "\n")
    writer.writerow(columns)
    for i in run.pareto_indices():
        e = run.evaluations[i]
        path = files.get(i)
        writer.writerow(
            [i, *(repr(float(v)) for v in e.x), *(repr(float(f)) for f in e.F)]
            + [repr(float(e.metrics[k])) for k in metric_names]
            + ["" if path is None else str(path.relative_to(out))]
        )
    return buffer.getvalue()


def _write_files(run: DesignRun, baseline: DesignEvaluation, out: Path) -> dict[int, Path]:
    """Each Pareto design's folder, the Pareto CSV and the front figure.

    Returns the parameter file by evaluation.
    """
    front = run.pareto_indices()
    width = max(2, len(str(len(front))))
    files = {
        i: _write_design(
            run.problem, run.evaluations[i], out / f"design_{k:0{width}d}", f"Pareto design {k}"
        )
        for k, i in enumerate(front)
    }
    write_atomic(out / PARETO_CSV, _pareto_csv(run, files, out))
    _front_figure(run, baseline, out / FRONT_PNG)
    return files


def _summary(
    run: DesignRun,
    baseline: DesignEvaluation,
    chosen: list[tuple[str, int]],
    checks: list[list[CrossCheck]],
    prototypes: list[list[PrototypeCheck]] | None,
    files: dict[int, Path],
    names: tuple[Path, Path],
) -> dict:
    """The JSON summary (``names``: the folder written into and the folder it is shown as)."""
    out, shown = names
    problem = run.problem
    pareto = []
    for i in run.pareto_indices():
        entry = {
            "params_file": str(shown / files[i].relative_to(out)),
            **_design_summary(problem, run.evaluations[i]),
        }
        entry["chosen"] = next((label for label, j in chosen if j == i), None)
        pareto.append(entry)
    chosen_checks = {
        label: [
            {"model": ch.model, "max_rel_error": ch.max_rel_error, "passed": ch.passed}
            for ch in design_checks
        ]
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
        "virtual_prototype": None
        if prototypes is None
        else {
            label: [dataclasses.asdict(r) for r in rows]
            for (label, _), rows in zip(chosen, prototypes, strict=True)
        },
        "report": str(shown / REPORT_NAME),
        "objectives": list(problem.objectives),
        "constraints": list(CONSTRAINT_NAMES),
    }


def write_outputs(
    run: DesignRun,
    out: Path,
    crosscheck_models: tuple[str, ...] = ("pinocchio",),
    virtual_prototype: bool = False,
    shown_as: Path | None = None,
) -> dict:
    """Write every output of a run into ``out`` and return the JSON summary.

    To replace a previous run's folder as a whole (no stale ``design_NN``, nothing half-written),
    write into the staging folder of :func:`leg_pin._util.folder.folder_unit` and name the final
    folder as ``shown_as``.

    Args:
        run: The optimisation run.
        out: Output folder (created if missing; its parent must exist).
        crosscheck_models: Exact models whose forces must agree with the hand model's to 1e-9.
        virtual_prototype: Also run each chosen design through the MuJoCo virtual prototype
            (:func:`prototype_checks`, about 5 s per design).
        shown_as: The folder the summary names as holding the files (default ``out``).

    Returns:
        ``{"baseline": {...}, "pareto": [{"params_file": ..., "peak_force_n": ..., ...}],
        "evaluations": N, ...}`` (each design's objectives under their names, ``"objectives"``
        lists them).
    """
    import time

    out = make_output_folder(out)
    problem = run.problem
    timings = {"optimisation": run.seconds}
    t0 = time.perf_counter()
    baseline = evaluate_design(problem, problem.baseline_x())
    files = _write_files(run, baseline, out)
    timings["files and figure"] = time.perf_counter() - t0
    chosen = chosen_designs(run)
    t0 = time.perf_counter()
    checks = [
        [crosscheck(problem, run.evaluations[i].x, m) for m in crosscheck_models] for _, i in chosen
    ]
    timings["cross-checks"] = time.perf_counter() - t0
    prototypes = None
    if virtual_prototype:
        t0 = time.perf_counter()
        prototypes = [prototype_checks(problem, run.evaluations[i].x) for _, i in chosen]
        timings["virtual prototype"] = time.perf_counter() - t0
    write_atomic(
        out / REPORT_NAME,
        design_report_markdown(run, baseline, chosen, checks, files, timings, prototypes),
    )
    shown = out if shown_as is None else Path(shown_as)
    return _summary(run, baseline, chosen, checks, prototypes, files, (out, shown))
