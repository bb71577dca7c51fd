"""The walk figure of a synthetic record: every line of a panel distinct (12 cylinder forces, not
10 colours), every axis with a quantity and a unit, legends off the data, PNG, PDF or SVG."""

from __future__ import annotations

import numpy as np
import pytest
from figure_checks import assert_every_format, capture_figures, labelled_axes_problems

import leg_pin.analysis.walk.report as walk_report_module
from leg_pin.analysis.walk.report import WalkReport, write_figure
from leg_pin.model.quadruped_description import load_quadruped_parameters
from leg_pin.motion.trot import TrotSpec
from leg_pin.sim.walk import Push, WalkResult, WalkSpec


@pytest.fixture(scope="module")
def report() -> WalkReport:
    """A 4.5 s synthetic walk (start-up included) with a push: trunk moving at 0.6 m/s, diagonal
    legs alternating stance, twelve different cylinder forces."""
    t = np.arange(901) / 200.0  # [s]
    n = t.size
    pos = np.zeros((n, 3))
    pos[:, 0], pos[:, 2] = 0.6 * t, 0.837
    stance = np.zeros((n, 4), dtype=bool)
    stance[:, [0, 3]] = ((t % 1.0) >= 0.5)[:, None]
    stance[:, [1, 2]] = ((t % 1.0) < 0.5)[:, None]
    feet = np.zeros((n, 4, 3)) + np.array(
        [[0.3, 0.25, 0], [0.3, -0.25, 0], [-0.3, 0.25, 0], [-0.3, -0.25, 0]]
    )
    tau = 1e3 * (1.0 + np.arange(12).reshape(4, 3))[None] * np.sin(2 * np.pi * t)[:, None, None]
    zeros = np.zeros((n, 4, 3))
    spec = WalkSpec(TrotSpec("straight", 0.3, 0.15, 1.0, height_m=0.8), 2.5, Push(50.0, 0.1, 0.2))
    result = WalkResult(
        spec=spec,
        t=t,
        trunk_position_m=pos,
        trunk_rpy_rad=np.stack([0.01 * np.sin(t), 0.02 * np.cos(t), 0.001 * t], axis=1),
        trunk_velocity_m_s=np.zeros((n, 3)),
        trunk_angular_velocity_rad_s=np.zeros((n, 3)),
        foot_position_m=feet,
        foot_velocity_m_s=zeros,
        foot_angular_velocity_rad_s=zeros,
        contact_force_n=zeros,
        stance=stance,
        lengths_m=zeros + 0.28,
        rates_m_s=zeros,
        tau_n=tau,
        qpos=np.zeros((n, 67)),
        saturated_fraction=0.0,
        qp_solves=n,
        qp_fallbacks=0,
        fell_at_s=None,
        fall_reason="",
        control_s=0.001,
        control_steps=n,
        wall_s=1.0,
        params=load_quadruped_parameters(),
    )
    return WalkReport(result, None, None, None, None)  # the figure reads the record only


def test_the_walk_figure_is_written_in_every_format(report, tmp_path):
    assert_every_format(lambda path: write_figure(report, path), tmp_path, "walk")


def test_no_two_lines_of_a_panel_look_alike_and_every_axis_is_labelled(
    report, monkeypatch, tmp_path
):
    figures = capture_figures(monkeypatch, walk_report_module)
    write_figure(report, tmp_path / "walk.png")
    (fig,) = figures
    assert labelled_axes_problems(fig) == []
    forces = [ax for ax in fig.axes if "cylinder force" in ax.get_ylabel()]
    assert len(forces) == 3 and sum(len(ax.lines) for ax in forces) == 12  # 4 legs x 3 cylinders
    styles = []
    for ax in fig.axes:
        panel = [(line.get_color(), line.get_linestyle(), line.get_marker()) for line in ax.lines]
        assert len(panel) == len(set(panel)), (ax.get_title(), panel)
        styles += panel if ax in forces else []
    assert len(set(styles)) == 12  # a leg's colour, a cylinder's style: the twelve all differ
    for ax in fig.axes:
        assert "[" in ax.get_ylabel() and ax.get_ylabel().split("[")[0].strip()  # quantity [unit]
    fig.canvas.draw()
    for ax in fig.axes:
        legend = ax.get_legend()
        if legend is not None:  # right of its axes, off the data
            assert legend.get_window_extent().x0 >= ax.get_window_extent().x1
    labelled = [ax for ax in fig.axes if ax.get_legend() is not None]
    assert len(labelled) == 3  # the path, the attitude and the forces (colour: leg)
    shaded = {p.get_label() for ax in fig.axes[1:] for p in ax.patches}
    assert shaded == {"start-up", "push 50 N"}
