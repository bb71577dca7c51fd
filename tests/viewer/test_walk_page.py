"""A walk's page says what was commanded and what was met: every target's figure beside its target,
the verdict, the distance beside the distance commanded (the start-up stands, then ramps the speed
up: a walk that met every target is never shown as short of a plan), and a camera that follows the
trunk.
"""

from __future__ import annotations

import re
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.analysis.walk.metrics import PUSH_SPEED_TOLERANCE, TARGETS, WalkMetrics
from leg_pin.motion.trot import TrotSpec
from leg_pin.sim.walk import RAMP_S, START_S, TROT_START_S, Push, WalkSpec
from leg_pin.viewer import _scene as scene
from leg_pin.viewer.recording import FOLLOW_PATH
from leg_pin.viewer.walk import PUSH_TOLERANCE, commanded_distance_m, walk_caption

TROT = TrotSpec("straight", 0.3, 0.15, 1.0)
SPEED = 0.6  # 2 lambda / T [m/s]


def _result(duration_s: float = 10.0, push: Push | None = None, fell_at_s: float | None = None):
    """The fields of a :class:`~leg_pin.sim.walk.WalkResult` the caption reads: a trunk that
    follows the command exactly, 200 samples per second."""
    t = np.linspace(0.0, START_S + duration_s, round(200 * (START_S + duration_s)) + 1)
    x = np.array([commanded_distance_m(SPEED, float(u)) for u in t])
    trunk = np.column_stack([x, np.zeros_like(x), np.full_like(x, 0.835)])
    return SimpleNamespace(
        spec=WalkSpec(TROT, duration_s, push),
        t=t,
        trunk_position_m=trunk,
        fell_at_s=fell_at_s,
        fall_reason="" if fell_at_s is None else "trunk below 0.4 m",
    )


def _metrics(**changes) -> WalkMetrics:
    met = WalkMetrics(
        duration_s=10.0,
        mean_speed_m_s=0.6012,
        commanded_speed_m_s=SPEED,
        max_roll_deg=0.27,
        max_pitch_deg=0.11,
        height_error_m=0.0021,
        max_slip_m=0.00014,
        max_foot_travel_m=0.0098,
        peak_tau_n=np.full((4, 3), 12000.0),
        saturated_fraction=0.0,
        recovered_speed_m_s=None,
        fell=False,
        targets=TARGETS["nominal"],
    )
    return replace(met, **changes)


def test_a_met_walk_says_what_was_commanded_and_met():
    caption = walk_caption(_result(), _metrics(), frames=301, fps=25.0)
    lines = caption.splitlines()
    assert len(lines) == 4
    assert lines[0].startswith("quadruped walk in MuJoCo: commanded 0.60 m/s straight for 10 s")
    assert f"after a {START_S:g} s start-up" in lines[0]
    for item in (
        "walked 0.601 m/s, 0.2 % off (target within 5 %)",
        "|roll| <= 0.27 deg, |pitch| <= 0.11 deg (target 1 deg)",
        "trunk height within 2.1 mm (target 10 mm)",
        "stance-foot slip <= 0.14 mm (target 5 mm)",
        "cylinders at their limit 0.00 % of the time (target <= 1 %)",
    ):
        assert item in lines[1], item
    assert lines[1].startswith("measured 10.00 s: ") and lines[1].endswith(": every target met")
    assert "MISSED" not in caption and "not measured" not in caption
    # no "travelled X (planned Y)" that reads as a shortfall: the distance beside the command's
    assert "planned" not in caption
    assert re.search(r"travelled [\d.]+ m \(planned", caption) is None
    assert lines[2].startswith("distance: 6.01 m in the measured 10.00 s (commanded 6.00 m); ")
    whole = SPEED * (START_S + 10.0 - TROT_START_S - 0.5 * RAMP_S)  # 6.57 m
    assert f"trunk travelled {whole:.2f} m, commanded {whole:.2f} m" in lines[2]
    assert f"standing {TROT_START_S:g} s, then the speed ramped up over {RAMP_S:g} s" in lines[2]
    assert lines[3] == "301 frames at 25 fps, looping; the camera follows the trunk"


def test_a_missed_target_and_a_fall_are_named():
    missed = walk_caption(_result(), _metrics(max_slip_m=0.0072), frames=10, fps=25.0)
    assert "stance-foot slip <= 7.20 mm (target 5 mm: MISSED)" in missed
    assert missed.splitlines()[1].endswith(": MISSED: slip") and "every target met" not in missed
    fell = walk_caption(
        _result(fell_at_s=3.1),
        _metrics(
            duration_s=1.1,
            mean_speed_m_s=None,
            max_slip_m=None,
            max_foot_travel_m=None,
            fell=True,
        ),
        frames=10,
        fps=25.0,
    )
    verdict = fell.splitlines()[1]
    assert "walked" not in verdict and "FELL at t = 3.10 s (trunk below 0.4 m)" in verdict
    assert verdict.endswith("not measured: speed, slip") and "MISSED: no fall" not in verdict
    assert fell.splitlines()[2].startswith("whole record (12 s, start-up included)")


def test_a_push_and_its_recovery_are_in_the_caption():
    push = Push(300.0, 0.2, 3.0)
    caption = walk_caption(
        _result(push=push), _metrics(recovered_speed_m_s=0.59, pushed=True), frames=10, fps=25.0
    )
    assert "pushed 300 N sideways for 0.2 s at 3 s" in caption.splitlines()[0]
    assert "speed after the push 0.590 m/s, 1.7 % off (target within 5 %)" in caption
    assert PUSH_TOLERANCE == PUSH_SPEED_TOLERANCE


def test_commanded_distance_is_the_controllers_command():
    from leg_pin.control.controller import TrotController
    from leg_pin.model.quadruped_description import load_quadruped_parameters

    quadruped = load_quadruped_parameters()
    controller = TrotController(quadruped, TROT, start_s=TROT_START_S, ramp_s=RAMP_S)
    # the controller's reference is a velocity, stepped at 1 kHz: its integral (trapezoids, exact
    # for the piecewise-linear ramp whose kinks fall on the steps) is the distance
    instants = np.arange(0, 12001) * 1e-3
    velocity = np.array([controller.command(float(t)).velocity_m_s[0] for t in instants])
    distance = np.concatenate([[0.0], np.cumsum(0.5 * (velocity[1:] + velocity[:-1]) * 1e-3)])
    for t in (0.0, 0.2, 0.9, TROT_START_S + RAMP_S, 4.0, 12.0):
        k = round(t * 1000)
        assert commanded_distance_m(SPEED, t) == pytest.approx(distance[k], abs=1e-9), t


@pytest.mark.slow
def test_a_simulated_walks_page(tmp_path, robot):
    """A real walk (0.5 s measured), its report and page: the caption above, the camera on the
    trunk at the last frame."""
    from leg_pin.analysis.walk.report import walk_report
    from leg_pin.model.quadruped_description import load_quadruped_parameters
    from leg_pin.sim.walk import simulate_walk
    from leg_pin.viewer.walk import write_walk_page

    params = load_quadruped_parameters()
    trot = TrotSpec("straight", 0.3, 0.15, 1.0, height_m=params.leg.nominal_height)
    report = walk_report(simulate_walk(WalkSpec(trot, 0.5), params), quasi_static=False)
    page = write_walk_page(report, tmp_path / "walk.html", robot)
    html = page.read_text(encoding="utf-8")
    frames = report.as_trot_result(25.0)
    caption = scene.embedded_caption(html)
    assert caption == walk_caption(report.result, report.metrics, len(frames.t), 25.0)
    assert "commanded 0.60 m/s straight for 0.5 s" in caption and "planned" not in caption
    assert scene.embedded_view(html)["follow"] == FOLLOW_PATH
    (animation,) = [c for c in scene.embedded_commands(html) if c["type"] == "set_animation"]
    (follow,) = [a for a in animation["animations"] if a["path"] == FOLLOW_PATH]
    target = np.array(follow["clip"]["tracks"][0]["values"]).reshape(-1, 3)
    # the camera's target ends over the trunk, within the trot's sway about its steady progress
    assert_close(target[-1, :2], frames.trunk_position_m[-1, :2], atol=0.03, what="last target [m]")
