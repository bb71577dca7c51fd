"""The compiled leg maps (leg_pin.dynamics.hand.CompiledLegMaps) give the numpy reference's results.

The reference is :func:`leg_pin.dynamics.hand.inverse_dynamics` (the dictionaries of tracks and
bodies) and :func:`leg_pin.model.kinematics.forward_kinematics`. Tolerances: forces agree to
|x - y| <= 1e-12 max(1 N, scale), scale = the largest |reference force| of the case [N]; lengths
and foot points to 1e-12 m; rates to 1e-12 max(1 m/s, scale). Errors: same type, same message.
"""

from __future__ import annotations

import pickle
import subprocess
import sys

import numpy as np
import pytest
from helpers import random_motion, random_reachable_feet, random_reachable_lengths

from leg_pin.dynamics.hand import CompiledLegMaps, inverse_dynamics
from leg_pin.errors import LegPinError
from leg_pin.model.kinematics import forward_kinematics, pose_from_angles, within_limits

pytest.importorskip("numba")

#: Relative bound of every comparison (relative to max(1, the case's largest reference value)).
REL = 1e-12
#: Unit ground force of the difference check of the statics map [N].
UNIT_N = 1000.0


def bound(reference) -> float:
    """1e-12 max(1, largest |reference|), in the reference's unit."""
    return REL * max(1.0, float(np.abs(reference).max()))


@pytest.fixture(scope="module")
def maps(params):
    return CompiledLegMaps(params)


def max_errors(maps, params, p, v, a, f):
    """(tau, lengths, rates) largest |compiled - reference| and the bounds, one call of n."""
    got = maps.affine_inverse_dynamics(p, v, a)
    ref = inverse_dynamics(p, v, a, f, params)
    pairs = ((got.tau_n(f), ref.tau), (got.lengths_m, ref.lengths), (got.rates_m_s, ref.ldot))
    return [(float(np.abs(x - y).max()), bound(y)) for x, y in pairs]


@pytest.mark.parametrize("seed", range(3))
def test_affine_forces_lengths_and_rates_equal_the_reference(maps, params, seed):
    p, v, a, f = random_motion(400, seed, params)
    (tau, tau_tol), (lengths, _), (rates, rates_tol) = max_errors(maps, params, p, v, a, f)
    assert tau <= tau_tol, f"tau: {tau:.3e} N > {tau_tol:.3e} N"
    assert lengths <= 1e-12, f"lengths: {lengths:.3e} m"
    assert rates <= rates_tol, f"rates: {rates:.3e} m/s > {rates_tol:.3e} m/s"
    # Four samples per call (the controller's size), ground force zero: tau0 itself.
    for k in range(0, 40, 4):
        got = maps.affine_inverse_dynamics(p[k : k + 4], v[k : k + 4], a[k : k + 4])
        ref = inverse_dynamics(p[k : k + 4], v[k : k + 4], a[k : k + 4], None, params)
        assert np.abs(got.tau0_n - ref.tau).max() <= bound(ref.tau)


def test_statics_map_is_the_reference_difference_per_unit_force(maps, params):
    """d tau / d f_ground against (tau(p, v, a, UNIT e_j) - tau(p, v, a, 0)) / UNIT.

    The difference carries the round-off of two forces of size |tau|: bound 1e-12 max(1, |tau|)
    / UNIT per entry, plus 1e-12 of the map's own largest entry [N/N].
    """
    p, v, a, _ = random_motion(200, 7, params)
    statics = maps.affine_inverse_dynamics(p, v, a).statics
    tau0 = inverse_dynamics(p, v, a, None, params).tau
    for j in range(3):
        f = np.zeros_like(p)
        f[:, j] = UNIT_N
        per_unit = (inverse_dynamics(p, v, a, f, params).tau - tau0) / UNIT_N
        tol = bound(tau0) / UNIT_N + REL * np.abs(statics).max()
        assert np.abs(statics[:, :, j] - per_unit).max() <= tol


def test_out_arrays_are_written_in_place(maps, params):
    p, v, a, _ = random_motion(4, 5, params)
    out = maps.allocate(4)
    got = maps.affine_inverse_dynamics(p, v, a, out=out)
    assert got is out
    fresh = maps.affine_inverse_dynamics(p, v, a)
    for x, y in zip(
        (out.tau0_n, out.statics, out.lengths_m, out.rates_m_s),
        (fresh.tau0_n, fresh.statics, fresh.lengths_m, fresh.rates_m_s),
        strict=True,
    ):
        assert np.array_equal(x, y)
    with pytest.raises(LegPinError, match="out: arrays for 4 samples, the call has 2"):
        maps.affine_inverse_dynamics(p[:2], v[:2], a[:2], out=out)
    foot = np.empty((4, 3))
    assert maps.forward_kinematics(out.lengths_m, out=foot) is foot


def test_single_sample_and_broadcast_inputs_as_the_reference(maps, params):
    p, v, a, _ = random_motion(3, 9, params)
    got = maps.affine_inverse_dynamics(p, v[0], a[0])
    ref = inverse_dynamics(p, v[0], a[0], None, params)
    assert got.tau0_n.shape == (3, 3)
    assert np.abs(got.tau0_n - ref.tau).max() <= bound(ref.tau)
    one = maps.affine_inverse_dynamics(p[0], v[0], a[0])
    assert one.statics.shape == (1, 3, 3)
    assert np.abs(one.tau0_n[0] - ref.tau[0]).max() <= bound(ref.tau)


def test_sample_on_a_stroke_end_is_accepted_as_by_the_reference(maps, params):
    """A foot whose upper cylinder sits on stroke_min to round-off: flagged, the reference
    accepts, the values stand."""
    lengths = random_reachable_lengths(50, 3, params)
    lengths[:, 0] = params.limits.stroke_min
    pose = forward_kinematics(lengths, params, check=False)
    p = pose.foot[within_limits(pose, params)][:4]
    assert len(p) == 4
    v, a = np.full_like(p, 0.3), np.full_like(p, -2.0)
    got = maps.affine_inverse_dynamics(p, v, a)
    ref = inverse_dynamics(p, v, a, None, params)
    assert np.abs(got.tau0_n - ref.tau).max() <= bound(ref.tau)
    assert np.abs(got.lengths_m - ref.lengths).max() <= 1e-12


def same_outcome(call, reference):
    """Both raise the same error type and message (returns the message), or both return."""
    try:
        expected = reference()
    except LegPinError as exc:
        with pytest.raises(type(exc)) as got:
            call()
        assert type(got.value) is type(exc)
        assert str(got.value) == str(exc)
        return str(exc)
    return call(), expected


def test_errors_are_the_reference_errors(maps, params):
    p, v, a, _ = random_motion(3, 2, params)
    bad_v, bad_a = v.copy(), a.copy()
    bad_v[1, 0], bad_a[2, 2] = np.nan, np.inf
    cases = [
        (np.array([p[0], [0.0, 0.0, -1.2], p[1]]), v, a, "outside the workspace"),  # out of reach
        (np.array([p[0], p[1], [0.0, 0.0, -0.2]]), v, a, "theta"),  # folded past theta_max
        (np.array([p[0], [0.0, 0.1, 0.5], p[1]]), v, a, "below the hip"),
        (np.array([p[0], [np.nan, 0.0, -0.8], p[1]]), v, a, "not finite"),
        (p, bad_v, a, "foot velocity v: sample 1 is not finite"),
        (p, v, bad_a, "foot acceleration a: sample 2 is not finite"),
        (p, v[:2], a, "foot velocity v: expected shape"),
        (np.zeros((3, 2)), v, a, "expected shape"),
    ]
    for foot, vel, acc, words in cases:
        message = same_outcome(
            lambda foot=foot, vel=vel, acc=acc: maps.affine_inverse_dynamics(foot, vel, acc),
            lambda foot=foot, vel=vel, acc=acc: inverse_dynamics(foot, vel, acc, None, params),
        )
        assert isinstance(message, str) and words in message


def test_singular_samples_raise_the_reference_error(params):
    wide = params.replace(limits__stroke_min=0.2)
    g = wide.geometry
    theta, eps = np.radians(50.0), 1e-9
    dead = pose_from_angles(theta, theta - g.gamma - 0.5 * np.pi + eps, 0.0, wide).foot  # O, D, C
    stretched = params.replace(limits__theta_min=1e-9)
    axis = params.replace(limits__stroke_min=0.01, limits__stroke_max=2.0)
    cases = [
        (wide, dead, "lower (CD) cylinder at its dead point"),
        (stretched, pose_from_angles(1e-7, 0.0, 0.0, stretched).foot, "sin(theta)"),
        (axis, pose_from_angles(np.radians(15.2), 0.5 * np.pi - 1e-8, 0.0, axis).foot, "cos(psi)"),
    ]
    for leg, foot, words in cases:
        p = np.concatenate([random_reachable_feet(2, 4, params), foot])
        zero = np.zeros_like(p)
        message = same_outcome(
            lambda leg=leg, p=p, zero=zero: CompiledLegMaps(leg).affine_inverse_dynamics(
                p, zero, zero
            ),
            lambda leg=leg, p=p, zero=zero: inverse_dynamics(p, zero, zero, None, leg),
        )
        assert isinstance(message, str) and "sample 2" in message and words in message


def test_forward_kinematics_equals_the_reference_without_angle_limits(maps, params):
    """Reachable lengths, and lengths anywhere in the stroke (theta, phi limits not enforced)."""
    rng = np.random.default_rng(0)
    lim = params.limits
    anywhere = rng.uniform(lim.stroke_min + 1e-6, lim.stroke_max, size=(500, 3))
    for lengths in (random_reachable_lengths(500, 1, params), anywhere):
        got = maps.forward_kinematics(lengths)
        ref = forward_kinematics(lengths, params, check=False).foot
        assert np.abs(got - ref).max() <= 1e-12
    assert not within_limits(forward_kinematics(anywhere, params, check=False), params).all()
    for k in range(0, 20, 4):  # four at a time
        ref = forward_kinematics(anywhere[k : k + 4], params, check=False).foot
        assert np.abs(maps.forward_kinematics(anywhere[k : k + 4]) - ref).max() <= 1e-12


def test_forward_kinematics_errors_are_the_reference_errors(maps, params):
    lengths = random_reachable_lengths(3, 6, params)
    lim = params.limits
    cases = []
    for j, value in ((0, lim.stroke_max + 1e-3), (2, lim.stroke_min - 1e-9), (1, np.nan)):
        bad = lengths.copy()
        bad[1, j] = value
        cases.append((maps, params, bad, "sample 1"))
    wide = params.replace(limits__stroke_min=0.2)
    bad = lengths.copy()
    bad[2, 1] = 0.21  # |OD| + |DC| < |OC|: the lower crank cannot close
    cases.append((CompiledLegMaps(wide), wide, bad, "cannot assemble the crank ODE"))
    cases.append((maps, params, np.zeros((2, 2)), "expected shape"))
    for compiled, leg, bad, words in cases:
        message = same_outcome(
            lambda compiled=compiled, bad=bad: compiled.forward_kinematics(bad),
            lambda leg=leg, bad=bad: forward_kinematics(bad, leg, check=False).foot,
        )
        assert isinstance(message, str) and words in message
    on_the_border = lengths.copy()
    on_the_border[:, 1] = lim.stroke_min  # the lower crank's dead point, to round-off
    outcome = same_outcome(
        lambda: maps.forward_kinematics(on_the_border),
        lambda: forward_kinematics(on_the_border, params, check=False).foot,
    )
    if not isinstance(outcome, str):  # both accepted: the same points
        assert np.abs(outcome[0] - outcome[1]).max() <= 1e-12


def test_importing_the_package_does_not_import_numba():
    code = (
        "import sys\n"
        "import numpy as np\n"
        "import leg_pin.dynamics.hand as hand\n"
        "hand.HandModel().inverse_dynamics(np.array([[0.0, 0.0, -0.8]]), np.zeros((1, 3)),"
        " np.zeros((1, 3)))\n"
        "hand.CompiledLegMaps()\n"
        "assert 'numba' not in sys.modules, 'numba imported'\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr


def test_pickled_maps_load_their_kernels_again(maps, params):
    p, v, a, _ = random_motion(4, 8, params)
    maps.warm_up()
    copy = pickle.loads(pickle.dumps(maps))
    assert np.array_equal(
        copy.affine_inverse_dynamics(p, v, a).tau0_n, maps.affine_inverse_dynamics(p, v, a).tau0_n
    )
