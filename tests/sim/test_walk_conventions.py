"""The walk's rotation and attitude come from MuJoCo (``mju_quat2Mat``) and Pinocchio
(``rpy.matrixToRpy``): equal to the closed forms they replaced to 1e-12."""

from __future__ import annotations

import numpy as np
from helpers import assert_close

from leg_pin.sim._walk_model import quat_to_matrix, rpy


def _matrix(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _rpy(r: np.ndarray) -> np.ndarray:
    return np.array(
        [
            np.arctan2(r[2, 1], r[2, 2]),
            np.arcsin(np.clip(-r[2, 0], -1.0, 1.0)),
            np.arctan2(r[1, 0], r[0, 0]),
        ]
    )


def test_rotation_and_roll_pitch_yaw_equal_the_closed_forms():
    rng = np.random.default_rng(3)
    for _ in range(500):
        q = rng.normal(size=4) * rng.uniform(0.5, 2.0)  # not normalised: both normalise
        r = quat_to_matrix(q)
        assert_close(r, _matrix(q), atol=1e-12, what="rotation")
        assert_close(rpy(r), _rpy(r), atol=1e-12, what="roll, pitch, yaw [rad]")
    angles = np.array([0.3, -0.2, 1.1])  # roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll)
    c, s = np.cos(angles), np.sin(angles)
    rz = np.array([[c[2], -s[2], 0.0], [s[2], c[2], 0.0], [0.0, 0.0, 1.0]])
    ry = np.array([[c[1], 0.0, s[1]], [0.0, 1.0, 0.0], [-s[1], 0.0, c[1]]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, c[0], -s[0]], [0.0, s[0], c[0]]])
    assert_close(rpy(rz @ ry @ rx), angles, atol=1e-12, what="roll, pitch, yaw [rad]")
