"""The walk's experiment API (leg_pin.sim.experiment): each model change checked on the compiled
MuJoCo quadruped against a hand computation, the wrench's torque against MuJoCo's own
mj_applyFT at the point, and every refusal one line naming the value and its limit."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from helpers import one_line

from leg_pin.errors import LegPinValueError
from leg_pin.loaders.mujoco import mujoco_from_parameters
from leg_pin.sim.experiment import (
    MAX_FRICTION,
    MAX_OFFSET_M,
    MAX_PAYLOAD_KG,
    PAYLOAD_BODY,
    PAYLOAD_RADIUS_M,
    ModelChange,
    Wrench,
    WrenchSchedule,
    parse_wrench,
)
from leg_pin.sim.terrain import parse_terrain

LEGS = ("lf", "rf", "lh", "rh")
#: A turned trunk (roll, pitch, yaw about 20 deg each): frame-dependent mistakes show.
TURN = np.array([0.9, 0.2, -0.25, 0.3]) / np.linalg.norm([0.9, 0.2, -0.25, 0.3])


def build(change: ModelChange | None = None, terrain: str | None = None):
    """The fast force-actuated quadruped with ``change`` (after ``terrain``, as the walk does)."""

    def edit(spec):
        if terrain is not None:
            parse_terrain(terrain).add_to_spec(spec)
        if change is not None:
            change.apply(spec)

    hook = None if change is None and terrain is None else edit
    return mujoco_from_parameters(
        None, None, "quadruped", actuation="force", model="fast", spec_hook=hook
    )


@pytest.fixture(scope="module")
def base():
    robot = build()
    mujoco.mj_forward(robot.model, robot.data)
    return robot


def trunk_id(model) -> int:
    return model.body("trunk").id


# ------------------------------------------------------------------------------ model changes
def test_a_neutral_change_is_no_hook():
    assert ModelChange().as_hook() is None
    assert ModelChange(payload_position_m=(0.1, 0.0, 0.0)).as_hook() is None  # no mass: nothing
    assert ModelChange().describe() == "as generated"
    change = ModelChange(payload_kg=50, payload_position_m=(0, 0, 0.1), friction=0.3)
    assert change.as_hook() == change.apply
    assert change.describe() == "payload 50 kg at (0, 0, 0.1) m, friction 0.3"


def test_a_payload_adds_its_mass_and_moves_the_whole_robots_centre_of_mass(base):
    mass, where = 50.0, np.array([0.2, -0.1, 0.15])
    robot = build(ModelChange(payload_kg=mass, payload_position_m=tuple(where)))
    m, d = robot.model, robot.data
    total0 = mujoco.mj_getTotalmass(base.model)
    assert mujoco.mj_getTotalmass(m) == pytest.approx(total0 + mass, rel=0, abs=1e-12)
    payload = m.body(PAYLOAD_BODY)
    assert payload.parentid[0] == trunk_id(m) and payload.jntnum[0] == 0  # welded to the trunk
    assert m.nv == base.model.nv and m.nq == base.model.nq
    np.testing.assert_allclose(payload.inertia, 0.4 * mass * PAYLOAD_RADIUS_M**2, rtol=1e-12)
    geom = m.geom(PAYLOAD_BODY)
    assert geom.contype[0] == 0 and geom.conaffinity[0] == 0  # touches nothing
    for qpos_turn in (None, TURN):
        b = mujoco.MjData(base.model)
        if qpos_turn is not None:
            d.qpos[3:7] = b.qpos[3:7] = qpos_turn
        mujoco.mj_forward(base.model, b)
        mujoco.mj_forward(m, d)
        t = trunk_id(m)
        rotation = d.xmat[t].reshape(3, 3)
        expected = (total0 * b.subtree_com[t] + mass * (d.xpos[t] + rotation @ where)) / (
            total0 + mass
        )
        np.testing.assert_allclose(d.subtree_com[t], expected, rtol=0, atol=1e-12)
        np.testing.assert_allclose(d.xipos[t], b.xipos[t], rtol=0, atol=1e-15)  # trunk's own


def test_a_com_offset_moves_the_trunks_centre_of_mass_and_keeps_its_inertia(base):
    offset = np.array([0.03, -0.02, 0.01])
    robot = build(ModelChange(com_offset_m=tuple(offset)))
    m, d = robot.model, robot.data
    t = trunk_id(m)
    np.testing.assert_allclose(m.body_ipos[t], base.model.body_ipos[t] + offset, atol=1e-15)
    np.testing.assert_array_equal(m.body_inertia[t], base.model.body_inertia[t])
    np.testing.assert_array_equal(m.body_iquat[t], base.model.body_iquat[t])
    assert mujoco.mj_getTotalmass(m) == mujoco.mj_getTotalmass(base.model)
    d.qpos[3:7] = TURN
    b = mujoco.MjData(base.model)
    b.qpos[3:7] = TURN
    mujoco.mj_forward(m, d)
    mujoco.mj_forward(base.model, b)
    rotation = d.xmat[t].reshape(3, 3)
    np.testing.assert_allclose(d.xipos[t] - d.xpos[t], rotation @ offset, atol=1e-15)
    total, trunk_mass = mujoco.mj_getTotalmass(m), m.body_mass[t]
    expected = b.subtree_com[t] + trunk_mass * rotation @ offset / total
    np.testing.assert_allclose(d.subtree_com[t], expected, rtol=0, atol=1e-12)


def ground_contacts(robot, drop_m: float) -> list:
    """The contacts of the robot moved 0.6 m forward (its front feet over the kerb at 1 m) and
    lowered by ``drop_m`` [m]: (geom names, friction, solref, solimp, dim)."""
    m, d = robot.model, mujoco.MjData(robot.model)
    d.qpos[0] += 0.6
    d.qpos[2] -= drop_m
    mujoco.mj_forward(m, d)
    return [
        (
            tuple(sorted((m.geom(c.geom[0]).name, m.geom(c.geom[1]).name))),
            c.friction.copy(),
            c.solref.copy(),
            c.solimp.copy(),
            int(c.dim),
        )
        for c in d.contact[: d.ncon]
    ]


@pytest.mark.parametrize("friction", [0.3, 2.5])
def test_friction_is_every_ground_contacts_and_nothing_else_changes(friction):
    terrain = "step:0.05@1"
    base = build(terrain=terrain)
    robot = build(ModelChange(friction=friction), terrain=terrain)
    m = robot.model
    grounds = [g for g in range(m.ngeom) if m.geom(g).name in ("ground", "terrain_kerb")]
    assert len(grounds) == 2
    np.testing.assert_array_equal(m.geom_friction[grounds, 0], friction)
    np.testing.assert_array_equal(
        m.geom_friction[grounds, 1:], base.model.geom_friction[grounds, 1:]
    )
    for drop, touching in (
        (0.002, {f"{leg}_foot_contact" for leg in LEGS}),
        (0.72, {"trunk_contact"}),
    ):
        changed, original = ground_contacts(robot, drop), ground_contacts(base, drop)
        assert {name for c in changed for name in c[0]} >= touching | {"ground", "terrain_kerb"}
        assert len(changed) == len(original) > 0
        for (names, mu, solref, solimp, dim), (names0, mu0, solref0, solimp0, dim0) in zip(
            changed, original, strict=True
        ):
            assert names == names0 and dim == dim0 == 3
            np.testing.assert_array_equal(mu[:2], friction)  # elliptic cone: both tangent axes
            np.testing.assert_array_equal(mu[2:], mu0[2:])
            np.testing.assert_array_equal(solref, solref0)
            np.testing.assert_array_equal(solimp, solimp0)


def test_the_hook_runs_last_and_sees_the_other_edits():
    seen = {}

    def hook(spec):
        seen["payload"] = spec.body(PAYLOAD_BODY) is not None
        seen["ipos"] = list(spec.body("trunk").ipos)
        seen["friction"] = spec.geom("ground").friction[0]
        spec.geom("ground").friction = [0.7, 0.005, 0.0001]  # the hook's word is the last

    change = ModelChange(payload_kg=10, com_offset_m=(0.01, 0, 0), friction=0.3, hook=hook)
    robot = build(change)
    assert seen == {"payload": True, "ipos": [0.01, 0.0, 0.0], "friction": 0.3}
    assert robot.model.geom("ground").friction[0] == 0.7
    assert "hook" in change.describe()


@pytest.mark.parametrize(
    ("fields", "words"),
    [
        ({"payload_kg": -1.0}, ["payload_kg = -1 kg", f"[0, {MAX_PAYLOAD_KG:g}] kg"]),
        ({"payload_kg": 501.0}, ["payload_kg = 501 kg", "500"]),
        ({"payload_kg": math.nan}, ["payload_kg = nan", "finite"]),
        ({"payload_kg": True}, ["payload_kg = True", "finite number"]),
        ({"payload_kg": "5"}, ["payload_kg = '5'", "finite number"]),
        ({"payload_kg": 10**400}, ["payload_kg = 1000", "finite number"]),
        (
            {"payload_position_m": (0, 0, 0.6)},
            ["payload_position_m", "0.6 m", f"{MAX_OFFSET_M:g} m"],
        ),
        ({"payload_position_m": (0, 0)}, ["payload_position_m = (0, 0)", "3 finite numbers"]),
        ({"payload_position_m": "abc"}, ["payload_position_m = 'abc'", "3 finite numbers"]),
        ({"com_offset_m": (0.51, 0, 0)}, ["com_offset_m", "0.51 m", "0.5 m"]),
        ({"com_offset_m": (math.inf, 0, 0)}, ["com_offset_m", "3 finite numbers"]),
        ({"friction": 0.0}, ["friction = 0", f"(0, {MAX_FRICTION:g}]"]),
        ({"friction": -0.2}, ["friction = -0.2", "(0, 5]"]),
        ({"friction": 5.1}, ["friction = 5.1", "(0, 5]"]),
        ({"friction": math.inf}, ["friction = inf", "finite"]),
        ({"hook": 3}, ["hook = 3", "callable"]),
    ],
)
def test_a_model_change_out_of_range_is_refused_in_one_line(fields, words):
    with pytest.raises(LegPinValueError) as caught:
        ModelChange(**fields)
    text = one_line(caught.value)
    for word in words:
        assert word in text, text


def test_a_model_change_refuses_a_spec_it_cannot_edit():
    bare = mujoco.MjSpec.from_string("<mujoco><worldbody><body name='box'/></worldbody></mujoco>")
    for change, word in (
        (ModelChange(payload_kg=1.0), "no body named 'trunk'"),
        (ModelChange(friction=0.5), "no geom named 'ground'"),
    ):
        with pytest.raises(LegPinValueError, match=word) as caught:
            change.apply(bare)
        one_line(caught.value)
    twice = ModelChange(payload_kg=5.0)
    with pytest.raises(LegPinValueError, match="apply a model change once"):
        build(ModelChange(payload_kg=1.0, hook=twice.apply))


# ------------------------------------------------------------------------------ wrenches
def test_a_wrench_acts_from_its_start_to_its_end_and_wrenches_add_up():
    first = Wrench(1.0, 0.5, (10.0, 0.0, 0.0), torque_n_m=(0.0, 0.0, 2.0))
    second = Wrench(1.25, 1.0, (0.0, -20.0, 0.0))
    schedule = WrenchSchedule([first, second])
    assert schedule.wrenches == (first, second) and schedule.end_s == 2.25
    assert first.end_s == 1.5 and first.impulse_n_s == 5.0
    origin, eye = np.zeros(3), np.eye(3)
    for t, expected in (
        (0.999, [0, 0, 0, 0, 0, 0]),
        (1.0, [10, 0, 0, 0, 0, 2]),
        (1.3, [10, -20, 0, 0, 0, 2]),
        (1.5, [0, -20, 0, 0, 0, 0]),
        (2.25, [0, 0, 0, 0, 0, 0]),
    ):
        np.testing.assert_array_equal(schedule.applied(t, origin, eye, origin), expected)
    assert WrenchSchedule().applied(1.0, origin, eye, origin).tolist() == [0.0] * 6
    never = Wrench(1.0, 0.0, (1.0, 0.0, 0.0))  # duration 0: never acts
    assert not WrenchSchedule((never,)).applied(1.0, origin, eye, origin).any()


def test_the_wrench_row_is_the_force_at_its_point_as_mujocos_apply_ft_gives_it():
    # xfrc_applied's force acts at the body's centre of mass xipos (MuJoCo's mj_xfrcAccumulate):
    # the row must move the torque from the trunk point to there. A moved trunk com and a turned
    # trunk make every frame mistake show.
    robot = build(ModelChange(com_offset_m=(0.05, -0.03, 0.02)))
    m = robot.model
    t = trunk_id(m)
    force, torque, point = (
        np.array([120.0, -300.0, 80.0]),
        np.array([5.0, -2.0, 9.0]),
        (np.array([0.6, 0.25, -0.1])),
    )
    schedule = WrenchSchedule([Wrench(0.0, 1.0, tuple(force), tuple(torque), tuple(point))])
    by_row, by_point = mujoco.MjData(m), mujoco.MjData(m)
    for d in (by_row, by_point):
        d.qpos[3:7] = TURN
        d.qpos[:3] += [0.1, -0.2, 0.05]
        mujoco.mj_forward(m, d)
    d = by_row
    row = schedule.applied(0.5, d.xpos[t], d.xmat[t], d.xipos[t])  # xmat's 9 entries, row-major
    at_point = d.xpos[t] + d.xmat[t].reshape(3, 3) @ point
    assert np.linalg.norm(d.xipos[t] - d.xpos[t]) > 0.05  # the com is not the trunk origin
    np.testing.assert_array_equal(row[:3], force)
    np.testing.assert_allclose(row[3:], np.cross(at_point - d.xipos[t], force) + torque, atol=1e-12)
    by_row.xfrc_applied[t] = row
    qfrc = np.zeros(m.nv)
    mujoco.mj_applyFT(m, by_point, force, torque, at_point, t, qfrc)
    by_point.qfrc_applied[:] = qfrc
    # the torque about the trunk origin instead: another generalized force (the test can tell)
    naive = np.zeros(m.nv)
    about_origin = np.cross(at_point - d.xpos[t], force) + torque
    mujoco.mj_applyFT(m, by_point, force, about_origin, d.xipos[t], t, naive)
    assert np.abs(naive - qfrc).max() > 1.0
    for d in (by_row, by_point):
        mujoco.mj_forward(m, d)
    scale = np.abs(by_point.qfrc_smooth).max()
    np.testing.assert_allclose(by_row.qfrc_smooth, by_point.qfrc_smooth, rtol=0, atol=1e-12 * scale)
    for d in (by_row, by_point):
        mujoco.mj_step(m, d)  # one step of the free-floating trunk on its legs
    np.testing.assert_allclose(by_row.qvel, by_point.qvel, rtol=0, atol=1e-9)


@pytest.mark.parametrize(
    ("args", "words"),
    [
        ((-0.1, 1.0, (1, 0, 0)), ["start_s = -0.1 s", ">= 0 s"]),
        ((0.0, -1.0, (1, 0, 0)), ["duration_s = -1 s", ">= 0 s"]),
        ((math.nan, 1.0, (1, 0, 0)), ["start_s = nan", "finite"]),
        ((0.0, 1.0, (1e5, 1e3, 0)), ["force_n", "magnitude 100005 N", "limit of 100000 N"]),
        ((0.0, 1.0, (1, 0)), ["force_n = (1, 0)", "3 finite numbers"]),
        ((0.0, 1.0, (1, 0, 0), (0, 0, 2e5)), ["torque_n_m", "limit of 100000 N m"]),
        ((0.0, 1.0, (1, 0, 0), (0, 0, 0), (1.5, 0, 0)), ["point_m", "1.5 m", "limit of 1 m"]),
    ],
)
def test_a_wrench_out_of_range_is_refused_in_one_line(args, words):
    with pytest.raises(LegPinValueError) as caught:
        Wrench(*args)
    text = one_line(caught.value)
    for word in words:
        assert word in text, text


def test_a_schedule_holds_wrenches_only_and_refuses_one_after_the_walk():
    with pytest.raises(LegPinValueError, match=r"wrenches\[1\] = 3: must be a Wrench"):
        WrenchSchedule((Wrench(0, 1, (1, 0, 0)), 3))
    schedule = WrenchSchedule((Wrench(0, 20, (1, 0, 0)), Wrench(12, 1, (1, 0, 0))))
    schedule.check_within(12.5)  # may end after the walk
    for duration in (10.0, 12.0):  # one starting at the walk's end would never act either
        with pytest.raises(
            LegPinValueError,
            match=f"wrench 1 starts at 12 s: not before the measured walk's end, {duration:g} s",
        ):
            schedule.check_within(duration)


@pytest.mark.parametrize(
    ("text", "start", "duration", "force", "point"),
    [
        ("1,0.5,0,100,0", 1.0, 0.5, (0, 100, 0), (0, 0, 0)),
        (" 2 , 0.2 , -50 , 0 , 10 , 0.6 , 0 , 0.1 ", 2.0, 0.2, (-50, 0, 10), (0.6, 0, 0.1)),
        ("0,0,1e3,0,0", 0.0, 0.0, (1000, 0, 0), (0, 0, 0)),
    ],
)
def test_a_wrench_option_parses(text, start, duration, force, point):
    wrench = parse_wrench(text)
    assert wrench == Wrench(start, duration, force, point_m=point)
    assert wrench.torque_n_m == (0.0, 0.0, 0.0)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("1,2,3", ["not T,S,FX,FY,FZ[,PX,PY,PZ]"]),
        ("1,2,3,4,5,6", ["not T,S,FX,FY,FZ[,PX,PY,PZ]"]),
        ("", ["not T,S,FX,FY,FZ"]),
        ("a,1,1,1,1", ["'a' is not a number"]),
        ("1,1,1e400,1,1", ["'1e400' is not finite"]),
        ("1,1,nan,1,1", ["'nan' is not finite"]),
        ("-1,1,1,1,1", ["start_s = -1 s: must be >= 0 s"]),
        ("1,-1,1,1,1", ["duration_s = -1 s"]),
        ("1,1,2e5,0,0", ["force_n", "limit of 100000 N"]),
        ("1,1,1,1,1,2,0,0", ["point_m", "limit of 1 m"]),
        ("9" * 5000, ["not T,S"]),
    ],
)
def test_a_bad_wrench_option_is_refused_in_one_line(text, words):
    with pytest.raises(LegPinValueError) as caught:
        parse_wrench(text)
    message = one_line(caught.value)
    assert message.startswith("wrench '"), message
    for word in words:
        assert word in message, message
