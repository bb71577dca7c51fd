"""The study's Markdown report: one function per section, every table generated from the runs.

Nothing in the report is written by hand; the file is written atomically (temporary file, then
rename).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ..._util.atomic import write_atomic
from ...dynamics.base import CYLINDERS
from ...errors import LegPinError
from ...model.params import Geometry, default_parameters
from ._format import CYLINDER_LABELS as _LABELS
from ._format import mm_value as _mm
from ._format import table as _table
from .claims import ClaimVerdict
from .criteria import FLAT_RATIO, LIFT_RTOL, LINEAR_R2, MINIMUM_WINDOW_M, TOUCHDOWN_RTOL
from .results import StudyResults
from .sensitivity import SensitivityRow, robust_claims
from .supply_claims import judge_supply_claims
from .sweeps import convergence_nodes
from .tables import (
    claims_table,
    energy_rows,
    failure_lines,
    grouped_failures,
    hydraulic_rows,
    key_numbers_table,
    lift_rows,
    peak_rows,
    sensitivity_changes,
    sensitivity_table,
    supply_claims_table,
)

#: Report file name written by :func:`write_report`.
REPORT_NAME = "report.md"


#: The geometry the paper publishes (the rest of the parameter file is assumed).
_PUBLISHED = ("l", "l1", "l5", "l3", "l6", "theta3", "gamma", "gamma_prime")


def _geometry_origin(geometry: Geometry) -> str:
    """The header's words on the geometry.

    The paper's, or which published lengths and angles this leg changes.
    """
    paper = default_parameters().geometry
    changed = [name for name in _PUBLISHED if getattr(geometry, name) != getattr(paper, name)]
    if not changed:
        return "the paper's published geometry otherwise"
    return (
        f"the paper's published geometry otherwise, except {', '.join(changed)} "
        "(your parameter file's)"
    )


def _setup_section(results: StudyResults) -> list[str]:
    """Title, leg parameters and how the sweeps are computed."""
    s, p = results.settings, results.params
    g = p.geometry
    return [
        "# The paper's analyses (Fig. 5-7) reproduced and judged",
        "",
        f"Model: **{results.model}**. Leg parameters: l7 = {_mm(g.l7)} mm, l9 = {_mm(g.l9)} mm, "
        f"l10 = {1000 * g.l10:.1f} mm (assumed), total leg mass {p.inertia.total_mass():.2f} kg "
        f"(assumed), nominal stance height {p.nominal_height:.2f} m (assumed); "
        f"{_geometry_origin(g)}.",
        "",
        f"* Fig. 5 gaits: swing {s.swing_s:g} s, stance {s.stance_s:g} s, stance load "
        f"{s.load_n:g} N (the validation case's timing); {s.peak_samples} equally spaced instants "
        "per cycle, touchdown on the grid.",
        "* Energy index eta = PE / (m g L1) (eq. 107-108): trot of four identical legs, period "
        f"{s.period_s:g} s (swing = stance = {s.period_s / 2:g} s), diagonal pairs half a period "
        "apart, so every leg contributes the same integral over a period; L1 = step (the body "
        f"advances one step per period); m g = 2 x {s.load_n:g} N = {2 * s.load_n:g} N (two stance "
        "legs); PE = sum over 4 legs and 3 cylinders of the integral of |tau ldot| (hydraulic "
        "cylinders recover nothing; the signed integral is shown beside it).",
        "* Integration: two-point Gauss-Legendre on the four smooth phase segments (no node on the "
        "acceleration jumps at mid-swing, touchdown, mid-stance), kink-aware for |tau ldot|; "
        f"{s.energy_samples} nodes per period.",
    ]


def _measured_section(
    results: StudyResults,
    timings: dict[str, float] | None,
    crosscheck: dict[str, tuple[float, float, float]] | None,
) -> list[str]:
    """Measured convergence, model cross-check and wall times (bullets; empty if none given)."""
    s = results.settings
    lines: list[str] = []
    if results.convergence:
        worst = max(results.convergence.values())
        lines.append(
            f"* Convergence, measured: {s.energy_samples} against "
            f"{convergence_nodes(s.energy_samples)} nodes per period changes eta by at most "
            + ", ".join(f"{v:.1e} ({k})" for k, v in results.convergence.items())
            + f" relative (worst {worst:.1e})."
        )
    if crosscheck:
        rel = {k: abs(b - a) / abs(a) for k, (_, a, b) in crosscheck.items()}
        other = "pinocchio" if results.model == "hand" else "hand"
        lines.append(
            "* Cross-check, measured: eta of the middle point of each sweep with the "
            f"{other} model differs by "
            + ", ".join(f"{rel[k]:.1e} ({k}, {_mm(v)} mm)" for k, (v, _, _) in crosscheck.items())
            + " relative."
        )
    if timings:
        lines.append(
            "* Wall time, measured: "
            + ", ".join(f"{k} {v:.2f} s" for k, v in timings.items())
            + "."
        )
    return lines


def _claims_section(verdicts: Sequence[ClaimVerdict], figures: dict[str, str] | None) -> list[str]:
    """The criteria, the verdict table and the links to the figures."""
    lines = [
        "",
        "## Claims verdict",
        "",
        "Criteria (named constants of `leg_pin.analysis.study.criteria`): a peak is at touchdown "
        f"if the force at touchdown is within {100 * TOUCHDOWN_RTOL:g} % of the cycle's peak; "
        f"independent of the lift if the peak varies by at most {100 * LIFT_RTOL:g} % over the "
        "lifts tried; increasing/decreasing means at every step of the sweep; a curve flattens at "
        f"700-900 mm if its slope there is below {FLAT_RATIO:g} x its mean slope; almost linear "
        f"means a straight-line fit with R^2 >= {LINEAR_R2:g}; a minimum is near 100 mm if the "
        "parabola through the smallest sample and its neighbours has its vertex within "
        f"{_mm(MINIMUM_WINDOW_M)} mm of 100 mm. A claim with several parts holds if all hold, "
        "partly if some do.",
        "",
        *claims_table(verdicts),
        "",
    ]
    if figures:
        lines += ["Figures: " + ", ".join(f"[{k}]({v})" for k, v in figures.items()) + ".", ""]
    return lines


def _supply_claims_section(results: StudyResults) -> list[str]:
    """Claims 4a-4d judged again with the supply-power index eta_hyd, and why a trend can flip."""
    c = results.settings.cylinder_for(results.params)
    supply = judge_supply_claims(results)
    held = [v.claim for v in supply if v.verdict == v.mechanical]
    changed = [
        f"{v.claim} ({v.mechanical} -> {v.verdict})" for v in supply if v.verdict != v.mechanical
    ]
    return [
        "### The energy claims with supply power (beyond the paper)",
        "",
        "The paper's eta counts the cylinders' mechanical power |tau ldot|. A valve-controlled "
        "cylinder fed from a constant-pressure supply draws p_s Q instead (Q = A_cap ldot "
        "extending, A_ann |ldot| retracting) whatever its force: the flow follows the cylinder "
        "speeds, not the forces, and the valve throttles the difference p_s Q - tau ldot. Over a "
        "period the net stroke is 0, so the supply energy is p_s V, V = (A_cap + A_ann)/2 x the "
        "stroke travelled, and eta_hyd = p_s V / (m g L1) tracks the stroke rates; the forces, "
        "hence the masses, do not enter it. A lightly loaded cylinder that moves far (the swing "
        "cylinder in lateral walking) draws as much per stroke as a loaded one, and its valve "
        "throttles what its force does not use. A trend of eta that comes from forces growing "
        "along the sweep (PE's lambda^2 term in lateral walking: the swing cylinder's force and "
        "speed both grow with the step) can therefore flip. Below, the criteria of the claims "
        "table applied to eta_hyd (4 legs' quasi-static int p_s Q dt / (m g L1); cylinders: bore "
        f"{1000 * c.bore_m:g} mm, rod {1000 * c.rod_m:g} mm, supply {c.supply_pa / 1e6:g} MPa, "
        "the leg parameters' `hydraulics.cylinder`); the trend sign is that of eta_hyd's change "
        "from the sweep's first point to its last.",
        "",
        *supply_claims_table(supply),
        "",
        "With supply power, same verdict as the mechanical eta: "
        + (", ".join(f"claim {k}" for k in held) or "none")
        + "; changed: "
        + (", ".join(f"claim {k}" for k in changed) or "none")
        + ".",
        "",
    ]


def _peak_section(results: StudyResults) -> list[str]:
    """Fig. 5: per-sweep peak tables and the lift-independence table."""
    s = results.settings
    return [
        "## Peak-force study (Fig. 5)",
        "",
        f"Straight walking, lift {_mm(s.fig5_straight_lift_m)} mm. Per cylinder: peak |tau|, when, "
        "where in the cycle, and the force at touchdown; last column: largest |tau| of any "
        "cylinder in the swing phase [N].",
        "",
        *_table(
            ["step [mm]", *(_LABELS[c] for c in CYLINDERS), "swing-phase peak [N]"],
            peak_rows(results, "fig5_straight"),
        ),
        "",
        f"Lateral walking, lift {_mm(s.fig5_lateral_lift_m)} mm.",
        "",
        *_table(
            ["step [mm]", *(_LABELS[c] for c in CYLINDERS), "swing-phase peak [N]"],
            peak_rows(results, "fig5_lateral"),
        ),
        "",
        "Lift-height independence: range of each cylinder's peak over the lifts (relative spread), "
        "and of the swing-phase peak.",
        "",
        *_table(
            [
                "walking",
                "step [mm]",
                "lifts [mm] (points)",
                *(_LABELS[c] + " peak [N]" for c in CYLINDERS),
                "swing-phase peak [N]",
            ],
            lift_rows(results),
        ),
        "",
    ]


def _energy_section(results: StudyResults) -> list[str]:
    """Fig. 6 and 7: one energy table per sweep."""
    s = results.settings
    lines = [
        "## Energy index (Fig. 6, 7)",
        "",
        "Columns: eta from |tau ldot|; PE over one period, four legs [J]; eta from the signed tau "
        "ldot; work of the ground force on the four feet per period [J] (the signed PE equals "
        "minus this work); share of PE per cylinder upper / lower / swing [%]; hydraulic index "
        "eta_hyd (supply power p_s Q); peak supply flow of the four legs in trot [L/min].",
        "",
    ]
    titles = {
        "6a": f"Fig. 6a: straight, lift {_mm(s.fig6a_lift_m)} mm, over the step",
        "6b": f"Fig. 6b: straight, step {_mm(s.fig6b_step_m)} mm, over the lift",
        "7a": f"Fig. 7a: lateral, lift {_mm(s.fig7a_lift_m)} mm, over the step",
        "7b": f"Fig. 7b: lateral, step {_mm(s.fig7b_step_m)} mm, over the lift",
    }
    header = [
        "step or lift [mm]",
        "eta",
        "PE [J]",
        "eta signed",
        "ground work [J]",
        "share [%]",
        "eta_hyd",
        "peak flow [L/min]",
    ]
    for name, title in titles.items():
        lines += [f"{title}.", "", *_table(header, energy_rows(results, name)), ""]
    return lines


def _hydraulic_section(results: StudyResults) -> list[str]:
    """Chamber pressures, force margins, flows, and the hydraulic against the mechanical index."""
    c = results.settings.cylinder_for(results.params)
    lines = [
        "## Hydraulic view (beyond the paper)",
        "",
        f"Cylinders: bore {1000 * c.bore_m:g} mm, rod {1000 * c.rod_m:g} mm (cap area "
        f"{1e6 * c.cap_area_m2:.1f} mm^2, annulus {1e6 * c.annulus_area_m2:.1f} mm^2), supply "
        f"{c.supply_pa / 1e6:g} MPa, return {c.return_pa / 1e6:g} MPa: at most "
        f"{c.max_extend_force_n:.0f} N pushing and {c.max_retract_force_n:.0f} N pulling. Force "
        "margin = 1 - |tau| / (force available in that direction); the valve's pressure drop is "
        "not included, so the margin is an upper bound. Worst case over each Fig. 5 sweep:",
        "",
        *_table(
            [
                "walking",
                "cylinder",
                "highest chamber pressure needed",
                "least force margin",
                "peak flow [L/min]",
            ],
            hydraulic_rows(results),
        ),
        "",
    ]
    ratios = []
    for sweep in results.energy_sweeps.values():
        _, pts = sweep.ok()
        ratios += [pt.eta_hydraulic / pt.eta_abs for pt in pts if pt.eta_abs > 0]
    if ratios:
        lines += [
            "Over the energy sweeps the hydraulic index is "
            f"{min(ratios):.1f}-{max(ratios):.1f} times the mechanical one: a constant-pressure "
            "supply delivers p_s Q whatever the force, and the valves throttle the difference.",
            "",
        ]
    return lines


def _failures_section(results: StudyResults) -> list[str]:
    """The sweep points that could not be evaluated."""
    return ["## Sweep points not evaluated", "", *failure_lines(results), ""]


def _sensitivity_section(sensitivity: Sequence[SensitivityRow]) -> list[str]:
    """Verdicts per parameter set, key numbers, robust claims and the points not evaluated."""
    robust = robust_claims(sensitivity)
    lines = [
        "## Sensitivity to the data the paper did not publish",
        "",
        "Each row reruns every sweep with one change (resolution of the sensitivity runs: "
        f"{sensitivity[0].results.settings.peak_samples} instants per Fig. 5 cycle, "
        f"{sensitivity[0].results.settings.energy_samples} nodes per trot period). Points that "
        "leave the workspace are left out of that row's verdicts (last column).",
        "",
        *sensitivity_table(sensitivity),
        "",
        *key_numbers_table(sensitivity),
        "",
        "Robust (same verdict in every row): "
        + (", ".join(f"claim {k}" for k, v in robust.items() if v) or "none")
        + ". Dependent on unpublished data: "
        + (", ".join(f"claim {k}" for k, v in robust.items() if not v) or "none")
        + ".",
        "",
    ]
    lines += [*sensitivity_changes(sensitivity), ""]
    supply = [{v.claim: v.verdict for v in judge_supply_claims(row.results)} for row in sensitivity]
    same = {k: all(row[k] == verdict for row in supply) for k, verdict in supply[0].items()}
    lines += [
        "With supply power (eta_hyd), per row: "
        + "; ".join(
            f"{row.label} " + ", ".join(f"{k} {v}" for k, v in verdicts.items())
            for row, verdicts in zip(sensitivity, supply, strict=True)
        )
        + ". Same in every row: "
        + (", ".join(f"claim {k}" for k, v in same.items() if v) or "none")
        + "; dependent on unpublished data: "
        + (", ".join(f"claim {k}" for k, v in same.items() if not v) or "none")
        + ".",
        "",
    ]
    out_rows = [row for row in sensitivity if row.results.failures()]
    if out_rows:
        lines += [
            "Points not evaluated in the sensitivity runs (per sweep: the values, and the limit "
            "broken):",
            "",
        ]
        for row in out_rows:
            lines += [f"* {row.label}: {text}" for text in grouped_failures(row.results)]
        lines.append("")
    return lines


def report_markdown(
    results: StudyResults,
    verdicts: Sequence[ClaimVerdict],
    sensitivity: Sequence[SensitivityRow] | None = None,
    figures: dict[str, str] | None = None,
    timings: dict[str, float] | None = None,
    crosscheck: dict[str, tuple[float, float, float]] | None = None,
) -> str:
    """The report as Markdown text.

    Args:
        results: The baseline study.
        verdicts: :func:`~leg_pin.analysis.study.claims.judge_claims` of ``results``.
        sensitivity: Rows of :func:`~leg_pin.analysis.study.sensitivity.sensitivity_study` (None: no
            section).
        figures: Figure key -> file name (relative to the report), to be linked.
        timings: Stage -> wall time [s], reported as measured.
        crosscheck: :func:`~leg_pin.analysis.study.sweeps.model_crosscheck` of ``results`` (None: no
            line).

    Returns:
        The Markdown text, sections separated by blank lines.
    """
    lines = [
        *_setup_section(results),
        *_measured_section(results, timings, crosscheck),
        *_claims_section(verdicts, figures),
        *_supply_claims_section(results),
        *_peak_section(results),
        *_energy_section(results),
        *_hydraulic_section(results),
        *_failures_section(results),
    ]
    if sensitivity:
        lines += _sensitivity_section(sensitivity)
    return "\n".join(lines)


def write_report(path: Path, text: str) -> None:
    """Write the report atomically; the folder must exist."""
    path = Path(path)
    if not path.parent.is_dir():
        raise LegPinError(f"output folder {path.parent} does not exist")
    write_atomic(path, text if text.endswith("\n") else text + "\n")
