"""The report's tables, one function per table.

Each is a list of Markdown lines or rows computed from the runs.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

import numpy as np

from ...dynamics.base import CYLINDERS
from ..energy import PointFailure
from ._format import CYLINDER_LABELS as _LABELS
from ._format import mm_value as _mm
from ._format import table as _table
from .claims import ClaimVerdict
from .results import StudyResults
from .sensitivity import SensitivityRow
from .supply_claims import SupplyVerdict


def claims_table(verdicts: Sequence[ClaimVerdict]) -> list[str]:
    """The claims verdict table, one row per claim (Markdown lines)."""
    return _table(
        ("Claim", "The paper says", "This model gives", "Verdict", "Why"),
        [(v.claim, v.paper, v.model, f"**{v.verdict}**", v.why) for v in verdicts],
    )


def _trend_word(sign: int) -> str:
    return {1: "+ (rises)", -1: "- (falls)"}.get(sign, "0 (level)")


def supply_claims_table(supply: Sequence[SupplyVerdict]) -> list[str]:
    """The energy claims judged with eta_hyd beside the mechanical verdict (Markdown lines).

    The claim cell reads "4a (supply power)" etc., so the rows are told from the claims table's.
    """
    rows = []
    for v in supply:
        (xa, xb), (a, b) = v.ends_m, v.eta_ends
        rows.append(
            (
                f"{v.claim} (supply power)",
                v.paper,
                f"**{v.mechanical}**; eta = {a:.4f} at {_mm(xa)} mm -> {b:.4f} at {_mm(xb)} mm, "
                f"end to end {_trend_word(v.eta_trend)}",
                f"end to end {_trend_word(v.trend)}: {v.model}",
                f"**{v.verdict}**",
                v.why,
            )
        )
    return _table(
        (
            "Claim",
            "The paper says",
            "Mechanical eta (|tau ldot|)",
            "Supply power eta_hyd (p_s Q) gives",
            "Verdict with supply power",
            "Why",
        ),
        rows,
    )


def peak_rows(results: StudyResults, name: str) -> list[list[str]]:
    """Rows of a Fig. 5 peak table: per step, each cylinder's peak.

    Also when and where each peak occurs, and its touchdown value.

    Args:
        results: The study run.
        name: The peak sweep ("fig5_straight" or "fig5_lateral").

    Returns:
        One row per swept value (a failed point names its reason).
    """
    sweep = results.peak_sweeps[name]
    rows = []
    for value, point in zip(sweep.values, sweep.points, strict=True):
        if isinstance(point, PointFailure):
            rows.append(
                [
                    _mm(value),
                    "outside the workspace" if point.reason == "workspace" else "singular",
                    "",
                    "",
                    "",
                ]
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
                f"{point.peak_n[j]:.0f} N at t = {point.peak_time_s[j]:.3f} s ({event}); at "
                f"touchdown {point.touchdown_n[j]:.0f} N = "
                f"{100 * point.touchdown_n[j] / point.peak_n[j]:.1f} %"
            )
        cells.append(f"{max(point.swing_peak_n):.0f}")
        rows.append(cells)
    return rows


def lift_rows(results: StudyResults) -> list[list[str]]:
    """Lift-independence table rows: per lift sweep, each cylinder's peak range and relative spread.

    Args:
        results: The study run.

    Returns:
        One row per lift sweep.
    """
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


def energy_rows(results: StudyResults, name: str) -> list[list[str]]:
    """Energy table rows per point: eta, PE, signed eta, ground work, shares, eta_hyd, peak flow.

    Args:
        results: The study run.
        name: The energy sweep ("6a", "6b", "7a" or "7b").

    Returns:
        One row per swept value (a failed point names its reason).
    """
    sweep = results.energy_sweeps[name]
    rows = []
    for value, point in zip(sweep.values, sweep.points, strict=True):
        if isinstance(point, PointFailure):
            rows.append(
                [_mm(value), "outside the workspace" if point.reason == "workspace" else "singular"]
                + [""] * 6
            )
            continue
        share = (
            point.leg_abs_J / point.leg_abs_J.sum() if point.leg_abs_J.sum() > 0 else np.zeros(3)
        )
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


def hydraulic_rows(results: StudyResults) -> list[list[str]]:
    """Hydraulic table rows: per Fig. 5 sweep and cylinder, the worst pressure, margin and flow.

    Args:
        results: The study run.

    Returns:
        One row per (sweep, cylinder) with evaluated points.
    """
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
                    f"{h.peak_pressure_pa[j] / 1e6:.2f} MPa "
                    f"({'cap' if h.peak_pressure_cap_side[j] else 'annulus'}, step {_mm(x[k])} mm, "
                    f"t = {h.peak_pressure_time_s[j]:.3f} s)",
                    f"{100 * margins.min():.1f} % (step {_mm(x[int(np.argmin(margins))])} mm)",
                    f"{60e3 * flows.max():.2f}",
                ]
            )
    return rows


def failure_lines(results: StudyResults) -> list[str]:
    """Bullet lines naming every sweep point that could not be evaluated (or one line saying none).

    Args:
        results: The study run.

    Returns:
        Markdown bullet lines.
    """
    lines = []
    for sweep_name, value, failure in results.failures():
        lines.append(
            f"* {sweep_name}, value {_mm(value)} mm (point {failure.index}): {failure.message}"
        )
    return lines or [
        "* none: every sweep point stays inside the workspace and away from singular "
        "configurations."
    ]


def limit_broken(failure: PointFailure) -> str:
    """The limit named in a failure's message ("violates ..."), or the message itself."""
    match = re.search(r"violates (.+?)(;|$)", failure.message)
    return match.group(1) if match else failure.message


def grouped_failures(results: StudyResults) -> list[str]:
    """Per sweep, the values not evaluated and the limits they break (for the sensitivity runs).

    Args:
        results: The study run.

    Returns:
        One line per sweep with failures.
    """
    groups: dict[str, list] = {}
    for sweep_name, value, failure in results.failures():
        groups.setdefault(sweep_name, []).append((value, failure))
    out = []
    for sweep_name, items in groups.items():
        values = ", ".join(_mm(v) for v, _ in items)
        limits = sorted({limit_broken(f) for _, f in items})
        first = items[0][1]
        where = f"first at t = {first.time_s:.4g} s" if first.time_s is not None else ""
        out.append(
            f"{sweep_name}, values {values} mm ({len(items)} points): {'; '.join(limits)} ({where})"
        )
    return out


def sensitivity_changes(rows: Sequence[SensitivityRow]) -> list[str]:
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
            changes.append(
                f"{row.label} -> {v.verdict}" + (f" ({'; '.join(parts)})" if parts else "")
            )
        if changes:
            lines.append(f"* claim {claim} ({rows[0].label}: {ref.verdict}): " + ", ".join(changes))
    return (
        ["Verdict changes against the first row:", "", *lines] if lines else ["No verdict changes."]
    )


def sensitivity_table(rows: Sequence[SensitivityRow]) -> list[str]:
    """Verdict of every claim for every parameter set, plus its out-of-workspace point count."""
    claims = [v.claim for v in rows[0].verdicts]
    body = []
    for row in rows:
        verdicts = {v.claim: v.verdict for v in row.verdicts}
        body.append(
            [row.label] + [verdicts[c] for c in claims] + [str(len(row.results.failures()))]
        )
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
