"""Off-screen meshcat recording: the page in a real headless browser (network blocked), recorded
poses against Pinocchio's forward kinematics, the live server's lifetime, and bad input.
"""

from __future__ import annotations

import io
import os
import re
import urllib.request
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from helpers import assert_close, chromium_path, require_browser, wait_gone

from leg_pin.errors import ViewerError
from leg_pin.model.configuration import configuration_from_foot
from leg_pin.motion.gait import GaitSpec, foot_trajectory, gait_trajectory, sample_times
from leg_pin.viewer import _scene as scene
from leg_pin.viewer.bodies import load_visual_model
from leg_pin.viewer.extras import DEFAULT_PEAK_ARROW_M, ForceArrow, MotionContext, RenderedExtra
from leg_pin.viewer.live import LiveServer
from leg_pin.viewer.recording import record_foot_motion, record_motion

#: Software WebGL in headless chromium (--use-gl=swiftshader renders a white page).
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


FPS = 50


#: Frames compared with forward kinematics (the last one, t = period, wraps to 0 in the browser).
CHECK_FRAMES = (0, 13, 37, 50, 51, 88)


#: three.js keeps keyframes in float32: tolerance of the in-browser poses [m, and rotation entries].
FLOAT32_POSE_TOL = 2e-6


@pytest.fixture(scope="module")
def visual_model(leg):
    return load_visual_model(leg.model, leg.urdf_path)


@pytest.fixture(scope="module")
def validation_gait():
    spec = GaitSpec()
    return spec, foot_trajectory(spec, sample_times(spec, round(spec.period_s * FPS) + 1))


@pytest.fixture(scope="module")
def recording(leg, params, visual_model, validation_gait):
    spec, frames = validation_gait
    return record_foot_motion(
        leg,
        frames.t,
        frames.p,
        params=params,
        ground_force_n=frames.f_ground,
        foot_path_m=gait_trajectory(spec, 401).p,
        ground_z_m=-spec.height_m,
        visual_model=visual_model,
    )


@pytest.fixture(scope="module")
def page_path(recording, tmp_path_factory) -> Path:
    return recording.write_html(tmp_path_factory.mktemp("page") / "validation gait.html")


def _commands(path: Path) -> list[dict]:
    return scene.embedded_commands(path.read_text(encoding="utf-8"))


def _clips(commands: list[dict]) -> dict[str, dict[str, dict]]:
    (animation,) = [c for c in commands if c["type"] == "set_animation"]
    return {a["path"]: {t["name"]: t for t in a["clip"]["tracks"]} for a in animation["animations"]}


def _transforms(commands: list[dict]) -> dict[str, np.ndarray]:
    out = {}
    for c in commands:
        if c["type"] == "set_transform":
            out[c["path"]] = (
                np.array(c["matrix"], dtype=float).reshape(4, 4).T
            )  # column-major on the wire
    return out


def _moving_body_paths(leg, visual_model) -> set[str]:
    model = leg.model
    frames = {int(g.parentFrame) for g in visual_model.geometryObjects}
    return {
        f"/meshcat/leg/{model.frames[f].name}"
        for f in frames
        if int(model.frames[f].parentJoint) != 0
    }


# --------------------------------------------------------------------------------------------
# The page's data against Pinocchio


def test_embedded_animation_has_a_track_for_every_moving_body(leg, visual_model, page_path):
    clips = _clips(_commands(page_path))
    expected = _moving_body_paths(leg, visual_model)
    assert len(expected) == 15
    bodies = {p for p in clips if p.startswith("/meshcat/leg/")}
    assert bodies == expected
    assert "/meshcat/leg/hip_mount" not in clips  # fixed to the hip: a static transform only
    for path in expected:
        times = np.array(clips[path][".position"]["times"])
        assert_close(times, np.arange(101) / FPS, atol=1e-12, what=f"{path} key times [s]")
        assert len(clips[path][".position"]["values"]) == 3 * 101
        assert len(clips[path][".quaternion"]["values"]) == 4 * 101
    assert set(clips) - bodies == {
        "/meshcat/extras/ground_force/shaft",
        "/meshcat/extras/ground_force/head",
    }


def test_recorded_poses_equal_pinocchio_geometry_placements(
    leg, visual_model, page_path, validation_gait
):
    """Rebuild every primitive's world pose from the page's data (body track x its offset) and
    compare with pin.updateGeometryPlacements at the configuration of the gait at that instant."""
    spec, _ = validation_gait
    commands = _commands(page_path)
    clips, transforms = _clips(commands), _transforms(commands)
    model, data = leg.model, leg.model.createData()
    geom_data = visual_model.createData()
    for k in CHECK_FRAMES:
        t_k = clips["/meshcat/leg/foot"][".position"]["times"][k]
        foot = foot_trajectory(spec, np.array([t_k])).p[0]
        q = configuration_from_foot(leg, foot)
        pin.updateGeometryPlacements(model, data, visual_model, geom_data, q)
        for i, geom in enumerate(visual_model.geometryObjects):
            body_path = f"/meshcat/leg/{model.frames[geom.parentFrame].name}"
            if body_path in clips:
                track = clips[body_path]
                body = np.eye(4)
                body[:3, 3] = track[".position"]["values"][3 * k : 3 * k + 3]
                body[:3, :3] = scene.rotation_from_xyzw(
                    track[".quaternion"]["values"][4 * k : 4 * k + 4]
                )
            else:
                body = transforms[body_path]
            recorded = body @ transforms[f"{body_path}/{geom.name}"]
            expected = geom_data.oMg[i].homogeneous
            assert_close(
                recorded[:3, 3],
                expected[:3, 3],
                atol=1e-12,
                what=f"{geom.name} position at frame {k} [m]",
            )
            assert_close(
                recorded[:3, :3],
                expected[:3, :3],
                atol=1e-12,
                what=f"{geom.name} rotation at frame {k}",
            )
        foot_track = clips["/meshcat/leg/foot"][".position"]["values"][3 * k : 3 * k + 3]
        assert_close(foot_track, foot, atol=1e-12, what=f"foot point I at t = {t_k} s [m]")


def test_force_arrow_follows_the_ground_force(page_path, validation_gait):
    _, frames = validation_gait
    clips = _clips(_commands(page_path))
    shaft = clips["/meshcat/extras/ground_force/shaft"]
    visible = np.array(shaft[".visible"]["values"])
    np.testing.assert_array_equal(visible, np.linalg.norm(frames.f_ground, axis=1) > 0.0)
    assert visible.any() and not visible.all()
    scale = np.array(shaft[".scale"]["values"]).reshape(-1, 3)
    tail = np.array(shaft[".position"]["values"]).reshape(-1, 3)
    peak = np.linalg.norm(frames.f_ground, axis=1).max()
    length_m = DEFAULT_PEAK_ARROW_M * np.linalg.norm(frames.f_ground[visible], axis=1) / peak
    assert_close(scale[visible, 1], length_m, atol=1e-12, what="arrow length [m]")
    assert_close(tail[visible], frames.p[visible], atol=1e-12, what="arrow tail = foot point [m]")
    head = np.array(clips["/meshcat/extras/ground_force/head"][".position"]["values"]).reshape(
        -1, 3
    )
    direction = frames.f_ground[visible] / np.linalg.norm(
        frames.f_ground[visible], axis=1, keepdims=True
    )
    assert_close(
        head[visible],
        frames.p[visible] + length_m[:, None] * direction,
        atol=1e-12,
        what="arrow head [m]",
    )


def test_scene_shows_leg_colours_hip_mount_ground_path_and_frames_the_motion(
    leg, visual_model, page_path, recording
):
    from leg_pin.model.description import MATERIALS

    commands = _commands(page_path)
    objects = {c["path"]: c["object"] for c in commands if c["type"] == "set_object"}
    transforms = _transforms(commands)

    # Every primitive of the URDF in its material's colour (8 bits per channel); every material a
    # visual of the URDF refers to appears.
    def rgb(colour: int) -> np.ndarray:
        return np.array([(colour >> 16) & 255, (colour >> 8) & 255, colour & 255]) / 255.0

    used = []
    for geom in visual_model.geometryObjects:
        obj = objects[f"/meshcat/leg/{leg.model.frames[geom.parentFrame].name}/{geom.name}"]
        used.append(rgb(obj["materials"][0]["color"]))
        assert_close(
            used[-1], geom.meshColor[:3], atol=0.5 / 255 + 1e-6, what=f"colour of {geom.name}"
        )
    referenced = set(re.findall(r'<material name="([^"]+)"/>', leg.urdf_path.read_text()))
    assert len(referenced) == 9
    for material in referenced:
        gap = np.abs(np.array(used) - np.array(MATERIALS[material][:3])).max(axis=1).min()
        assert gap <= 0.5 / 255 + 1e-6, f"no primitive in the {material} colour"
    # The hip mount (static, three boxes).
    assert [
        objects[f"/meshcat/leg/hip_mount/hip_mount_{i}"]["geometries"][0]["type"] for i in range(3)
    ] == ["BoxGeometry"] * 3
    # Ground tile: top face at the stance height z = -0.8 m.
    ground = objects["/meshcat/extras/ground"]["geometries"][0]
    assert_close(
        transforms["/meshcat/extras/ground"][2, 3] + 0.5 * ground["depth"],
        -0.8,
        atol=1e-12,
        what="ground",
    )
    # Foot path tube: rings of 8 vertices, 4 mm around points of the gait's foot path.
    tube = objects["/meshcat/extras/foot_path"]["geometries"][0]["data"]["attributes"]["position"]
    rings = np.frombuffer(tube["array"].data, dtype=np.float32).astype(float).reshape(-1, 8, 3)
    centres = rings.mean(axis=1)
    path = gait_trajectory(GaitSpec(), 401).p
    nearest = np.min(np.linalg.norm(centres[:, None, :] - path[None, :, :], axis=2), axis=1)
    assert len(rings) >= 150
    assert_close(
        nearest, np.zeros(len(centres)), atol=1e-6, what="tube centre off the foot path [m]"
    )
    radius = np.linalg.norm(rings - centres[:, None, :], axis=2)
    assert_close(radius, np.full(radius.shape, 0.004), atol=1e-6, what="tube radius [m]")
    # Camera: every primitive at every frame inside the vertical field of view, and the lateral
    # foot motion (along Y) not seen end-on.
    camera = recording.camera
    eye, target = np.array(camera.position_m), np.array(camera.target_m)
    axis = (target - eye) / np.linalg.norm(target - eye)
    for body in recording.bodies.values():
        for offset in body.geometry_offsets.values():
            rays = (body.poses @ offset)[:, :3, 3] - eye
            angle = np.degrees(np.arccos(rays @ axis / np.linalg.norm(rays, axis=1)))
            assert angle.max() < 0.5 * camera.fov_deg
    assert (
        np.degrees(np.arccos(abs(axis[1]))) > 30.0
    )  # the view direction is 36 deg from -Y toward +X


def test_packed_commands_are_the_bytes_meshcat_itself_would_send(recording):
    """pack() uses msgpack's C encoder; meshcat's client encodes with umsgpack: the same bytes, so
    the page's viewer decodes exactly what a live meshcat server would have been sent."""
    import umsgpack

    def typed_arrays(obj) -> int:  # meshcat's numpy arrays (umsgpack.Ext) among the values
        if isinstance(obj, umsgpack.Ext):
            return 1
        values = (
            obj.values() if isinstance(obj, dict) else obj if isinstance(obj, (list, tuple)) else ()
        )
        return sum(typed_arrays(v) for v in values)

    commands = recording.commands()
    assert typed_arrays(commands) > 0
    for command in commands:
        assert scene.pack(command) == umsgpack.packb(command), command["type"]
    with pytest.raises(TypeError, match="cannot encode object in a meshcat command"):
        scene.pack({"type": "set_property", "value": object()})


def test_page_loads_nothing_from_urls(page_path):
    html = page_path.read_text(encoding="utf-8")
    assert re.search(r"<(script|img|iframe)[^>]*\bsrc\s*=", html, re.I) is None
    assert re.search(r"<link\b", html, re.I) is None
    assert (
        "default-src 'none'" in html
    )  # Content-Security-Policy: no fetch, script or font from any URL
    assert html.count("<script") == 4  # commands (json), view (json), meshcat bundle, start-up
    assert page_path.stat().st_size <= 2e6


# --------------------------------------------------------------------------------------------
# The page in a real browser


@pytest.fixture(scope="module")
def browser_context(tmp_path_factory):
    from playwright.sync_api import sync_playwright

    require_browser()
    with sync_playwright() as playwright:
        context = playwright.chromium.launch_persistent_context(
            str(tmp_path_factory.mktemp("chromium-profile")),  # fresh --user-data-dir
            executable_path=chromium_path(),
            headless=True,
            args=CHROMIUM_FLAGS,
            viewport={"width": 1000, "height": 700},
        )
        try:
            yield context
        finally:
            context.close()


def _open(context, url: str, allowed_prefixes: tuple[str, ...]):
    """Open ``url``; any request not starting with an allowed prefix is aborted and recorded."""
    page = context.new_page()
    log = {"errors": [], "blocked": [], "requests": []}
    page.on("pageerror", lambda exc: log["errors"].append(f"pageerror: {exc}"))
    page.on(
        "console",
        lambda msg: log["errors"].append(f"console: {msg.text}") if msg.type == "error" else None,
    )

    def route(r):
        log["requests"].append(r.request.url)
        if r.request.url.startswith(allowed_prefixes):
            r.continue_()
        else:
            log["blocked"].append(r.request.url)
            r.abort()

    page.route("**/*", route)
    page.goto(url)
    return page, log


ANIMATION_STATE = """() => {
    const path = (o) => { const names = [];
                          for (; o && o !== viewer.scene; o = o.parent) names.unshift(o.name);
                          return "/" + names.join("/"); };
    return viewer.animator.actions.map(a => ({
        path: path(a.getRoot()), loop: a.loop, repetitions: a.repetitions, paused: a.paused,
        tracks: Object.fromEntries(a.getClip().tracks.map(t => [t.name, t.times.length]))}));
}"""


BROWSER_POSES = """([paths, times]) => {
    const THREE = MeshCat.THREE;
    viewer.animator.pause();
    viewer.scene.updateMatrixWorld(true);
    const sceneInverse = viewer.scene.matrixWorld.clone().invert();  // three.js Y-up -> robot Z-up
    return times.map(t => {
        viewer.animator.seek(t);
        viewer.scene.updateMatrixWorld(true);
        const row = {};
        for (const p of paths) {
            const obj = viewer.scene_tree.find(p.split("/").filter(s => s.length)).object;
            row[p] = new THREE.Matrix4().multiplyMatrices(sceneInverse, obj.matrixWorld).toArray();
        }
        return row;
    });
}"""


def _colour_pixels(png: bytes, rgb, tol: float = 0.035) -> int:
    """Pixels whose chromaticity (r, g, b)/(r + g + b) is within ``tol`` of the colour's and that
    are not dark (shading scales the colour; the chromaticity survives)."""
    from PIL import Image

    pixels = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=float).reshape(-1, 3)
    total = pixels.sum(axis=1)
    lit = total > 60.0
    chroma = pixels[lit] / total[lit, None]
    target = np.asarray(rgb, dtype=float) / np.sum(rgb)
    return int(np.sum(np.abs(chroma - target).max(axis=1) < tol))


@pytest.mark.slow
@pytest.mark.browser
def test_page_plays_in_a_headless_browser_with_network_blocked(
    browser_context, page_path, recording, leg, visual_model
):
    from leg_pin.model.description import MATERIALS

    browser_context.set_offline(True)
    try:
        page, log = _open(browser_context, page_path.as_uri(), ("file://",))
        page.wait_for_function("window.viewer && viewer.animator.actions.length > 0", timeout=30000)
        page.wait_for_timeout(300)  # a few animation frames
        state = page.evaluate(ANIMATION_STATE)
        paths = [recording.bodies[name].path for name in recording.moving_bodies]
        poses = page.evaluate(
            BROWSER_POSES, [paths, [float(recording.times_s[k]) for k in CHECK_FRAMES]]
        )
        page.evaluate(
            "() => { viewer.animator.seek(1.5); viewer.render(); }"
        )  # mid-stance: arrow shown
        png = page.screenshot()
        page.close()
    finally:
        browser_context.set_offline(False)

    assert log["errors"] == []
    assert log["blocked"] == []
    assert log["requests"] == [page_path.as_uri()]

    by_path = {s["path"]: s for s in state}
    expected = _moving_body_paths(leg, visual_model)
    assert expected <= set(by_path)
    for path in expected:
        s = by_path[path]
        assert s["tracks"] == {".position": 101, ".quaternion": 101}
        assert (
            s["loop"] == 2201 and s["repetitions"] == float("inf") and not s["paused"]
        )  # THREE.LoopRepeat

    for row, k in zip(poses, CHECK_FRAMES, strict=True):
        for name in recording.moving_bodies:
            body = recording.bodies[name]
            matrix = np.array(row[body.path]).reshape(4, 4).T
            assert_close(
                matrix,
                body.poses[k],
                atol=FLOAT32_POSE_TOL,
                what=f"browser pose of {name} at frame {k}",
            )

    for material in ("crank", "barrel", "rod_a", "rod_b"):
        count = _colour_pixels(png, MATERIALS[material][:3])
        assert count >= 200, f"screenshot shows only {count} pixels of the {material} colour"
    assert _colour_pixels(png, (1.0, 0.80, 0.0)) >= 100, (
        "ground-force arrow not visible in mid-stance"
    )


def test_failed_write_leaves_no_partial_file(recording, tmp_path, monkeypatch):
    out = tmp_path / "page.html"
    out.write_text("previous page")
    real_fdopen = os.fdopen

    class DiskFull:
        def __init__(self, handle):
            self.handle = handle

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.handle.close()

        def write(self, data):
            self.handle.write(
                data[: len(data) // 2]
            )  # half the page reaches the disk, then the disk is full
            raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fdopen", lambda fd, mode: DiskFull(real_fdopen(fd, mode)))
    with pytest.raises(
        ViewerError, match=f"^cannot write {re.escape(str(out))}: No space left on device$"
    ):
        recording.write_html(out)  # the atomic writer's message, once
    assert out.read_text() == "previous page"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["page.html"]


def test_write_html_refuses_an_unwritable_path_before_building_the_page(
    recording, tmp_path, monkeypatch
):
    """The atomic writer's own check (``leg_pin._util.atomic.check_output_writable``), raised as a
    ViewerError."""
    monkeypatch.setattr(
        recording, "html", lambda: pytest.fail("the page was built for a path it cannot write")
    )
    read_only = tmp_path / "read-only.html"
    read_only.write_text("previous page")
    read_only.chmod(0o444)
    missing = tmp_path / "missing" / "page.html"
    for path, message in (
        (missing, f"cannot write {missing}: output folder {missing.parent} does not exist"),
        (tmp_path, f"cannot write {tmp_path}: it is a folder"),
        (read_only, f"cannot write {read_only}: it is read-only (mode 0444)"),
    ):
        with pytest.raises(ViewerError, match=f"^{re.escape(message)}"):
            recording.write_html(path)
    assert read_only.read_text() == "previous page"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["read-only.html"]


def test_record_motion_rejects_bad_configurations(leg, visual_model, validation_gait):
    _, frames = validation_gait
    qs = configuration_from_foot(leg, frames.p[:5])
    times = frames.t[:5]
    bad = qs.copy()
    bad[3, 2] = np.nan
    with pytest.raises(ViewerError, match=r"configurations q \(nq = 15\): entry 3 is not finite"):
        record_motion(leg.model, visual_model, bad, times)
    with pytest.raises(ViewerError, match=r"expected shape \(N, 15\), got \(5, 14\)"):
        record_motion(leg.model, visual_model, qs[:, :14], times)
    with pytest.raises(ViewerError, match="frame 2 at t = 0.02 s follows t = 0.04 s"):
        record_motion(leg.model, visual_model, qs, times[[0, 2, 1, 3, 4]])
    with pytest.raises(ViewerError, match="frame 'no_such_frame' is not in the model"):
        record_motion(
            leg.model,
            visual_model,
            qs,
            times,
            extras=[ForceArrow("f", np.ones((5, 3)), frame="no_such_frame")],
        )
    with pytest.raises(ViewerError, match=r"expected shape \(5, 3\), got \(4, 3\)"):
        record_motion(
            leg.model,
            visual_model,
            qs,
            times,
            extras=[ForceArrow("f", np.ones((4, 3)), frame="foot")],
        )
    with pytest.raises(ViewerError, match="unknown scene extra 'ground'"):
        record_motion(leg.model, visual_model, qs, times, extras=["ground"])


@pytest.mark.parametrize(
    "edit", [{"geometry__l": 0.27}, {"geometry__l7": 0.13}], ids=["pantograph-side", "crank"]
)
def test_the_leg_is_drawn_with_its_own_parameters_only(
    leg, params, visual_model, validation_gait, edit
):
    """Another leg's parameters (a pantograph side or lateral crank of a user's leg) would pose the
    packaged links with joints that do not fit: refused, its loops named."""
    _, frames = validation_gait
    other = params.replace(**edit)
    with pytest.raises(
        ViewerError, match="not those the leg model was built from: its loops open by"
    ):
        record_foot_motion(leg, frames.t[:5], frames.p[:5], params=other, visual_model=visual_model)


def test_a_new_kind_of_extra_renders_itself_into_the_recording(leg, visual_model, validation_gait):
    """record_motion only collects what each extra renders: a class with a render method is
    enough."""
    _, frames = validation_gait
    qs = configuration_from_foot(leg, frames.p[:5])
    times = frames.t[:5]

    class FootMarker:
        """A marker following the foot frame: one object, a position track, a caption line."""

        def render(self, motion: MotionContext) -> RenderedExtra:
            origins = motion.frame_origins("foot", "foot marker")
            poses = np.array([scene.homogeneous(translation=o) for o in origins])
            path = "/meshcat/extras/marker"
            return RenderedExtra(
                commands=[scene.set_transform(path, poses[0])],
                clips={path: scene.pose_tracks(motion.times_s, poses)},
                caption=["marker on the foot"],
                view_points=[origins],
            )

    plain = record_motion(leg.model, visual_model, qs, times)
    marked = record_motion(leg.model, visual_model, qs, times, extras=[FootMarker()])
    assert marked.caption == "marker on the foot"
    # The marker's command comes after the bodies' and before the animation, which gains its track.
    assert marked.scene_commands[:-2] == plain.scene_commands[:-1]
    assert marked.scene_commands[-2]["path"] == "/meshcat/extras/marker"
    animation = marked.scene_commands[-1]
    assert (
        animation["type"] == "set_animation" and plain.scene_commands[-1]["type"] == "set_animation"
    )
    # The track follows the foot: its positions are those of the foot frame at each instant.
    (clip,) = [a["clip"] for a in animation["animations"] if a["path"] == "/meshcat/extras/marker"]
    (position,) = [track for track in clip["tracks"] if track["name"] == ".position"]
    data = leg.model.createData()
    foot = []
    for q in qs:
        pin.framesForwardKinematics(leg.model, data, q)
        foot.append(data.oMf[leg.model.getFrameId("foot")].translation.copy())
    assert_close(
        np.reshape(position["values"], (-1, 3)), np.array(foot), atol=1e-12, what="marker track"
    )
    assert_close(
        marked.scene_commands[-2]["matrix"][12:15], foot[0], atol=1e-12, what="marker initial pose"
    )


def _listening_addresses(pid: int) -> list[str]:
    """Local addresses of the TCP sockets ``pid`` listens on (IPv4 dotted, IPv6 hex)."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = os.readlink(fd)
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    out = []
    for table in ("tcp", "tcp6"):
        for line in Path(f"/proc/{pid}/net/{table}").read_text().splitlines()[1:]:
            fields = line.split()
            if fields[3] == "0A" and fields[9] in inodes:  # 0A = LISTEN
                address = fields[1].split(":")[0]
                if table == "tcp":
                    out.append(".".join(str(int(address[i : i + 2], 16)) for i in (6, 4, 2, 0)))
                else:
                    out.append(address)
    return out


@pytest.mark.slow
@pytest.mark.browser
def test_live_server_binds_loopback_serves_the_scene_and_stops_on_error(recording, browser_context):
    with pytest.raises(RuntimeError, match="failure inside the live session"):
        with LiveServer() as server:
            pid = server.pid
            addresses = _listening_addresses(pid)
            assert len(addresses) >= 2 and set(addresses) == {"127.0.0.1"}, (
                addresses
            )  # zmq + web server
            server.show(recording)
            with urllib.request.urlopen(server.web_url, timeout=10) as response:
                assert response.status == 200 and b"MeshCat" in response.read()
            page, log = _open(browser_context, server.web_url, ("http://127.0.0.1:",))
            page.wait_for_function(
                "window.viewer && viewer.animator.actions.length >= 17", timeout=30000
            )
            state = page.evaluate(ANIMATION_STATE)
            page.close()
            assert {recording.bodies[name].path for name in recording.moving_bodies} <= {
                s["path"] for s in state
            }
            assert all(s["tracks"][".position"] == recording.frame_count for s in state)
            assert log["blocked"] == [] and log["errors"] == []
            raise RuntimeError("failure inside the live session")
    assert wait_gone(pid, 1.0), f"meshcat server {pid} still running"
