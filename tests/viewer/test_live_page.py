"""The live page opens as the recording's self-contained page does: same title, caption, camera
(position, orbit target, field of view) and followed point; served on 127.0.0.1 only, the server
stopped by the test.

Without a browser: the page the server serves is compared with the HTML page's, and the scene a
websocket client receives (what the browser would) with the HTML page's embedded commands. With
chromium (``browser`` marker): both pages opened, the camera read from three.js.
"""

from __future__ import annotations

import asyncio
import urllib.request

import pytest
from helpers import assert_close, chromium_path, require_browser, wait_gone

from leg_pin.motion.gait import GaitSpec, foot_trajectory, gait_trajectory, sample_times
from leg_pin.motion.trot import TrotSpec
from leg_pin.viewer import _scene as scene
from leg_pin.viewer.live import LIVE_HOST, LiveServer
from leg_pin.viewer.recording import FOLLOW_PATH, record_foot_motion
from leg_pin.viewer.trot import record_trot

#: Path of meshcat's default camera object.
CAMERA_PATH = "/Cameras/default/rotated/<object>"


@pytest.fixture(scope="module")
def leg_recording(leg, params):
    spec = GaitSpec()
    frames = foot_trajectory(spec, sample_times(spec, 51))
    return record_foot_motion(
        leg,
        frames.t,
        frames.p,
        params=params,
        ground_force_n=frames.f_ground,
        foot_path_m=gait_trajectory(spec, 201).p,
        ground_z_m=-spec.height_m,
        title="leg_pin: live page test",
        caption="hybrid leg <live> & file\nsecond line",
    )


@pytest.fixture(scope="module")
def trot_recording(robot):
    return record_trot(robot, TrotSpec("straight", 0.3, 0.1), periods=1, fps=10.0)


def _get(url: str) -> str:
    with urllib.request.urlopen(url, timeout=10) as response:
        assert response.status == 200
        return response.read().decode("utf-8")


async def _scene_messages(ws_url: str, quiet_s: float = 1.0) -> list[dict]:
    """The scene a websocket client of the server receives on connecting, until ``quiet_s`` of
    silence."""
    import tornado.websocket

    connection = await tornado.websocket.websocket_connect(ws_url)
    messages = []
    try:
        while True:
            try:
                message = await asyncio.wait_for(connection.read_message(), quiet_s)
            except asyncio.TimeoutError:
                return messages
            assert message is not None, "the server closed the websocket"
            messages.append(scene.unpack(message))
    finally:
        connection.close()


def _camera_properties(commands: list[dict]) -> dict[str, object]:
    return {
        c["property"]: c["value"]
        for c in commands
        if c["type"] == "set_property" and c["path"] == CAMERA_PATH
    }


@pytest.mark.parametrize("which", ["leg", "trot"])
def test_live_page_has_the_html_pages_title_caption_camera_and_scene(
    which, leg_recording, trot_recording
):
    recording = leg_recording if which == "leg" else trot_recording
    html = recording.html()
    with LiveServer() as server:
        pid = server.pid
        assert server.web_url.startswith(f"http://{LIVE_HOST}:")
        server.show(recording)
        live = _get(server.web_url)
        port = server.web_url.split(":")[2].split("/")[0]
        received = asyncio.run(_scene_messages(f"ws://{LIVE_HOST}:{port}/"))
        bundle = urllib.request.urlopen(server.web_url + "main.min.js", timeout=10).read()
    assert wait_gone(pid, 5.0), f"meshcat server {pid} still running"

    assert scene.embedded_caption(live) == scene.embedded_caption(html) == recording.caption
    assert live.split("<title>")[1].split("</title>")[0] == html.split("<title>")[1].split("<")[0]
    view, live_view = scene.embedded_view(html), scene.embedded_view(live)
    assert live_view == {**view, "live": True} and view["live"] is False
    assert_close(
        view["target"],
        scene.three_position(recording.camera.target_m),
        atol=0.0,
        what="orbit target (three.js axes) [m]",
    )
    assert view["follow"] == (FOLLOW_PATH if which == "trot" else None)
    # the page sets the camera when it loads, the rest of the scene comes over the websocket
    assert scene.embedded_commands(live) == recording.camera_commands()
    assert (
        '<script src="main.min.js"></script>' in live and bundle == scene.bundle_path().read_bytes()
    )

    embedded = scene.embedded_commands(html)
    camera = _camera_properties(embedded)
    assert set(camera) == {"fov", "position"}
    assert _camera_properties(scene.embedded_commands(live)) == camera  # the HTML page's camera
    assert camera["position"] == scene.three_position(recording.camera.position_m)
    assert _camera_properties(received) == {}  # no later camera command undoes the page's
    objects = {c["path"] for c in embedded if c["type"] == "set_object"}
    assert {c["path"] for c in received if c["type"] == "set_object"} == objects
    (animation,) = [c for c in received if c["type"] == "set_animation"]
    (expected,) = [c for c in embedded if c["type"] == "set_animation"]
    assert animation == expected


def test_live_server_before_any_recording_serves_meshcats_own_page():
    with LiveServer() as server:
        pid = server.pid
        page = _get(server.web_url)
    assert wait_gone(pid, 5.0)
    assert "<title>MeshCat</title>" in page and "leg-pin-caption" not in page


# --------------------------------------------------------------------------------------------
# In a real browser

#: Software WebGL in headless chromium (as tests/viewer/test_recording.py).
CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--enable-unsafe-swiftshader",
    "--use-angle=swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
]

#: What the page shows at given instants of the animation (paused at each).
VIEWS_AT = """(times) => {
    viewer.animator.pause();
    return times.map(t => {
        viewer.animator.seek(t);
        viewer.render();
        return {position: viewer.camera.position.toArray(),
                target: viewer.controls.target.toArray(), fov: viewer.camera.fov,
                title: document.title,
                caption: document.getElementById("leg-pin-caption").textContent};
    });
}"""


def _views_in_browser(context, url: str, times_s: list[float], actions: int) -> list[dict]:
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda exc: errors.append(f"pageerror: {exc}"))
    page.on("console", lambda m: errors.append(f"console: {m.text}") if m.type == "error" else None)
    page.goto(url)
    page.wait_for_function(
        f"window.viewer && viewer.animator.actions.length >= {actions}", timeout=30000
    )
    page.wait_for_timeout(300)
    views = page.evaluate(VIEWS_AT, times_s)
    page.close()
    assert errors == []
    return views


@pytest.mark.slow
@pytest.mark.browser
def test_live_and_html_pages_open_with_the_same_camera_in_chromium(
    leg_recording, trot_recording, tmp_path
):
    from playwright.sync_api import sync_playwright

    require_browser()
    with sync_playwright() as playwright:
        context = playwright.chromium.launch_persistent_context(
            str(tmp_path / "profile"),
            executable_path=chromium_path(),
            headless=True,
            args=CHROMIUM_FLAGS,
            viewport={"width": 1000, "height": 700},
        )
        try:
            for recording in (leg_recording, trot_recording):
                (animation,) = [
                    c
                    for c in scene.embedded_commands(recording.html())
                    if c["type"] == "set_animation"
                ]
                actions = len(animation["animations"])
                file_url = recording.write_html(tmp_path / "page.html").as_uri()
                end = float(recording.times_s[-1])
                times = [0.0, 0.5 * end, end]
                with LiveServer() as server:
                    server.show(recording)
                    live = _views_in_browser(context, server.web_url, times, actions)
                html = _views_in_browser(context, file_url, times, actions)
                for t, live_view, html_view in zip(times, live, html, strict=True):
                    for key in ("position", "target"):
                        assert_close(
                            live_view[key], html_view[key], atol=1e-6, what=f"{key} at t = {t:g} s"
                        )
                    for key in ("fov", "caption", "title"):
                        assert live_view[key] == html_view[key], (key, t)
                    assert html_view["caption"] == recording.caption
        finally:
            context.close()
