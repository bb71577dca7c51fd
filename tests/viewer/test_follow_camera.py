"""The quadruped's camera follows the trunk: the recorded animation carries the orbit target along
the trunk's smoothed horizontal path, the page keeps the eye at its offset, the leg's camera stays
fixed.

Read from the page's embedded animation data (what the browser plays), and in headless chromium
(``browser`` marker): three.js's camera at the last frame.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import assert_close, chromium_path, require_browser

from leg_pin.motion.gait import GaitSpec, foot_trajectory, sample_times
from leg_pin.motion.trot import TrotSpec
from leg_pin.quadruped.trot import trot_motion
from leg_pin.viewer import _scene as scene
from leg_pin.viewer.camera import FOLLOW_MARGIN, default_camera, smooth_path
from leg_pin.viewer.recording import FOLLOW_PATH, LIGHTS_PATH, record_foot_motion
from leg_pin.viewer.trot import record_trot

TROT = TrotSpec("straight", 0.3, 0.1)
PERIODS, FPS = 3, 20.0


@pytest.fixture(scope="module")
def trot_page(robot, tmp_path_factory):
    recording = record_trot(robot, TROT, periods=PERIODS, fps=FPS)
    html = recording.write_html(tmp_path_factory.mktemp("trot") / "trot.html")
    return recording, html


def _clips(html) -> dict[str, dict[str, np.ndarray]]:
    (animation,) = [
        c for c in scene.embedded_commands(html.read_text()) if c["type"] == "set_animation"
    ]
    return {
        a["path"]: {
            t["name"]: np.array(t["values"], dtype=float).reshape(len(t["times"]), -1)
            for t in a["clip"]["tracks"]
        }
        for a in animation["animations"]
    }


def test_smooth_path_turns_a_stop_and_go_advance_into_its_steady_progress():
    t = np.linspace(0.0, 3.0, 61)  # 3 periods of 1 s at 20 fps
    steady = np.column_stack([0.6 * t, 0.1 * t])
    assert_close(smooth_path(steady, 20), steady, atol=1e-12, what="a steady advance [m]")
    jerky = steady + np.column_stack([0.05 * np.sin(2 * np.pi * t) ** 3, np.zeros_like(t)])
    # one period's mean everywhere, the ends included (continued by their shifted periods)
    assert_close(smooth_path(jerky, 20), steady, atol=1e-12, what="stop-and-go averaged [m]")
    assert smooth_path(jerky, 1).tolist() == jerky.tolist()
    short = jerky[:15]  # less than a period: a window shrinking to the ends
    smooth = smooth_path(short, 20)
    assert_close(smooth[[0, -1]], short[[0, -1]], atol=1e-15, what="ends of a short path [m]")
    assert np.abs(np.diff(smooth[:, 0], 2)).max() < np.abs(np.diff(short[:, 0], 2)).max()


def test_the_camera_target_tracks_the_trunk_and_the_eye_keeps_its_offset(trot_page):
    recording, html = trot_page
    view = scene.embedded_view(html.read_text())
    assert view["follow"] == FOLLOW_PATH == recording.follow_path
    clips = _clips(html)
    target = clips[FOLLOW_PATH][".position"]  # the orbit target at each frame, world (Z up) [m]
    t = recording.times_s
    trunk = trot_motion(TROT, t).trunk_position_m
    assert target.shape == (len(t), 3)
    camera = recording.camera
    offset = np.subtract(camera.position_m, camera.target_m)
    assert_close(target[0], camera.target_m, atol=1e-12, what="target at the first frame [m]")
    # the page keeps eye - target fixed: the eye at the last frame is the trunk's last horizontal
    # position (at half the trot's height) plus the camera's offset, to within how far the
    # stop-and-go trunk departs from its steady progress (36 mm at step 0.3 m)
    eye_last = np.asarray(camera.position_m) + target[-1] - target[0]
    expected = np.array([trunk[-1, 0], trunk[-1, 1], 0.5 * TROT.height_m]) + offset
    assert_close(eye_last, expected, atol=0.04, what="eye at the last frame [m]")
    travelled = trunk[-1, 0] - trunk[0, 0]
    assert travelled == pytest.approx(2 * TROT.step_m * PERIODS, rel=1e-9)  # 1.8 m walked
    # every frame: as close (the stop-and-go advance averaged over a period)
    lag = np.abs(target[:, :2] - trunk[:, :2]).max()
    assert lag <= 0.04, lag
    # and smoother: the target's largest frame-to-frame change of speed is a fraction of the trunk's
    jerk_target = np.abs(np.diff(target[:, 0], 2)).max()
    jerk_trunk = np.abs(np.diff(trunk[:, 0], 2)).max()
    assert jerk_target <= 0.25 * jerk_trunk, (jerk_target, jerk_trunk)
    # the lights come along
    assert_close(clips[LIGHTS_PATH][".position"], target - target[0], atol=1e-12, what="lights [m]")


def test_the_following_camera_keeps_every_body_in_view_all_along(trot_page):
    """The view axis points at the moving target; every body's origin stays within the vertical
    half-angle of the field of view at every frame (with the framing's margin), from a camera
    closer than one framing the whole walk."""
    recording, html = trot_page
    target = _clips(html)[FOLLOW_PATH][".position"]
    camera = recording.camera
    eyes = np.asarray(camera.position_m) + target - target[0]
    axis = target - eyes
    distance = float(np.linalg.norm(axis[0]))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    worst = 0.0
    for body in recording.bodies.values():
        rays = body.poses[:, :3, 3] - eyes
        cosines = np.einsum("ni,ni->n", rays, axis) / np.linalg.norm(rays, axis=1)
        worst = max(worst, float(np.degrees(np.arccos(np.clip(cosines, -1.0, 1.0))).max()))
    assert worst <= 0.5 * camera.fov_deg / FOLLOW_MARGIN, worst
    walked = target[-1, 0] - target[0, 0]
    assert walked == pytest.approx(2 * TROT.step_m * PERIODS, rel=1e-9)
    # closer than a fixed camera framing the whole walk: it frames the robot
    everything = np.concatenate([body.poses[:, :3, 3] for body in recording.bodies.values()])
    fixed = default_camera(everything, (walked, 0.0))
    assert distance < 0.8 * np.linalg.norm(np.subtract(fixed.position_m, fixed.target_m))


def test_the_leg_camera_stays_fixed(leg, params):
    spec = GaitSpec()
    frames = foot_trajectory(spec, sample_times(spec, 21))
    recording = record_foot_motion(leg, frames.t, frames.p, params=params)
    html = recording.html()
    assert recording.follow_path is None and scene.embedded_view(html)["follow"] is None
    (animation,) = [c for c in scene.embedded_commands(html) if c["type"] == "set_animation"]
    paths = {a["path"] for a in animation["animations"]}
    assert FOLLOW_PATH not in paths and LIGHTS_PATH not in paths


#: three.js's camera at the last frame, the animation paused there.
CAMERA_AT = """(t) => {
    viewer.animator.pause();
    viewer.animator.seek(t);
    viewer.render();
    return {position: viewer.camera.position.toArray(), target: viewer.controls.target.toArray()};
}"""


@pytest.mark.slow
@pytest.mark.browser
def test_the_page_moves_the_camera_with_the_trunk_in_chromium(trot_page, tmp_path):
    from playwright.sync_api import sync_playwright

    recording, html = trot_page
    target = _clips(html)[FOLLOW_PATH][".position"]
    camera = recording.camera
    require_browser()
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(
            executable_path=chromium_path(),
            headless=True,
            args=["--no-sandbox", "--disable-gpu", "--use-angle=swiftshader", "--disable-quic"],
        )
        try:
            page = browser.new_page()
            page.goto(html.as_uri())
            page.wait_for_function("window.viewer && viewer.animator.actions.length > 0")
            views = [page.evaluate(CAMERA_AT, float(t)) for t in recording.times_s[[0, 30, -1]]]
        finally:
            browser.close()
    for view, k in zip(views, (0, 30, len(target) - 1), strict=True):
        shift = target[k] - target[0]
        assert_close(
            view["target"],
            scene.three_position(np.asarray(camera.target_m) + shift),
            atol=2e-6,  # three.js keeps keyframes in float32
            what=f"orbit target at frame {k} (three.js axes) [m]",
        )
        assert_close(
            view["position"],
            scene.three_position(np.asarray(camera.position_m) + shift),
            atol=2e-6,
            what=f"eye at frame {k} (three.js axes) [m]",
        )
