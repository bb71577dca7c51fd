"""The hand model's vectorised fast path (HandModel.inverse_dynamics) gives the reference's results.

The reference is :func:`leg_pin.dynamics.hand.inverse_dynamics`. Every field agrees to |x - y| <=
1e-12 max(1, scale), scale = the field's largest |reference value| in the case (in its unit); the
pose (computed on first read) is the reference's exactly; errors have the same type and message.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import random_motion, random_reachable_lengths

from leg_pin.dynamics.hand import HandModel, inverse_dynamics
from leg_pin.errors import LegPinError
from leg_pin.model.kinematics import forward_kinematics, within_limits
from leg_pin.motion.gait import GaitSpec, gait_trajectory

REL = 1e-12
FIELDS = ("tau", "lengths", "ldot", "lddot", "f", "Wg", "f_ground")


def assert_same_dynamics(got, ref):
    for name in FIELDS:
        x, y = getattr(got, name), getattr(ref, name)
        assert x.shape == y.shape, name
        tol = REL * max(1.0, float(np.abs(y).max()))
        assert np.abs(x - y).max() <= tol, f"{name}: {np.abs(x - y).max():.3e} > {tol:.3e}"


def test_gait_samples_equal_the_reference(params):
    """The samples ``leg-pin bench`` times (the validation gait)."""
    traj = gait_trajectory(GaitSpec(), 2001)
    got = HandModel(params).inverse_dynamics(traj.p, traj.v, traj.a, traj.f_ground).details
    ref = inverse_dynamics(traj.p, traj.v, traj.a, traj.f_ground, params)
    assert_same_dynamics(got, ref)


@pytest.mark.parametrize("leg", ["packaged", "varied"])
def test_random_motions_equal_the_reference(params, leg):
    if leg == "varied":
        params = params.replace(geometry__l7=0.14, geometry__l10=0.29).with_mass_scale(1.3)
    p, v, a, f = random_motion(500, 11, params)
    model = HandModel(params)
    for ground in (f, None):
        got = model.inverse_dynamics(p, v, a, ground)
        ref = inverse_dynamics(p, v, a, ground, params)
        assert_same_dynamics(got.details, ref)
        for name in ("tau", "lengths", "ldot", "lddot"):
            assert getattr(got, name) is getattr(got.details, name)


def test_pose_is_computed_on_first_read_and_is_the_reference_pose(params):
    p, v, a, f = random_motion(20, 1, params)
    got = HandModel(params).inverse_dynamics(p, v, a, f).details
    assert "pose" not in vars(got)
    ref = inverse_dynamics(p, v, a, f, params).pose
    pose = got.pose
    assert got.pose is pose
    for name in ("foot", "theta", "psi", "phi", "theta1", "theta5", "theta6", "lengths"):
        assert np.array_equal(getattr(pose, name), getattr(ref, name)), name
    assert all(np.array_equal(pose.points[k], ref.points[k]) for k in ref.points)


def test_border_sample_is_the_reference_answer(params):
    """A foot with its upper cylinder on stroke_min to round-off: the reference decides."""
    lengths = random_reachable_lengths(50, 3, params)
    lengths[:, 0] = params.limits.stroke_min
    pose = forward_kinematics(lengths, params, check=False)
    p = pose.foot[within_limits(pose, params)][:5]
    v, a = np.full_like(p, 0.2), np.full_like(p, 1.0)
    got = HandModel(params).inverse_dynamics(p, v, a).details
    assert_same_dynamics(got, inverse_dynamics(p, v, a, None, params))


def test_errors_and_other_shapes_are_the_reference_s(params):
    p, v, a, f = random_motion(3, 2, params)
    bad_f = f.copy()
    bad_f[0, 1] = np.nan
    model = HandModel(params)
    cases = [
        (np.array([p[0], [0.0, 0.0, -1.2], p[1]]), v, a, f),
        (np.array([p[0], p[1], [0.0, 0.0, -0.2]]), v, a, f),
        (p, v, a, bad_f),
        (p, v[:2], a, f),
        (p, v, a, f[:, :2]),
    ]
    for args in cases:
        with pytest.raises(LegPinError) as ref:
            inverse_dynamics(*args, params)
        with pytest.raises(type(ref.value)) as got:
            model.inverse_dynamics(*args)
        assert str(got.value) == str(ref.value)
    one = model.inverse_dynamics(p[0], v[0], a[0], f[0]).details  # (3,) inputs: the reference's
    assert_same_dynamics(one, inverse_dynamics(p[0], v[0], a[0], f[0], params))
