"""The terrain (leg_pin.sim.terrain): its specs parsed and refused as documented, its queries
against independent expectations, and MuJoCo's geometry against the queries (ray casting)."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
from helpers import one_line

from leg_pin.errors import LegPinValueError
from leg_pin.sim.terrain import (
    COPIED_SETTINGS,
    MAX_START_M,
    MIN_START_M,
    SEED_END,
    TILES_END_M,
    TILES_HALF_WIDTH_M,
    TILES_START_M,
    Terrain,
    parse_terrain,
)

REPO = Path(__file__).parents[2]
SCENE = REPO / "mjcf" / "scene_quadruped.xml"
HEADINGS = (0.0, math.pi / 2)
#: One spec of every kind and sign, the ramps and the kerbs at a start of their own.
SPECS = (
    "flat",
    "ramp:10",
    "ramp:-15@2.5",
    "cross:8",
    "cross:-5",
    "step:0.1",
    "step:-0.1@3",
    "tiles:0.05:3",
)
FEET = ("lf", "rf", "lh", "rh")


def world(x: np.ndarray, y: np.ndarray, heading: float) -> tuple[np.ndarray, np.ndarray]:
    """Walking-frame points in the world of that heading."""
    c, s = math.cos(heading), math.sin(heading)
    return c * x - s * y, s * x + c * y


# ------------------------------------------------------------------------------ parsing
@pytest.mark.parametrize(
    ("text", "fields", "canonical"),
    [
        ("flat", {}, "flat"),
        ("  flat ", {}, "flat"),
        ("ramp:10", {"kind": "ramp", "slope_deg": 10.0}, "ramp:10@1"),
        ("ramp:-5.5@2.25", {"kind": "ramp", "slope_deg": -5.5, "start_m": 2.25}, "ramp:-5.5@2.25"),
        ("ramp: 20 @ 50", {"kind": "ramp", "slope_deg": 20.0, "start_m": 50.0}, "ramp:20@50"),
        ("ramp:-20@0.6", {"kind": "ramp", "slope_deg": -20.0, "start_m": 0.6}, "ramp:-20@0.6"),
        ("ramp:-0", {"kind": "ramp"}, "ramp:0@1"),
        ("cross:8", {"kind": "cross", "slope_deg": 8.0}, "cross:8"),
        ("cross:-12", {"kind": "cross", "slope_deg": -12.0}, "cross:-12"),
        ("step:0.1", {"kind": "step", "rise_m": 0.1}, "step:0.1@1"),
        ("step:-0.15@3", {"kind": "step", "rise_m": -0.15, "start_m": 3.0}, "step:-0.15@3"),
        ("step:1e-2@2", {"kind": "step", "rise_m": 0.01, "start_m": 2.0}, "step:0.01@2"),
        ("tiles:0.05", {"kind": "tiles", "rise_m": 0.05}, "tiles:0.05:0"),
        ("tiles:0.08:7", {"kind": "tiles", "rise_m": 0.08, "seed": 7}, "tiles:0.08:7"),
        (
            "tiles:.01:2147483647",
            {"kind": "tiles", "rise_m": 0.01, "seed": SEED_END - 1},
            "tiles:0.01:2147483647",
        ),
    ],
)
def test_every_form_parses_to_its_fields_and_back(text, fields, canonical):
    terrain = parse_terrain(text)
    assert terrain == Terrain(**fields) == Terrain.parse(text)
    assert str(terrain) == canonical
    assert parse_terrain(str(terrain)) == terrain


def test_the_defaults():
    assert Terrain() == parse_terrain("flat")
    assert parse_terrain("ramp:10") == parse_terrain("ramp:10@1")
    assert parse_terrain("step:0.1").start_m == 1.0
    assert parse_terrain("tiles:0.05") == parse_terrain("tiles:0.05:0")
    assert isinstance(Terrain(kind="ramp", slope_deg=5).slope_deg, float)


@pytest.mark.parametrize(
    ("text", "names"),
    [
        ("hill:3", ["'hill'", "flat, ramp:DEG[@X], cross:DEG, step:H[@X], tiles:H[:SEED]"]),
        ("", ["''", "unknown kind"]),
        ("RAMP:5", ["'RAMP'", "unknown kind"]),
        ("ramp:25", ["slope 25 deg", "limit of 20 deg"]),
        ("ramp:-20.5", ["slope -20.5 deg", "limit of -20 deg"]),
        ("cross:12.5", ["cross slope 12.5 deg", "limit of 12 deg"]),
        ("cross:-13", ["cross slope -13 deg", "limit of -12 deg"]),
        ("step:0.16", ["kerb height 0.16 m", "limit of 0.15 m"]),
        ("step:-0.2@2", ["kerb height -0.2 m", "limit of -0.15 m"]),
        ("tiles:0", ["tile height 0 m", "0 < H <= 0.08 m"]),
        ("tiles:-0.01", ["tile height -0.01 m", "0 < H <= 0.08 m"]),
        ("tiles:0.09:1", ["tile height 0.09 m", "0 < H <= 0.08 m"]),
        ("ramp:5@0.5", ["start X = 0.5 m", "[0.6, 50] m"]),
        ("ramp:5@51", ["start X = 51 m", "[0.6, 50] m"]),
        ("step:0.1@-1", ["start X = -1 m", "[0.6, 50] m"]),
        ("tiles:0.05:-1", ["seed '-1'", "[0, 2**31)"]),
        ("tiles:0.05:1.5", ["seed '1.5'", "[0, 2**31)"]),
        ("tiles:0.05:2147483648", ["seed '2147483648'", "[0, 2**31)"]),
        ("ramp:nan", ["slope DEG nan", "not finite"]),
        ("ramp:inf", ["slope DEG inf", "not finite"]),
        ("ramp:1e999", ["slope DEG 1e999", "not finite"]),
        ("step:0.1@nan", ["start X nan", "not finite"]),
        ("ramp:abc", ["slope DEG 'abc'", "not a number"]),
        ("step:0.1@", ["start X ''", "not a number"]),
        ("ramp", ["'ramp'", "ramp:DEG[@X]"]),
        ("ramp:5@1@2", ["'ramp:5@1@2'", "ramp:DEG[@X]"]),
        ("flat:3", ["'flat:3'", "not of the form flat"]),
        ("cross:5@2", ["'cross:5@2'", "cross:DEG"]),
        ("step:0.1:2", ["'step:0.1:2'", "step:H[@X]"]),
        ("tiles:0.05:1:2", ["'tiles:0.05:1:2'", "tiles:H[:SEED]"]),
    ],
)
def test_every_refusal_is_one_line_naming_the_value_and_the_limit(text, names):
    with pytest.raises(LegPinValueError) as info:
        parse_terrain(text)
    message = one_line(info.value)
    assert message.startswith(f"terrain {text!r}: "), message
    for name in names:
        assert name in message, (name, message)


def test_the_issues_examples_read_exactly():
    with pytest.raises(LegPinValueError) as info:
        parse_terrain("ramp:25")
    assert str(info.value) == "terrain 'ramp:25': slope 25 deg beyond the limit of 20 deg"
    with pytest.raises(LegPinValueError) as info:
        parse_terrain("hill:3")
    assert str(info.value) == (
        "terrain 'hill:3': unknown kind 'hill' "
        "(flat, ramp:DEG[@X], cross:DEG, step:H[@X], tiles:H[:SEED])"
    )


@pytest.mark.parametrize(
    "text",
    ["ramp:20", "ramp:-20", "cross:12", "cross:-12", "step:0.15", "step:-0.15", "tiles:0.08"],
)
def test_the_limits_themselves_are_accepted(text):
    assert str(parse_terrain(text)).split("@")[0].split(":")[:2] == text.split(":")[:2]
    for start in (MIN_START_M, MAX_START_M):
        if text.startswith(("ramp", "step")):
            assert parse_terrain(f"{text}@{start}").start_m == start


@pytest.mark.parametrize(
    ("fields", "names"),
    [
        ({"kind": "hill"}, ["unknown kind 'hill'"]),
        ({"kind": "ramp", "slope_deg": 30.0}, ["terrain 'ramp:30@1'", "limit of 20 deg"]),
        ({"kind": "ramp", "slope_deg": math.nan}, ["slope_deg = nan", "not a finite number"]),
        ({"kind": "step", "rise_m": "0.1"}, ["rise_m = '0.1'", "not a finite number"]),
        ({"kind": "flat", "slope_deg": 3.0}, ["slope_deg does not apply to flat"]),
        ({"kind": "cross", "slope_deg": 3.0, "start_m": 2.0}, ["start_m does not apply to cross"]),
        ({"kind": "ramp", "slope_deg": 3.0, "seed": 2}, ["seed does not apply to ramp"]),
        ({"kind": "tiles", "rise_m": 0.05, "seed": True}, ["seed True", "[0, 2**31)"]),
        ({"kind": "tiles", "rise_m": 0.05, "seed": SEED_END}, ["seed 2147483648"]),
    ],
)
def test_a_terrain_built_from_fields_is_checked_alike(fields, names):
    with pytest.raises(LegPinValueError) as info:
        Terrain(**fields)
    message = one_line(info.value)
    for name in names:
        assert name in message, (name, message)


# ------------------------------------------------------------------------------ queries
@pytest.mark.parametrize("heading", HEADINGS)
@pytest.mark.parametrize(("deg", "start"), [(10.0, 1.0), (-15.0, 2.5), (20.0, 50.0)])
def test_a_ramp_rises_d_tan_deg_after_its_start(deg, start, heading):
    terrain = Terrain(kind="ramp", slope_deg=deg, start_m=start)
    d = np.array([-3.0, -0.5, 0.0, 1e-3, 0.7, 12.0])
    y = np.array([-4.0, 0.0, 2.0, -1.0, 3.0, 0.5])
    expected = np.where(d > 0.0, d * math.tan(math.radians(deg)), 0.0)
    np.testing.assert_allclose(
        terrain.height_m(*world(start + d, y, heading), heading), expected, rtol=0, atol=1e-12
    )
    up = np.array([-math.sin(math.radians(deg)), 0.0, math.cos(math.radians(deg))])
    expected_normal = np.where((d > 0.0)[:, None], up, [0.0, 0.0, 1.0])
    yaw = np.array(
        [
            [math.cos(heading), -math.sin(heading), 0],
            [math.sin(heading), math.cos(heading), 0],
            [0, 0, 1],
        ]
    )
    np.testing.assert_allclose(
        terrain.normal(*world(start + d, y, heading), heading),
        expected_normal @ yaw.T,
        rtol=0,
        atol=1e-12,
    )


@pytest.mark.parametrize("heading", HEADINGS)
def test_a_cross_slope_raises_the_left_side(heading):
    terrain = parse_terrain("cross:8")
    x, y = np.array([0.0, 5.0, -3.0, 20.0]), np.array([1.0, -2.0, 0.0, 4.0])
    h = terrain.height_m(*world(x, y, heading), heading)
    np.testing.assert_allclose(h, y * math.tan(math.radians(8.0)), rtol=0, atol=1e-12)
    assert h[0] > 0.0 > h[1]  # left (+y) up
    left = np.array(world(np.array(0.0), np.array(1.0), heading))  # the walking frame's +y
    n = terrain.normal(0.0, 0.0, heading)
    assert n[:2] @ left < 0.0  # the normal leans away from the higher side
    assert math.isclose(n[2], math.cos(math.radians(8.0)), abs_tol=1e-15)


@pytest.mark.parametrize("text", ["ramp:12@2", "ramp:-7@1", "cross:11", "cross:-4"])
@pytest.mark.parametrize("heading", HEADINGS)
def test_the_normal_is_the_heights_gradient(text, heading):
    terrain = parse_terrain(text)
    rng = np.random.default_rng(5)
    x, y = rng.uniform(-5.0, 30.0, 50), rng.uniform(-5.0, 5.0, 50)
    x = x[np.abs(x - world(np.array(terrain.start_m), np.array(0.0), heading)[0]) > 0.01]
    h, e = 1e-5, lambda a: terrain.height_m(*a, heading)
    gx = (e((x + h, y)) - e((x - h, y))) / (2 * h)
    gy = (e((x, y + h)) - e((x, y - h))) / (2 * h)
    expected = np.stack((-gx, -gy, np.ones_like(gx)), axis=-1)
    expected /= np.linalg.norm(expected, axis=-1, keepdims=True)
    np.testing.assert_allclose(terrain.normal(x, y, heading), expected, rtol=0, atol=1e-9)


def test_a_kerb_and_a_step_down_with_the_upper_level_on_the_edge():
    up, down = parse_terrain("step:0.1@2"), parse_terrain("step:-0.12@3")
    x = np.array([0.0, 1.999, 2.0, 2.001, 3.0, 3.001, 40.0])
    np.testing.assert_array_equal(up.height_m(x, 0.0), [0, 0, 0.1, 0.1, 0.1, 0.1, 0.1])
    np.testing.assert_array_equal(down.height_m(x, 0.0), [0, 0, 0, 0, 0, -0.12, -0.12])
    np.testing.assert_array_equal(down.height_m(0.0, 3.001, math.pi / 2), -0.12)
    np.testing.assert_array_equal(up.normal(x, 1.0), np.tile([0.0, 0.0, 1.0], (7, 1)))


def test_the_tiles_are_the_seeded_uniform_heights():
    terrain = parse_terrain("tiles:0.05:11")
    heights = np.random.default_rng(11).uniform(0.0, 0.05, size=(156, 16))
    i, j = np.meshgrid(np.arange(156), np.arange(16), indexing="ij")
    cx, cy = TILES_START_M + 0.25 * (i + 0.5), -TILES_HALF_WIDTH_M + 0.25 * (j + 0.5)
    np.testing.assert_array_equal(terrain.height_m(cx, cy), heights)
    np.testing.assert_array_equal(
        terrain.height_m(-cy, cx, math.pi / 2), heights
    )  # along +Y, left -X
    assert heights.min() >= 0.0 and heights.max() < 0.05
    outside = terrain.height_m(
        np.array([0.0, 0.999, 40.001, 20.0, 20.0]), np.array([0.0, 0.0, 0.0, 2.001, -2.001])
    )
    np.testing.assert_array_equal(outside, 0.0)  # flat ground around the tiles
    # on a shared edge the higher tile, at a corner the highest of four
    edge = terrain.height_m(TILES_START_M + 0.25 * 3, cy[0, 5])
    assert edge == max(heights[2, 5], heights[3, 5])
    corner = terrain.height_m(TILES_START_M + 0.25 * 3, -TILES_HALF_WIDTH_M + 0.25 * 5)
    assert corner == heights[2:4, 4:6].max()
    assert terrain.height_m(TILES_START_M, cy[0, 5]) == heights[0, 5]  # the first row's edge
    assert terrain.height_m(TILES_END_M, cy[0, 5]) == heights[-1, 5]
    assert parse_terrain("tiles:0.05:12").height_m(cx, cy).tolist() != heights.tolist()


@pytest.mark.parametrize("text", SPECS)
@pytest.mark.parametrize("heading", HEADINGS)
def test_the_slope_rotation_is_the_ground_frame(text, heading):
    terrain = parse_terrain(text)
    x, y = world(np.array([2.0, 7.0, -1.0]), np.array([0.5, -1.0, 3.0]), heading)
    rotations = terrain.slope_rotation(x, y, heading)
    assert rotations.shape == (3, 3, 3)
    one = terrain.slope_rotation(float(x[1]), float(y[1]), heading)
    assert one.shape == (3, 3)
    np.testing.assert_allclose(one, rotations[1], rtol=0, atol=1e-15)
    for r, n in zip(rotations, terrain.normal(x, y, heading), strict=True):
        np.testing.assert_allclose(r.T @ r, np.eye(3), rtol=0, atol=1e-14)
        assert math.isclose(np.linalg.det(r), 1.0, abs_tol=1e-14)
        np.testing.assert_allclose(r[:, 2], n, rtol=0, atol=1e-15)
        forward = np.array([math.cos(heading), math.sin(heading), 0.0])
        assert abs(r[:, 0] @ np.cross([0.0, 0.0, 1.0], forward)) < 1e-15  # in the walking plane
        assert r[:, 0] @ forward > 0.0
    yaw = heading + np.array([1.0, -2.5, 3.0])  # one yaw per point: the x axis keeps it
    turned = terrain.slope_rotation(x, y, heading, yaw_rad=yaw)
    np.testing.assert_allclose(
        np.arctan2(turned[:, 1, 0], turned[:, 0, 0]), np.angle(np.exp(1j * yaw)), rtol=0, atol=1e-14
    )
    np.testing.assert_allclose(turned[..., 2], terrain.normal(x, y, heading), rtol=0, atol=1e-15)
    np.testing.assert_allclose(
        turned.transpose(0, 2, 1) @ turned, np.broadcast_to(np.eye(3), (3, 3, 3)), atol=1e-14
    )


# ------------------------------------------------------------------------------ MuJoCo geometry
def _scene(terrain: Terrain, heading: float, scene: Path = SCENE):
    spec = mujoco.MjSpec.from_file(str(scene))
    terrain.add_to_spec(spec, heading)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return spec, model, data


def _grid(heading: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """World points over the covered walk (x in [-5, 45] m, |y| <= 10 m, its corners included),
    away from the robot standing at the origin."""
    rng = np.random.default_rng(seed)
    x = np.concatenate([rng.uniform(-6.0, 45.0, 250), [-5.0, -5.0, 40.0, 40.0, 45.0, 45.0]])
    y = np.concatenate([rng.uniform(-6.0, 6.0, 250), [-5.0, 5.0, -5.0, 5.0, -10.0, 10.0]])
    x, y = world(x, y, heading)
    away = (np.abs(x) > 1.2) | (np.abs(y) > 1.2)
    return x[away], y[away]


def _rays(model, data, x: np.ndarray, y: np.ndarray, top: float = 100.0):
    """MuJoCo's surface under each point, cast from ``top`` down: heights, normals, geom ids."""
    geom, normal = np.zeros(1, dtype=np.int32), np.zeros(3)
    heights, normals, geoms = np.empty(len(x)), np.empty((len(x), 3)), np.empty(len(x), int)
    for k, (px, py) in enumerate(zip(x, y, strict=True)):
        distance = mujoco.mj_ray(
            model,
            data,
            np.array([px, py, top]),
            np.array([0.0, 0.0, -1.0]),
            None,
            1,
            -1,
            geom,
            normal,
        )
        assert distance >= 0.0, f"no ground under ({px}, {py})"
        heights[k], normals[k], geoms[k] = top - distance, normal, geom[0]
    return heights, normals, geoms


@pytest.mark.parametrize("text", SPECS)
@pytest.mark.parametrize("heading", HEADINGS)
def test_mujocos_ground_is_the_queried_surface(text, heading):
    terrain = parse_terrain(text)
    _, model, data = _scene(terrain, heading)
    x, y = _grid(heading, seed=len(text))
    heights, normals, geoms = _rays(model, data, x, y)
    np.testing.assert_allclose(heights, terrain.height_m(x, y, heading), rtol=0, atol=1e-9)
    np.testing.assert_allclose(normals, terrain.normal(x, y, heading), rtol=0, atol=1e-9)
    names = {model.geom(int(g)).name for g in geoms}
    assert all(n == "ground" or n.startswith("terrain_") for n in names), names
    if text != "flat":
        assert any(n.startswith("terrain_") for n in names), names


@pytest.mark.parametrize("heading", HEADINGS)
def test_every_tile_is_where_the_query_says(heading):
    terrain = parse_terrain("tiles:0.08:5")
    _, model, data = _scene(terrain, heading)
    i, j = np.meshgrid(np.arange(156), np.arange(16), indexing="ij")
    rng = np.random.default_rng(0)  # a point inside each tile, off its centre
    u = TILES_START_M + 0.25 * (i + rng.uniform(0.05, 0.95, i.shape))
    v = -TILES_HALF_WIDTH_M + 0.25 * (j + rng.uniform(0.05, 0.95, j.shape))
    x, y = world(u.ravel(), v.ravel(), heading)
    heights, normals, geoms = _rays(model, data, x, y, top=1.0)
    np.testing.assert_allclose(heights, terrain.height_m(x, y, heading), rtol=0, atol=1e-9)
    np.testing.assert_allclose(normals, np.tile([0.0, 0.0, 1.0], (len(x), 1)), rtol=0, atol=1e-9)
    expected = [f"terrain_tile_{a}_{b}" for a, b in zip(i.ravel(), j.ravel(), strict=True)]
    assert [model.geom(int(g)).name for g in geoms] == expected


@pytest.mark.parametrize("text", SPECS[1:])
def test_the_terrain_geoms_copy_the_grounds_contact_settings(text):
    spec, model, _ = _scene(parse_terrain(text), 0.3)
    ground = spec.geom("ground")
    added = [g for g in spec.geoms if g.name.startswith("terrain_")]
    assert added
    for geom in added:
        for name in COPIED_SETTINGS:
            if hasattr(ground, name):
                np.testing.assert_array_equal(getattr(geom, name), getattr(ground, name), name)
        g = model.geom(geom.name)
        assert (g.contype[0], g.conaffinity[0], g.condim[0]) == (0, 1, 3)
        np.testing.assert_array_equal(g.solref, [0.004, 1.0])


@pytest.mark.parametrize("text", ["flat", "ramp:0", "cross:0", "step:0"])
def test_a_flat_terrain_leaves_the_spec_unchanged(text):
    spec = mujoco.MjSpec.from_file(str(SCENE))
    before = spec.to_xml()
    parse_terrain(text).add_to_spec(spec, 1.0)
    assert spec.to_xml() == before


def test_the_fast_scene_takes_a_terrain_too():
    terrain = parse_terrain("step:-0.1@2")
    _, model, data = _scene(terrain, 0.0, REPO / "mjcf" / "scene_quadruped_fast.xml")
    x, y = _grid(0.0, seed=1)
    heights, _, _ = _rays(model, data, x, y)
    np.testing.assert_allclose(heights, terrain.height_m(x, y), rtol=0, atol=1e-9)


def test_add_to_spec_refuses_a_second_terrain_and_a_scene_without_ground():
    spec = mujoco.MjSpec.from_file(str(SCENE))
    parse_terrain("ramp:5").add_to_spec(spec)
    with pytest.raises(LegPinValueError) as info:
        parse_terrain("ramp:5").add_to_spec(spec)
    assert "already has terrain geoms ('terrain_ramp'" in one_line(info.value)
    spec = mujoco.MjSpec.from_file(str(SCENE))
    spec.delete(spec.geom("ground"))
    with pytest.raises(LegPinValueError) as info:
        parse_terrain("step:0.1").add_to_spec(spec)
    assert "no geom named 'ground'" in one_line(info.value)


# ------------------------------------------------------------------------------ the start pose
@pytest.mark.parametrize("text", SPECS)
@pytest.mark.parametrize("heading", HEADINGS)
def test_the_tilted_start_pose_stands_the_feet_on_the_ground(text, heading):
    terrain = parse_terrain(text)
    rotation = terrain.initial_tilt_rotation(heading)
    if not text.startswith("cross"):
        np.testing.assert_array_equal(rotation, np.eye(3))
    spec, model, data = _scene(terrain, heading)
    free = model.joint("trunk_free").qposadr[0]
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, rotation.ravel())
    position, orientation = data.qpos[free : free + 3].copy(), data.qpos[free + 3 : free + 7].copy()
    data.qpos[free : free + 3] = rotation @ position
    mujoco.mju_mulQuat(data.qpos[free + 3 : free + 7], quat, orientation)
    mujoco.mj_forward(model, data)
    radius = model.geom("lf_foot_contact").size[0]
    for foot in FEET:
        centre = data.geom(f"{foot}_foot_contact").xpos
        ground = np.array([centre[0], centre[1], terrain.height_m(centre[0], centre[1], heading)])
        n = terrain.normal(centre[0], centre[1], heading)
        # the sphere touches the surface: its centre one radius above it along the normal
        assert abs((centre - ground) @ n - radius) < 1e-12, (foot, (centre - ground) @ n)


@pytest.mark.parametrize("spec", ["step:0.1@2", "step:-0.05", "tiles:0.05:3"])
@pytest.mark.parametrize("heading", [0.0, math.pi / 2])
def test_edge_distance_is_the_distance_to_the_nearest_jump_of_height(spec, heading):
    """Against a brute force: the nearest of dense points where the height jumps (walking frame)."""
    terrain = parse_terrain(spec)
    rng = np.random.default_rng(7)
    u, v = rng.uniform(-1.0, 6.0, 300), rng.uniform(-3.0, 3.0, 300)
    c, s = math.cos(heading), math.sin(heading)
    x, y = c * u - s * v, s * u + c * v  # walking frame -> world
    grid = np.arange(-3.0, 7.0, 1e-3)
    if terrain.kind == "step":
        edges = np.stack([np.full_like(grid, terrain.start_m), grid], axis=-1)
    else:
        sides_y = np.arange(0, 17) * 0.25 - 2.0  # lines along x, over x in [1, 6] m
        sides_x = 1.0 + 0.25 * np.arange(21)  # lines across, over |y| <= 2 m
        along, across = grid[(grid >= 1.0) & (grid <= 6.0)], np.linspace(-2.0, 2.0, 4001)
        edges = np.concatenate(
            [
                np.stack(np.meshgrid(along, sides_y), axis=-1).reshape(-1, 2),
                np.stack(np.meshgrid(sides_x, across), axis=-1).reshape(-1, 2),
            ]
        )
    brute = np.min(np.hypot(u[:, None] - edges[None, :, 0], v[:, None] - edges[None, :, 1]), axis=1)
    if terrain.kind == "tiles":  # the brute force's lines stop at x = 6 m: points near it are out
        keep = u < 5.5
        u, brute, x, y = u[keep], brute[keep], x[keep], y[keep]
    assert np.allclose(terrain.edge_distance_m(x, y, heading), brute, atol=3e-3)
    assert np.all(np.isinf(parse_terrain("ramp:10").edge_distance_m(x, y, heading)))
