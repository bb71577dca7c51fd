"""Outputs of the study (:mod:`leg_pin.analysis.studies`): the figures of Fig. 5-7 and the Markdown report.

Every table of the report is generated from a :class:`~leg_pin.analysis.studies.StudyResults` and its
:class:`~leg_pin.analysis.studies.ClaimVerdict` list; nothing in it is written by hand. Files are written
atomically (temporary file, then rename).
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .._atomic import save_figure, write_atomic
from ..errors import LegPinError
from .energy import PointFailure
from .studies import (
    CYLINDERS,
    FLAT_RATIO,
    LIFT_RTOL,
    LINEAR_R2,
    MINIMUM_WINDOW_M,
    TOUCHDOWN_RTOL,
    ClaimVerdict,
    SensitivityRow,
    StudyResults,
    robust_claims,
)

#: Figure file names written by :func:`write_figures`.
FIGURES = {
    "fig5": "fig5_peak_forces.png",
    "fig6": "fig6_energy_straight.png",
    "fig7": "fig7_energy_lateral.png",
    "hydraulics": "hydraulics.png",
}
#: Report file name written by :func:`write_report`.
REPORT_NAME = "report.md"
_COLOURS = {"upper": "tab:blue", "lower": "tab:orange", "swing": "tab:green"}
_LABELS = {"upper": "upper (AB)", "lower": "lower (CD)", "swing": "swing (KN)"}


def _cell(text) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _table(header: Sequence[str], rows: Sequence[Sequence]) -> list[str]:
    lines = ["| " + " | ".join(_cell(h) for h in header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in rows]
    return lines


def _mm(x: float) -> str:
    return f"{1000 * x:.0f}"


# --------------------------------------------------------------------------------------------
# Markdown


def claims_table(verdicts: Sequence[ClaimVerdict]) -> list[str]:
    """The claims verdict table, one row per claim (Markdown lines)."""
    return _table(
        ("Claim", "The paper says", "This model gives", "Verdict", "Why"),
        [(v.claim, v.paper, v.model, f"**{v.verdict}**", v.why) for v in verdicts],
    )


def _peak_rows(results: StudyResults, name: str) -> list[list[str]]:
    sweep = results.peak_sweeps[name]
    rows = []
    for value, point in zip(sweep.values, sweep.points, strict=True):
        if isinstance(point, PointFailure):
            rows.append(
                [_mm(value), "outside the workspace" if point.reason == "workspace" else "singular", "", "", ""]
            )
            continue
        cells = [_mm(value)]
        for j in range(3):
            if not point.carries_force[j]:
                cells.append("0 (no force)")
                continue
            event = point.peak_event(j)
            if event == "stance interior":
                event = f"stance, {100 * point.peak_stance_fraction[j]:.0f} % in"
            cells.append(
                f"{point.peak_n[j]:.0f} N at t = {point.peak_time_s[j]:.3f} s ({event}); at touchdown "
                f"{point.touchdown_n[j]:.0f} N = {100 * point.touchdown_n[j] / point.peak_n[j]:.1f} %"
            )
        cells.append(f"{max(point.swing_peak_n):.0f}")
        rows.append(cells)
    return rows


def _lift_rows(results: StudyResults) -> list[list[str]]:
    rows = []
    for name, sweep in results.peak_sweeps.items():
        if not name.startswith("lift_"):
            continue
        x, pts = sweep.ok()
        if not pts:
            rows.append([sweep.direction, _mm(sweep.fixed), "no point evaluated", "", "", ""])
            continue
        peaks = np.array([p.peak_n for p in pts])
        swing = np.array([p.swing_peak_n.max() for p in pts])
        cells = [sweep.direction, _mm(sweep.fixed), f"{_mm(x.min())}-{_mm(x.max())} ({len(pts)})"]
        for j in range(3):
            lo, hi = peaks[:, j].min(), peaks[:, j].max()
            cells.append("0" if hi == 0 else f"{lo:.0f}-{hi:.0f} ({100 * (hi - lo) / hi:.2g} %)")
        cells.append(f"{swing.min():.0f}-{swing.max():.0f}")
        rows.append(cells)
    return rows


def _energy_rows(results: StudyResults, name: str) -> list[list[str]]:
    sweep = results.energy_sweeps[name]
    rows = []
    for value, point in zip(sweep.values, sweep.points, strict=True):
        if isinstance(point, PointFailure):
            rows.append([_mm(value), "outside the workspace" if point.reason == "workspace" else "singular"] + [""] * 6)
            continue
        share = point.leg_abs_J / point.leg_abs_J.sum() if point.leg_abs_J.sum() > 0 else np.zeros(3)
        rows.append(
            [
                _mm(value),
                f"{point.eta_abs:.4f}",
                f"{4 * point.leg_abs_J.sum():.1f}",
                f"{point.eta_signed:.2e}",
                f"{4 * point.ground_work_J:.2e}",
                " / ".join(f"{100 * s:.0f}" for s in share),
                f"{point.eta_hydraulic:.3f}",
                f"{60e3 * point.robot_peak_flow_m3_s:.1f}",
            ]
        )
    return rows


def _hydraulic_rows(results: StudyResults) -> list[list[str]]:
    rows = []
    for name in ("fig5_straight", "fig5_lateral"):
        sweep = results.peak_sweeps[name]
        x, pts = sweep.ok()
        if not pts:
            continue
        for j, cyl in enumerate(CYLINDERS):
            pressures = np.array([p.hydraulics.peak_pressure_pa[j] for p in pts])
            k = int(np.argmax(pressures))
            h = pts[k].hydraulics
            margins = np.array([p.hydraulics.min_margin[j] for p in pts])
            flows = np.array([p.hydraulics.peak_flow_m3_s[j] for p in pts])
            rows.append(
                [
                    sweep.direction,
                    _LABELS[cyl],
                    f"{h.peak_pressure_pa[j] / 1e6:.2f} MPa ({'cap' if h.peak_pressure_cap_side[j] else 'annulus'}, "
                    f"step {_mm(x[k])} mm, t = {h.peak_pressure_time_s[j]:.3f} s)",
                    f"{100 * margins.min():.1f} % (step {_mm(x[int(np.argmin(margins))])} mm)",
                    f"{60e3 * flows.max():.2f}",
                ]
            )
    return rows


def _failure_lines(results: StudyResults) -> list[str]:
    lines = []
    for sweep_name, value, failure in results.failures():
        lines.append(f"* {sweep_name}, value {_mm(value)} mm (point {failure.index}): {failure.message}")
    return lines or ["* none: every sweep point stays inside the workspace and away from singular configurations."]


def limit_broken(failure: PointFailure) -> str:
    """The limit named in a failure's message ("violates ..."), or the message itself."""
    match = re.search(r"violates (.+?)(;|$)", failure.message)
    return match.group(1) if match else failure.message


def _grouped_failures(results: StudyResults) -> list[str]:
    groups: dict[str, list] = {}
    for sweep_name, value, failure in results.failures():
        groups.setdefault(sweep_name, []).append((value, failure))
    out = []
    for sweep_name, items in groups.items():
        values = ", ".join(_mm(v) for v, _ in items)
        limits = sorted({limit_broken(f) for _, f in items})
        first = items[0][1]
        where = f"first at t = {first.time_s:.4g} s" if first.time_s is not None else ""
        out.append(f"{sweep_name}, values {values} mm ({len(items)} points): {'; '.join(limits)} ({where})")
    return out


def _sensitivity_changes(rows: Sequence[SensitivityRow]) -> list[str]:
    """Per claim whose verdict changes: in which rows, and which of its parts changed."""
    base = {v.claim: v for v in rows[0].verdicts}
    lines = []
    for claim, ref in base.items():
        changes = []
        for row in rows[1:]:
            v = next(x for x in row.verdicts if x.claim == claim)
            if v.verdict == ref.verdict:
                continue
            parts = [
                f"{name}: {'yes' if value else 'no' if value is not None else 'not evaluated'}"
                for name, value in v.parts.items()
                if ref.parts.get(name) != value
            ]
            changes.append(f"{row.label} -> {v.verdict}" + (f" ({'; '.join(parts)})" if parts else ""))
        if changes:
            lines.append(f"* claim {claim} ({rows[0].label}: {ref.verdict}): " + ", ".join(changes))
    return ["Verdict changes against the first row:", "", *lines] if lines else ["No verdict changes."]


def sensitivity_table(rows: Sequence[SensitivityRow]) -> list[str]:
    """Verdict of every claim for every parameter set, plus its out-of-workspace point count."""
    claims = [v.claim for v in rows[0].verdicts]
    body = []
    for row in rows:
        verdicts = {v.claim: v.verdict for v in row.verdicts}
        body.append([row.label] + [verdicts[c] for c in claims] + [str(len(row.results.failures()))])
    return _table(["Parameter set"] + [f"claim {c}" for c in claims] + ["points outside"], body)


def _key_numbers(row: SensitivityRow) -> list[str]:
    r = row.results

    def point_at(sweeps, name, which):
        sweep = sweeps[name]
        value = sweep.values[which]
        point = sweep.points[which]
        return value, None if isinstance(point, PointFailure) else point

    def peak(name, j):
        _, point = point_at(r.peak_sweeps, name, -1)
        return "-" if point is None else f"{point.peak_n[j]:.0f}"

    def eta(name, which):
        _, point = point_at(r.energy_sweeps, name, which)
        return "-" if point is None else f"{point.eta_abs:.3f}"

    _, last = point_at(r.peak_sweeps, "fig5_lateral", -1)
    ratio = "-"
    if last is not None and last.peak_n[2] > 0:
        ratio = f"{max(last.peak_n[0], last.peak_n[1]) / last.peak_n[2]:.1f}"
    x7, pts7 = r.energy_sweeps["7a"].ok()
    argmin = f"{_mm(x7[int(np.argmin([p.eta_abs for p in pts7]))])}" if pts7 else "-"
    if len(pts7) < len(r.energy_sweeps["7a"].values):
        argmin += f" (of {len(pts7)} points)"
    hyd = []
    for name in ("fig5_straight", "fig5_lateral"):
        _, pts = r.peak_sweeps[name].ok()
        if pts:
            hyd.append(min(p.hydraulics.min_margin.min() for p in pts))
    return [
        row.label,
        peak("fig5_straight", 0),
        peak("fig5_straight", 1),
        peak("fig5_lateral", 2),
        ratio,
        f"{eta('6a', 0)} / {eta('6a', -1)}",
        f"{eta('6b', 0)} / {eta('6b', -1)}",
        argmin,
        f"{eta('7b', 0)} / {eta('7b', -1)}",
        f"{100 * min(hyd):.0f}" if hyd else "-",
    ]


def key_numbers_table(rows: Sequence[SensitivityRow]) -> list[str]:
    """Key numbers behind the verdicts, per parameter set."""
    return _table(
        [
            "Parameter set",
            "upper peak, straight, largest step [N]",
            "lower peak, straight, largest step [N]",
            "swing peak, lateral, largest step [N]",
            "planar / swing peak, lateral, largest step",
            "eta 6a first / last point",
            "eta 6b first / last point",
            "7a smallest-eta step [mm]",
            "eta 7b first / last point",
            "least force margin, Fig. 5 [%]",
        ],
        [_key_numbers(row) for row in rows],
    )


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
        verdicts: :func:`~leg_pin.analysis.studies.judge_claims` of ``results``.
        sensitivity: Rows of :func:`~leg_pin.analysis.studies.sensitivity_study` (None: no section).
        figures: Figure key -> file name (relative to the report), to be linked.
        timings: Stage -> wall time [s], reported as measured.
        crosscheck: :func:`~leg_pin.analysis.studies.model_crosscheck` of ``results`` (None: no line).
    """
    s, p = results.settings, results.params
    g = p.geometry
    c = s.cylinder
    lines = [
        "# The paper's analyses (Fig. 5-7) reproduced and judged",
        "",
        f"Model: **{results.model}**. Leg parameters: l7 = {_mm(g.l7)} mm, l9 = {_mm(g.l9)} mm, "
        f"l10 = {1000 * g.l10:.1f} mm (assumed), total leg mass {p.inertia.total_mass():.2f} kg (assumed), nominal "
        f"stance height {p.nominal_height:.2f} m (assumed); the paper's published geometry otherwise.",
        "",
        f"* Fig. 5 gaits: swing {s.swing_s:g} s, stance {s.stance_s:g} s, stance load {s.load_n:g} N (the validation "
        f"case's timing); {s.peak_samples} equally spaced instants per cycle, touchdown on the grid.",
        f"* Energy index eta = PE / (m g L1) (eq. 107-108): trot of four identical legs, period {s.period_s:g} s "
        f"(swing = stance = {s.period_s / 2:g} s), diagonal pairs half a period apart, so every leg contributes the "
        f"same integral over a period; L1 = step (the body advances one step per period); m g = 2 x {s.load_n:g} N = "
        f"{2 * s.load_n:g} N (two stance legs); PE = sum over 4 legs and 3 cylinders of the integral of |tau ldot| "
        "(hydraulic cylinders recover nothing; the signed integral is shown beside it).",
        f"* Integration: two-point Gauss-Legendre on the four smooth phase segments (no node on the acceleration "
        f"jumps at mid-swing, touchdown, mid-stance), kink-aware for |tau ldot|; {s.energy_samples} nodes per period.",
    ]
    if results.convergence:
        worst = max(results.convergence.values())
        lines.append(
            f"* Convergence, measured: doubling the nodes to {2 * s.energy_samples} changes eta by at most "
            + ", ".join(f"{v:.1e} ({k})" for k, v in results.convergence.items())
            + f" relative (worst {worst:.1e})."
        )
    if crosscheck:
        rel = {k: abs(b - a) / abs(a) for k, (_, a, b) in crosscheck.items()}
        other = "pinocchio" if results.model == "hand" else "hand"
        lines.append(
            f"* Cross-check, measured: eta of the middle point of each sweep with the {other} model differs by "
            + ", ".join(f"{rel[k]:.1e} ({k}, {_mm(v)} mm)" for k, (v, _, _) in crosscheck.items())
            + " relative."
        )
    if timings:
        lines.append("* Wall time, measured: " + ", ".join(f"{k} {v:.2f} s" for k, v in timings.items()) + ".")
    lines += [
        "",
        "## Claims verdict",
        "",
        "Criteria (named constants of `leg_pin.analysis.studies`): a peak is at touchdown if the force at "
        "touchdown is within "
        f"{100 * TOUCHDOWN_RTOL:g} % of the cycle's peak; independent of the lift if the peak varies by at most "
        f"{100 * LIFT_RTOL:g} % over the lifts tried; increasing/decreasing means at every step of the sweep; a curve "
        f"flattens at 700-900 mm if its slope there is below {FLAT_RATIO:g} x its mean slope; almost linear means a "
        f"straight-line fit with R^2 >= {LINEAR_R2:g}; a minimum is near 100 mm if the parabola through the smallest "
        f"sample and its neighbours has its vertex within {_mm(MINIMUM_WINDOW_M)} mm of 100 mm. A claim with several "
        "parts holds if all hold, partly if some do.",
        "",
        *claims_table(verdicts),
        "",
    ]
    if figures:
        lines += ["Figures: " + ", ".join(f"[{k}]({v})" for k, v in figures.items()) + ".", ""]
    lines += [
        "## Peak-force study (Fig. 5)",
        "",
        f"Straight walking, lift {_mm(s.fig5_straight_lift_m)} mm. Per cylinder: peak |tau|, when, where in the cycle, "
        "and the force at touchdown; last column: largest |tau| of any cylinder in the swing phase [N].",
        "",
        *_table(
            ["step [mm]", *(_LABELS[c] for c in CYLINDERS), "swing-phase peak [N]"],
            _peak_rows(results, "fig5_straight"),
        ),
        "",
        f"Lateral walking, lift {_mm(s.fig5_lateral_lift_m)} mm.",
        "",
        *_table(
            ["step [mm]", *(_LABELS[c] for c in CYLINDERS), "swing-phase peak [N]"], _peak_rows(results, "fig5_lateral")
        ),
        "",
        "Lift-height independence: range of each cylinder's peak over the lifts (relative spread), and of the "
        "swing-phase peak.",
        "",
        *_table(
            [
                "walking",
                "step [mm]",
                "lifts [mm] (points)",
                *(_LABELS[c] + " peak [N]" for c in CYLINDERS),
                "swing-phase peak [N]",
            ],
            _lift_rows(results),
        ),
        "",
        "## Energy index (Fig. 6, 7)",
        "",
        "Columns: eta from |tau ldot|; PE over one period, four legs [J]; eta from the signed tau ldot; work of the "
        "ground force on the four feet per period [J] (the signed PE equals minus this work); share of PE per "
        "cylinder upper / lower / swing [%]; hydraulic index eta_hyd (supply power p_s Q); peak supply flow of the "
        "four legs in trot [L/min].",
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
        lines += [f"{title}.", "", *_table(header, _energy_rows(results, name)), ""]
    lines += [
        "## Hydraulic view (beyond the paper)",
        "",
        f"Cylinders: bore {1000 * c.bore_m:g} mm, rod {1000 * c.rod_m:g} mm (cap area {1e6 * c.cap_area_m2:.1f} mm^2, "
        f"annulus {1e6 * c.annulus_area_m2:.1f} mm^2), supply {c.supply_pa / 1e6:g} MPa, return {c.return_pa / 1e6:g} "
        f"MPa: at most {c.max_extend_force_n:.0f} N pushing and {c.max_retract_force_n:.0f} N pulling. Force margin "
        "= 1 - |tau| / (force available in that direction); the valve's pressure drop is not included, so the margin "
        "is an upper bound. Worst case over each Fig. 5 sweep:",
        "",
        *_table(
            ["walking", "cylinder", "highest chamber pressure needed", "least force margin", "peak flow [L/min]"],
            _hydraulic_rows(results),
        ),
        "",
    ]
    ratios = []
    for sweep in results.energy_sweeps.values():
        _, pts = sweep.ok()
        ratios += [pt.eta_hydraulic / pt.eta_abs for pt in pts if pt.eta_abs > 0]
    if ratios:
        lines += [
            f"Over the energy sweeps the hydraulic index is {min(ratios):.1f}-{max(ratios):.1f} times the mechanical "
            "one: a constant-pressure supply delivers p_s Q whatever the force, and the valves throttle the "
            "difference.",
            "",
        ]
    lines += ["## Sweep points not evaluated", "", *_failure_lines(results), ""]
    if sensitivity:
        robust = robust_claims(sensitivity)
        lines += [
            "## Sensitivity to the data the paper did not publish",
            "",
            "Each row reruns every sweep with one change (resolution of the sensitivity runs: "
            f"{sensitivity[0].results.settings.peak_samples} instants per Fig. 5 cycle, "
            f"{sensitivity[0].results.settings.energy_samples} nodes per trot period). Points that leave the "
            "workspace are left out of that row's verdicts (last column).",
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
        lines += [*_sensitivity_changes(sensitivity), ""]
        out_rows = [row for row in sensitivity if row.results.failures()]
        if out_rows:
            lines += ["Points not evaluated in the sensitivity runs (per sweep: the values, and the limit broken):", ""]
            for row in out_rows:
                lines += [f"* {row.label}: {text}" for text in _grouped_failures(row.results)]
            lines.append("")
    return "\n".join(lines)


def write_report(path: Path, text: str) -> None:
    """Write the report atomically; the folder must exist."""
    path = Path(path)
    if not path.parent.is_dir():
        raise LegPinError(f"output folder {path.parent} does not exist")
    write_atomic(path, text if text.endswith("\n") else text + "\n")


# --------------------------------------------------------------------------------------------
# Figures


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _layout(fig, rows: int) -> None:
    """Fixed margins (cheaper than tight_layout, which draws the figure once more)."""
    if rows == 1:
        fig.subplots_adjust(left=0.06, right=0.98, bottom=0.11, top=0.87, wspace=0.2)
    else:
        fig.subplots_adjust(left=0.06, right=0.98, bottom=0.06, top=0.92, wspace=0.2, hspace=0.28)


def _peak_axes(ax, results: StudyResults, name: str, title: str) -> None:
    sweep = results.peak_sweeps[name]
    x, pts = sweep.ok()
    for j, cyl in enumerate(CYLINDERS):
        if not pts:
            break
        if not any(p.carries_force[j] for p in pts):
            ax.plot([], [], " ", label=f"{_LABELS[cyl]}: no force")
            continue
        y = np.array([p.peak_n[j] for p in pts]) / 1e3
        td = np.array([p.at_touchdown[j] for p in pts])
        ax.plot(1e3 * x, y, "-o", color=_COLOURS[cyl], label=f"{_LABELS[cyl]} peak", markersize=4)
        if td.any():
            ax.plot(1e3 * x[td], y[td], "s", color=_COLOURS[cyl], markerfacecolor="none", markersize=9)
        sw = np.array([p.swing_peak_n[j] for p in pts]) / 1e3
        ax.plot(1e3 * x, sw, ":", color=_COLOURS[cyl], label=f"{_LABELS[cyl]} swing-phase peak")
    for value, _ in sweep.failures():
        ax.axvline(1e3 * value, color="red", alpha=0.3, linewidth=6)
    ax.set_xlabel("step length lambda [mm]" if sweep.variable == "step_m" else "lift height H [mm]")
    ax.set_ylabel("peak |cylinder force| [kN]")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)


def _lift_axes(ax, results: StudyResults, direction: str) -> None:
    styles = ["-", "--", "-."]
    k = 0
    for name, sweep in results.peak_sweeps.items():
        if not name.startswith(f"lift_{direction}"):
            continue
        x, pts = sweep.ok()
        for j, cyl in enumerate(CYLINDERS):
            if not pts or not any(p.carries_force[j] for p in pts):
                continue
            y = np.array([p.peak_n[j] for p in pts]) / 1e3
            ax.plot(1e3 * x, y, styles[k % 3], marker="o", markersize=3, color=_COLOURS[cyl],
                    label=f"{_LABELS[cyl]}, step {_mm(sweep.fixed)} mm")  # fmt: skip
        if pts:
            swing = np.array([p.swing_peak_n.max() for p in pts]) / 1e3
            ax.plot(1e3 * x, swing, styles[k % 3], color="grey", label=f"swing-phase peak, step {_mm(sweep.fixed)} mm")
        k += 1
    ax.set_xlabel("lift height H [mm]")
    ax.set_ylabel("peak |cylinder force| [kN]")
    ax.set_title(f"{direction} walking: peak force vs lift height")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=6, ncol=2, loc="center right")


def figure5(results: StudyResults, path: Path) -> None:
    """Fig. 5: peak cylinder forces vs step (straight, lateral) and vs lift height."""
    plt = _pyplot()
    s = results.settings
    fig, axes = plt.subplots(2, 2, figsize=(13, 9))
    _peak_axes(axes[0, 0], results, "fig5_straight", f"(a) straight walking, lift {_mm(s.fig5_straight_lift_m)} mm")
    _peak_axes(axes[0, 1], results, "fig5_lateral", f"(b) lateral walking, lift {_mm(s.fig5_lateral_lift_m)} mm")
    axes[0, 0].legend(fontsize=7, title="open squares: peak at touchdown", title_fontsize=7, loc="center right")
    axes[0, 1].legend(fontsize=7, title="open squares: peak at touchdown", title_fontsize=7, loc="center right")
    _lift_axes(axes[1, 0], results, "straight")
    _lift_axes(axes[1, 1], results, "lateral")
    axes[1, 0].set_title("(c) " + axes[1, 0].get_title())
    axes[1, 1].set_title("(d) " + axes[1, 1].get_title())
    fig.suptitle(
        f"Peak cylinder forces (swing {s.swing_s:g} s, stance {s.stance_s:g} s, load {s.load_n:g} N, model "
        f"{results.model})"
    )
    _layout(fig, rows=2)
    save_figure(fig, path)
    plt.close(fig)


def _energy_axes(ax, results: StudyResults, name: str, title: str) -> None:
    sweep = results.energy_sweeps[name]
    x, pts = sweep.ok()
    if pts:
        eta = np.array([p.eta_abs for p in pts])
        weight = pts[0].trot.weight
        ax.plot(1e3 * x, eta, "-o", color="black", label="eta (|tau ldot|, all cylinders)")
        for j, cyl in enumerate(CYLINDERS):
            part = np.array([4 * p.leg_abs_J[j] / (weight * p.trot.distance_m) for p in pts])
            if part.max() > 0:
                ax.plot(1e3 * x, part, "--", color=_COLOURS[cyl], label=f"{_LABELS[cyl]} contribution")
        signed = np.array([p.eta_signed for p in pts])
        ax.plot(1e3 * x, signed, ":", color="grey", label="eta with signed tau ldot")
    for value, _ in sweep.failures():
        ax.axvline(1e3 * value, color="red", alpha=0.3, linewidth=6)
    ax.set_xlabel("step length lambda [mm]" if sweep.variable == "step_m" else "lift height H [mm]")
    ax.set_ylabel("energy index eta = PE / (m g L1) [-]")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="center right")


def _energy_figure(results: StudyResults, path: Path, panels: tuple[tuple[str, str], tuple[str, str]]) -> None:
    """Two energy-index panels (sweep name, title) side by side, as in the paper's Fig. 6 and 7."""
    plt = _pyplot()
    s = results.settings
    fig, axes = plt.subplots(1, 2, figsize=(13, 5))
    for ax, (name, title) in zip(axes, panels, strict=True):
        _energy_axes(ax, results, name, title)
    fig.suptitle(f"Energy index, trot with period {s.period_s:g} s, m g = {2 * s.load_n:g} N (model {results.model})")
    _layout(fig, rows=1)
    save_figure(fig, path)
    plt.close(fig)


def figure6(results: StudyResults, path: Path) -> None:
    """Fig. 6: energy index of straight walking vs step (a) and vs lift (b)."""
    s = results.settings
    _energy_figure(
        results,
        path,
        (
            ("6a", f"(a) straight walking, lift {_mm(s.fig6a_lift_m)} mm"),
            ("6b", f"(b) straight walking, step {_mm(s.fig6b_step_m)} mm"),
        ),
    )


def figure7(results: StudyResults, path: Path) -> None:
    """Fig. 7: energy index of lateral walking vs step (a) and vs lift (b)."""
    s = results.settings
    _energy_figure(
        results,
        path,
        (
            ("7a", f"(a) lateral walking, lift {_mm(s.fig7a_lift_m)} mm"),
            ("7b", f"(b) lateral walking, step {_mm(s.fig7b_step_m)} mm"),
        ),
    )


def _pressure_axes(ax, results: StudyResults, name: str, value: float, title: str) -> None:
    sweep = results.peak_sweeps[name]
    c = results.settings.cylinder
    from .hydraulics import chamber_pressure

    for v, p in zip(sweep.values, sweep.points, strict=True):
        if math.isclose(v, value) and not isinstance(p, PointFailure) and p.series is not None:
            t, tau, _ = p.series
            pressure, cap = chamber_pressure(tau, c)
            for j, cyl in enumerate(CYLINDERS):
                if p.carries_force[j]:
                    ax.plot(t, pressure[:, j] / 1e6, color=_COLOURS[cyl], label=f"{_LABELS[cyl]}")
            ax.axvline(p.spec.swing_s, color="grey", linestyle=":", label="touchdown")
            break
    ax.axhline(c.supply_pa / 1e6, color="red", linestyle="--", label=f"supply {c.supply_pa / 1e6:g} MPa")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("working-chamber pressure needed [MPa]")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="center left")


def figure_hydraulics(results: StudyResults, path: Path) -> None:
    """Chamber pressures along two gaits, and the hydraulic vs mechanical energy index."""
    plt = _pyplot()
    s = results.settings
    fig, axes = plt.subplots(2, 2, figsize=(13, 9))
    step_lat = 0.10 if any(math.isclose(v, 0.10) for v in s.fig5_lateral_steps_m) else s.fig5_lateral_steps_m[0]
    step_str = max(s.fig5_straight_steps_m)
    _pressure_axes(axes[0, 0], results, "fig5_lateral", step_lat,
                   f"(a) lateral, step {_mm(step_lat)} mm, lift {_mm(s.fig5_lateral_lift_m)} mm")  # fmt: skip
    _pressure_axes(axes[0, 1], results, "fig5_straight", step_str,
                   f"(b) straight, step {_mm(step_str)} mm, lift {_mm(s.fig5_straight_lift_m)} mm")  # fmt: skip
    for ax, names, xlabel in (
        (axes[1, 0], ("6a", "7a"), "step length lambda [mm]"),
        (axes[1, 1], ("6b", "7b"), "lift height H [mm]"),
    ):
        for name, colour in zip(names, ("tab:purple", "tab:brown"), strict=True):
            x, pts = results.energy_sweeps[name].ok()
            if not pts:
                continue
            ax.plot(1e3 * x, [p.eta_hydraulic for p in pts], "-o", color=colour, label=f"Fig. {name}: eta_hyd")
            ax.plot(1e3 * x, [p.eta_abs for p in pts], "--", color=colour, label=f"Fig. {name}: eta (mechanical)")
        ax.set_yscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("energy index [-] (log scale)")
        ax.grid(True, alpha=0.3, which="both")
        ax.legend(fontsize=7, loc="center right")
    axes[1, 0].set_title("(c) supply-power index p_s Q vs mechanical, over the step")
    axes[1, 1].set_title("(d) supply-power index p_s Q vs mechanical, over the lift")
    c = s.cylinder
    fig.suptitle(
        f"Hydraulic view: bore {1000 * c.bore_m:g} mm, rod {1000 * c.rod_m:g} mm, supply {c.supply_pa / 1e6:g} MPa "
        f"(model {results.model})"
    )
    _layout(fig, rows=2)
    save_figure(fig, path)
    plt.close(fig)


def write_figures(results: StudyResults, out_dir: Path) -> dict[str, str]:
    """Write every figure into ``out_dir`` (which must exist); returns key -> file name."""
    out_dir = Path(out_dir)
    figure5(results, out_dir / FIGURES["fig5"])
    figure6(results, out_dir / FIGURES["fig6"])
    figure7(results, out_dir / FIGURES["fig7"])
    figure_hydraulics(results, out_dir / FIGURES["hydraulics"])
    return dict(FIGURES)
