"""The study's figures: Fig. 5 (peak forces), Fig. 6 and 7 (energy index) and the hydraulic view.

Each figure is saved atomically (:func:`leg_pin._util.atomic.save_figure`, PNG, PDF or SVG by the
file's extension); matplotlib is imported on first use with the Agg backend. A cylinder keeps its
colour and its line style in every panel (curves that coincide, as the upper and lower cylinders'
often do, stay both visible), and every legend sits below its panel, off the data.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..._util.atomic import save_figure
from ..._util.figures import legend_outside, negligible
from ...dynamics.base import CYLINDERS
from ..energy import PointFailure
from ..energy.hydraulics import chamber_pressure
from ._format import CYLINDER_LABELS as _LABELS
from ._format import mm_value as _mm
from .results import StudyResults

#: Figure file names written by :func:`write_figures`.
FIGURES = {
    "fig5": "fig5_peak_forces.png",
    "fig6": "fig6_energy_straight.png",
    "fig7": "fig7_energy_lateral.png",
    "hydraulics": "hydraulics.png",
}


_COLOURS = {"upper": "tab:blue", "lower": "tab:orange", "swing": "tab:green"}
#: Line style of each cylinder's curves (two that coincide stay visible).
_LINESTYLES = {"upper": "-", "lower": "--", "swing": "-."}
#: Marker of each step length of the lift sweeps, in the order they are drawn.
_STEP_MARKERS = ("o", "s", "^", "v", "D")
#: A signed energy index below this share of the |tau ldot| one is zero: a cycle returns its work.
_SIGNED_ZERO_REL = 1e-6


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _layout(fig, rows: int) -> None:
    """Fixed margins, with room below each panel for its legend.

    Cheaper than tight_layout, which draws the figure once more.
    """
    if rows == 1:
        fig.subplots_adjust(left=0.06, right=0.98, bottom=0.27, top=0.87, wspace=0.2)
    else:
        fig.subplots_adjust(left=0.06, right=0.98, bottom=0.12, top=0.92, wspace=0.2, hspace=0.52)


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
        ax.plot(
            1e3 * x,
            y,
            ls=_LINESTYLES[cyl],
            marker="o",
            color=_COLOURS[cyl],
            label=f"{_LABELS[cyl]} peak",
            markersize=4,
        )
        if td.any():
            ax.plot(
                1e3 * x[td], y[td], "s", color=_COLOURS[cyl], markerfacecolor="none", markersize=9
            )
        sw = np.array([p.swing_peak_n[j] for p in pts]) / 1e3
        ax.plot(1e3 * x, sw, ":", color=_COLOURS[cyl], label=f"{_LABELS[cyl]} swing-phase peak")
    for value, _ in sweep.failures():
        ax.axvline(1e3 * value, color="red", alpha=0.3, linewidth=6)
    ax.set_xlabel("step length lambda [mm]" if sweep.variable == "step_m" else "lift height H [mm]")
    ax.set_ylabel("peak |cylinder force| [kN]")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)


def _lift_axes(ax, results: StudyResults, direction: str) -> None:
    k = 0
    for name, sweep in results.peak_sweeps.items():
        if not name.startswith(f"lift_{direction}"):
            continue
        x, pts = sweep.ok()
        for j, cyl in enumerate(CYLINDERS):
            if not pts or not any(p.carries_force[j] for p in pts):
                continue
            y = np.array([p.peak_n[j] for p in pts]) / 1e3
            ax.plot(
                1e3 * x,
                y,
                ls=_LINESTYLES[cyl],
                marker=_STEP_MARKERS[k % 5],
                markersize=4,
                color=_COLOURS[cyl],
                label=f"{_LABELS[cyl]}, step {_mm(sweep.fixed)} mm",
            )
        if pts:
            swing = np.array([p.swing_peak_n.max() for p in pts]) / 1e3
            ax.plot(
                1e3 * x,
                swing,
                ls=":",
                marker=_STEP_MARKERS[k % 5],
                markersize=3,
                color="grey",
                label=f"swing-phase peak, step {_mm(sweep.fixed)} mm",
            )
        k += 1
    ax.set_xlabel("lift height H [mm]")
    ax.set_ylabel("peak |cylinder force| [kN]")
    ax.set_title(f"{direction} walking: peak force vs lift height")
    ax.grid(True, alpha=0.3)
    legend_outside(ax, "below", ncol=2, fontsize=7)


def figure5(results: StudyResults, path: Path) -> None:
    """Fig. 5: peak cylinder forces vs step (straight, lateral) and vs lift height."""
    plt = _pyplot()
    s = results.settings
    fig, axes = plt.subplots(2, 2, figsize=(13, 11))
    _peak_axes(
        axes[0, 0],
        results,
        "fig5_straight",
        f"(a) straight walking, lift {_mm(s.fig5_straight_lift_m)} mm",
    )
    _peak_axes(
        axes[0, 1],
        results,
        "fig5_lateral",
        f"(b) lateral walking, lift {_mm(s.fig5_lateral_lift_m)} mm",
    )
    for ax in axes[0]:
        legend_outside(
            ax,
            "below",
            ncol=3,
            fontsize=7,
            title="open squares: peak at touchdown",
            title_fontsize=7,
        )
    _lift_axes(axes[1, 0], results, "straight")
    _lift_axes(axes[1, 1], results, "lateral")
    axes[1, 0].set_title("(c) " + axes[1, 0].get_title())
    axes[1, 1].set_title("(d) " + axes[1, 1].get_title())
    fig.suptitle(
        f"Peak cylinder forces (swing {s.swing_s:g} s, stance {s.stance_s:g} s, load "
        f"{s.load_n:g} N, model {results.model})"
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
                ax.plot(
                    1e3 * x,
                    part,
                    ls=_LINESTYLES[cyl],
                    lw=1.2,
                    color=_COLOURS[cyl],
                    label=f"{_LABELS[cyl]} contribution",
                )
        signed = np.array([p.eta_signed for p in pts])
        ax.plot(1e3 * x, signed, ":", color="grey", label=_signed_label(signed, eta))
    for value, _ in sweep.failures():
        ax.axvline(1e3 * value, color="red", alpha=0.3, linewidth=6)
    ax.set_xlabel("step length lambda [mm]" if sweep.variable == "step_m" else "lift height H [mm]")
    ax.set_ylabel("energy index eta = PE / (m g L1) [-]")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    legend_outside(ax, "below", ncol=2, fontsize=7)


def _signed_label(signed: np.ndarray, eta: np.ndarray) -> str:
    """The signed index's legend label; said to be zero when it is round-off next to eta."""
    if negligible(signed, float(np.max(eta)), _SIGNED_ZERO_REL):
        largest = float(np.max(np.abs(signed)))
        return f"eta with signed tau ldot: zero (|eta| <= {largest:.0e}, a cycle returns its work)"
    return "eta with signed tau ldot"


def _energy_figure(
    results: StudyResults, path: Path, panels: tuple[tuple[str, str], tuple[str, str]]
) -> None:
    """Two energy-index panels (sweep name, title) side by side, as in the paper's Fig. 6 and 7."""
    plt = _pyplot()
    s = results.settings
    fig, axes = plt.subplots(1, 2, figsize=(13, 5.8))
    for ax, (name, title) in zip(axes, panels, strict=True):
        _energy_axes(ax, results, name, title)
    fig.suptitle(
        f"Energy index, trot with period {s.period_s:g} s, m g = {2 * s.load_n:g} N (model "
        f"{results.model})"
    )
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
    c = results.settings.cylinder_for(results.params)

    for v, p in zip(sweep.values, sweep.points, strict=True):
        if math.isclose(v, value) and not isinstance(p, PointFailure) and p.series is not None:
            t, tau, _ = p.series
            pressure, cap = chamber_pressure(tau, c)
            for j, cyl in enumerate(CYLINDERS):
                if p.carries_force[j]:
                    ax.plot(
                        t,
                        pressure[:, j] / 1e6,
                        color=_COLOURS[cyl],
                        ls=_LINESTYLES[cyl],
                        label=f"{_LABELS[cyl]}",
                    )
            ax.axvline(p.spec.swing_s, color="grey", linestyle=":", label="touchdown")
            break
    ax.axhline(
        c.supply_pa / 1e6, color="red", linestyle="--", label=f"supply {c.supply_pa / 1e6:g} MPa"
    )
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("working-chamber pressure needed [MPa]")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    legend_outside(ax, "below", ncol=3, fontsize=7)


def _index_axes(ax, results: StudyResults, names: tuple[str, str], xlabel: str) -> None:
    """Hydraulic against mechanical energy index of two energy sweeps, on a log scale.

    Args:
        ax: The matplotlib axes to draw on.
        results: The study run.
        names: The two energy sweeps drawn (e.g. "6a", "7a").
        xlabel: Label of the swept quantity.
    """
    for name, colour in zip(names, ("tab:purple", "tab:brown"), strict=True):
        x, pts = results.energy_sweeps[name].ok()
        if not pts:
            continue
        ax.plot(
            1e3 * x,
            [p.eta_hydraulic for p in pts],
            "-o",
            color=colour,
            label=f"Fig. {name}: eta_hyd",
        )
        ax.plot(
            1e3 * x,
            [p.eta_abs for p in pts],
            "--",
            color=colour,
            label=f"Fig. {name}: eta (mechanical)",
        )
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("energy index [-] (log scale)")
    ax.grid(True, alpha=0.3, which="both")
    legend_outside(ax, "below", ncol=2, fontsize=7)


def figure_hydraulics(results: StudyResults, path: Path) -> None:
    """Chamber pressures along two gaits, and the hydraulic vs mechanical energy index."""
    plt = _pyplot()
    s = results.settings
    fig, axes = plt.subplots(2, 2, figsize=(13, 11))
    step_lat = (
        0.10
        if any(math.isclose(v, 0.10) for v in s.fig5_lateral_steps_m)
        else s.fig5_lateral_steps_m[0]
    )
    step_str = max(s.fig5_straight_steps_m)
    _pressure_axes(
        axes[0, 0],
        results,
        "fig5_lateral",
        step_lat,
        f"(a) lateral, step {_mm(step_lat)} mm, lift {_mm(s.fig5_lateral_lift_m)} mm",
    )
    _pressure_axes(
        axes[0, 1],
        results,
        "fig5_straight",
        step_str,
        f"(b) straight, step {_mm(step_str)} mm, lift {_mm(s.fig5_straight_lift_m)} mm",
    )
    _index_axes(axes[1, 0], results, ("6a", "7a"), "step length lambda [mm]")
    _index_axes(axes[1, 1], results, ("6b", "7b"), "lift height H [mm]")
    axes[1, 0].set_title("(c) supply-power index p_s Q vs mechanical, over the step")
    axes[1, 1].set_title("(d) supply-power index p_s Q vs mechanical, over the lift")
    c = s.cylinder_for(results.params)
    fig.suptitle(
        f"Hydraulic view: bore {1000 * c.bore_m:g} mm, rod {1000 * c.rod_m:g} mm, supply "
        f"{c.supply_pa / 1e6:g} MPa (model {results.model})"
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
