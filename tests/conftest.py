"""Shared test fixtures and the one tolerance helper used by every test."""

from __future__ import annotations

import numpy as np
import pytest

from leg_pin.model.kinematics import forward_kinematics, within_limits
from leg_pin.model.loader import load_leg
from leg_pin.model.params import default_parameters
from leg_pin.model.quadruped import load_quadruped
from leg_pin.model.quadruped_description import load_quadruped_parameters


def assert_close(actual, expected, *, atol: float = 0.0, rtol: float = 0.0, what: str = "value") -> None:
    """Assert |actual - expected| <= atol + rtol * scale elementwise, where scale is the largest
    |expected| (so relative tolerances are relative to the case's magnitude, not per entry).

    The message reports the largest error, where it is, and the tolerance.
    """
    actual = np.asarray(actual, dtype=float)
    expected = np.asarray(expected, dtype=float)
    assert actual.shape == expected.shape, f"{what}: shape {actual.shape} != {expected.shape}"
    assert np.isfinite(actual).all(), f"{what}: non-finite entries"
    scale = float(np.abs(expected).max()) if expected.size else 0.0
    tol = atol + rtol * scale
    err = np.abs(actual - expected)
    worst = float(err.max()) if err.size else 0.0
    if worst > tol:
        idx = np.unravel_index(int(np.argmax(err)), err.shape)
        raise AssertionError(
            f"{what}: largest error {worst:.3e} at {idx} (actual {actual[idx]!r}, expected {expected[idx]!r}) "
            f"> tolerance {tol:.3e} (atol {atol:g}, rtol {rtol:g} x scale {scale:.3e})"
        )


@pytest.fixture(scope="session")
def params():
    return default_parameters()


@pytest.fixture(scope="session")
def leg():
    return load_leg()


@pytest.fixture(scope="session")
def robot():
    """The quadruped (free-flyer base, 24 loops)."""
    return load_quadruped()


@pytest.fixture(scope="session")
def quadruped_params():
    return load_quadruped_parameters()


def random_reachable_lengths(n: int, seed: int, params=None, margin: float = 1e-4) -> np.ndarray:
    """n seeded random cylinder-length triples whose poses are inside the workspace."""
    params = params or default_parameters()
    rng = np.random.default_rng(seed)
    lim = params.limits
    out = []
    while sum(len(o) for o in out) < n:
        lengths = rng.uniform(lim.stroke_min + margin, lim.stroke_max - margin, size=(4 * n, 3))
        pose = forward_kinematics(lengths, params, check=False)
        ok = within_limits(pose, params)
        ok &= (pose.theta > lim.theta_min + margin) & (pose.theta < lim.theta_max - margin)
        ok &= (pose.phi > lim.phi_min + margin) & (pose.phi < lim.phi_max - margin)
        out.append(lengths[ok])
    return np.concatenate(out)[:n]


def random_reachable_feet(n: int, seed: int, params=None) -> np.ndarray:
    """n seeded random foot points [m] inside the workspace."""
    return forward_kinematics(random_reachable_lengths(n, seed, params), params).foot
