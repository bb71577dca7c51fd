"""The quadruped's trot: diagonal pairs, stance feet fixed in the world, the stop-and-go trunk, the
closed-loop configurations, and bad input.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.errors import LegPinError, WorkspaceError
from leg_pin.model.loader import loop_residuals
from leg_pin.model.quadruped_description import LEG_NAMES
from leg_pin.motion.gait import foot_trajectory
from leg_pin.motion.trot import TrotSpec
from leg_pin.quadruped.clearance import (
    leg_clearance,
)
from leg_pin.quadruped.trot import PAIRS, TrotError, peak_instants, trot_configurations, trot_motion

STRAIGHT = TrotSpec("straight", 0.6, 0.10)


LATERAL = TrotSpec("lateral", 0.15, 0.05)


@pytest.mark.parametrize("trot", [STRAIGHT, LATERAL], ids=["straight", "lateral"])
def test_stance_feet_stay_put_and_the_pairs_alternate(trot):
    t = np.linspace(-0.37, 2.41, 1391)  # several periods, switch instants included
    motion = trot_motion(trot, t)
    stance = motion.stance()
    # exactly one diagonal pair on the ground at every instant
    for a, b in PAIRS:
        assert (stance[:, LEG_NAMES.index(a)] == stance[:, LEG_NAMES.index(b)]).all()
    assert (stance.sum(axis=1) == 2).all()
    for k, leg in enumerate(LEG_NAMES):
        world = motion.foot_world_m(leg)
        on = stance[:, k]
        assert_close(
            motion.foot_world_velocity_m_s(leg)[on],
            np.zeros((on.sum(), 3)),
            atol=1e-12,
            what=f"{leg} v",
        )
        assert_close(
            world[on, 2], np.zeros(on.sum()), atol=1e-12, what=f"{leg} stance foot on the ground"
        )
        # within each stance the foot does not move in the world
        starts = np.flatnonzero(np.diff(np.concatenate([[False], on]).astype(int)) == 1)
        ends = np.flatnonzero(np.diff(np.concatenate([on, [False]]).astype(int)) == -1)
        assert len(starts) >= 3
        for s, e in zip(starts, ends, strict=True):
            assert_close(
                world[s : e + 1],
                np.tile(world[s], (e + 1 - s, 1)),
                atol=1e-12,
                what=f"{leg} foothold",
            )
        # successive footholds are 2 lambda apart along the walking direction
        holds = world[starts]
        axis = trot.gait().axis
        assert_close(
            np.diff(holds[:, axis]),
            np.full(len(holds) - 1, 2 * trot.step_m),
            atol=1e-12,
            what="stride",
        )


def test_feet_follow_the_leg_gait_in_their_hip_frames():
    trot = STRAIGHT
    spec = trot.gait()
    t = np.linspace(
        0.013, 0.987, 76
    )  # no switch instant (there the trot takes the state just after)
    for trunk in ("moving", "fixed"):
        motion = trot_motion(trot, t, trunk=trunk)
        for leg in LEG_NAMES:
            shift = 0.0 if leg in PAIRS[0] else 0.5 * trot.period_s
            ref = foot_trajectory(spec, t + shift)
            for name in ("p", "v", "a", "f_ground"):
                assert_close(
                    getattr(motion.feet[leg], name),
                    getattr(ref, name),
                    atol=1e-12,
                    what=f"{leg} {name}",
                )
    fixed = trot_motion(trot, t, trunk="fixed")
    assert_close(
        fixed.trunk_velocity_m_s, np.zeros((len(t), 3)), atol=0.0, what="fixed trunk velocity"
    )
    assert fixed.distance_per_period_m == 0.0


def test_trunk_advances_stop_and_go():
    trot = STRAIGHT
    lam, half = trot.step_m, 0.5 * trot.period_s
    switches = np.array([0.0, 0.5, 1.0, 1.5])
    for left in (False, True):
        m = trot_motion(trot, switches, left_limit=left)
        assert_close(
            m.trunk_velocity_m_s, np.zeros((4, 3)), atol=1e-12, what="trunk at rest at every switch"
        )
        assert_close(
            m.trunk_position_m[:, 0], 2 * lam * switches, atol=1e-12, what="lambda per half period"
        )
        sign = -1.0 if left else 1.0  # decelerating into a switch, accelerating out of it
        assert_close(
            m.trunk_acceleration_m_s2[:, 0],
            np.full(4, sign * 4 * lam / half**2),
            atol=1e-9,
            what="accel",
        )
    mid = trot_motion(trot, [0.25, 0.75])
    assert_close(
        mid.trunk_velocity_m_s[:, 0], [2 * lam / half] * 2, atol=1e-12, what="mid-stance speed"
    )
    assert trot_motion(trot, [0.0]).distance_per_period_m == 2 * lam
    # velocity and acceleration are the time derivatives of the position (away from the jumps)
    t = np.linspace(0.02, 0.98, 97)
    t = t[np.min(np.abs(t[:, None] - np.array([0.25, 0.5, 0.75])[None]), axis=1) > 0.01]
    h = 1e-6
    plus, minus, here = trot_motion(trot, t + h), trot_motion(trot, t - h), trot_motion(trot, t)
    fd_v = (plus.trunk_position_m - minus.trunk_position_m) / (2 * h)
    fd_a = (plus.trunk_velocity_m_s - minus.trunk_velocity_m_s) / (2 * h)
    assert_close(here.trunk_velocity_m_s, fd_v, atol=1e-6, what="trunk velocity = d position/dt")
    assert_close(
        here.trunk_acceleration_m_s2, fd_a, atol=1e-5, what="trunk acceleration = d velocity/dt"
    )


def test_switch_instants_have_consistent_one_sided_states():
    trot = LATERAL
    t, left = peak_instants(trot, 8)
    assert_close(t[[4, 8, 9]], [0.5, 0.5, 1.0], atol=0.0, what="switch instants on the grid")
    m = trot_motion(trot, t, left_limit=left)
    stance = m.stance()
    assert stance[4].tolist() == [True, False, False, True]  # right limit at T/2: lf + rh land
    assert stance[8].tolist() == [
        False,
        True,
        True,
        False,
    ]  # left limit at T/2: rf + lh still stand
    assert stance[9].tolist() == [True, False, False, True]  # left limit at T: lf + rh still stand
    loads = np.stack([m.feet[leg].f_ground[:, 2] for leg in LEG_NAMES], axis=1)
    assert_close(
        loads.sum(axis=1), np.full(len(t), 2 * trot.load_n), atol=0.0, what="two loaded feet"
    )
    # both sides of a switch are the same place and posture, only loads and accelerations differ
    right = trot_motion(trot, [0.5])
    for leg in LEG_NAMES:
        assert_close(
            m.feet[leg].p[8],
            right.feet[leg].p[0],
            atol=1e-15,
            what=f"{leg} continuous at the switch",
        )
    assert_close(
        m.trunk_position_m[8], right.trunk_position_m[0], atol=1e-15, what="trunk continuous"
    )


def test_configurations_close_every_loop_and_put_the_feet_where_the_trot_says(robot):
    trot = LATERAL
    t = np.linspace(0.0, 1.0, 23)
    motion = trot_motion(trot, t)
    qs = trot_configurations(robot, motion)
    data = robot.create_data()
    for i, q in enumerate(qs):
        assert np.abs(loop_residuals(robot, data, q)).max() <= 1e-12  # also updates the frames
        for leg in LEG_NAMES:
            foot = data.oMf[robot.foot_frame_ids[leg]].translation
            assert_close(
                foot,
                motion.foot_world_m(leg)[i],
                atol=1e-12,
                what=f"{leg} foot in the world, frame {i}",
            )


def test_bad_input(quadruped_params):
    with pytest.raises(TrotError, match="trunk mode must be one of"):
        trot_motion(STRAIGHT, [0.1], trunk="flying")
    with pytest.raises(TrotError, match=r"trot instant 1 is not finite: nan"):
        trot_motion(STRAIGHT, [0.1, float("nan")])
    with pytest.raises(TrotError, match="must be a leg_pin.motion.trot.TrotSpec"):
        trot_motion("straight", [0.1])
    with pytest.raises(TrotError, match="even integer"):
        peak_instants(STRAIGHT, 7)
    with pytest.raises(TrotError, match=r"step length lambda \(step_m\) must be finite, got inf"):
        TrotSpec("lateral", float("inf"), 0.1)
    with pytest.raises(
        WorkspaceError, match=r"^lf leg: gait trajectory leaves the workspace at t = "
    ):
        trot_motion(TrotSpec("straight", 1.5, 0.1), np.linspace(0, 1, 11))
    with pytest.raises(LegPinError, match=r"unknown leg\(s\) \['xx'\]"):
        leg_clearance(
            quadruped_params,
            {"lf": [0, 0, -0.8], "rf": [0, 0, -0.8], "lh": [0, 0, -0.8], "xx": [0, 0, -0.8]},
        )
    with pytest.raises(LegPinError, match="unknown leg name 'front'"):
        quadruped_params.hip_position("front")
