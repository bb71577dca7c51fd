"""The controller reads only its measurement: the package never imports MuJoCo, and a step gives
finite forces."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import numpy as np

from leg_pin.control.controller import Measurement, TrotController
from leg_pin.model.mjcf import quadruped_stance_height_m
from leg_pin.model.quadruped_description import load_quadruped_parameters
from leg_pin.motion.trot import TrotSpec

CONTROL = Path(__file__).resolve().parents[2] / "leg_pin" / "control"


def test_control_package_imports_no_mujoco():
    for path in CONTROL.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                names = [node.module or ""]
            assert not any("mujoco" in n for n in names), f"{path.name} imports {names}"
    # and at run time: a control step in a fresh interpreter loads no mujoco module
    code = (
        "import sys, numpy as np\n"
        "from leg_pin.control.controller import TrotController, Measurement\n"
        "from leg_pin.model.quadruped_description import load_quadruped_parameters\n"
        "from leg_pin.motion.trot import TrotSpec\n"
        "c = TrotController(load_quadruped_parameters(), TrotSpec('straight', 0.3, 0.15))\n"
        "print(sorted(m for m in sys.modules if 'mujoco' in m))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert out.strip() == "[]"


def _standing(params, t):
    from leg_pin.model.kinematics import inverse_kinematics

    lengths = inverse_kinematics(
        np.array([0.0, 0.0, -params.leg.nominal_height]), params.leg
    ).lengths[0]
    return Measurement(
        t_s=t,
        trunk_position_m=np.array([0.0, 0.0, quadruped_stance_height_m(params)]),
        trunk_rotation=np.eye(3),
        trunk_velocity_m_s=np.zeros(3),
        trunk_angular_velocity_rad_s=np.zeros(3),
        lengths_m=np.tile(lengths, (4, 1)),
        rates_m_s=np.zeros((4, 3)),
        contact=np.ones(4, dtype=bool),
    )


def test_standing_step_carries_the_weight_with_the_static_forces():
    params = load_quadruped_parameters()
    c = TrotController(params, TrotSpec("straight", 0.3, 0.15), start_s=1.0)
    out = c.step(_standing(params, 0.0))
    assert out.stance.all() and out.qp_solved
    assert np.isfinite(out.tau_n).all()
    lo, hi = c.maps.tau_range_n
    assert np.all((lo <= out.tau_n) & (out.tau_n <= hi))
    # standing still with a level trunk: about a quarter of the weight per leg, front/back symmetric
    # sides
    assert np.allclose(out.tau_n[0], out.tau_n[1], rtol=1e-9, atol=1e-5)
    assert np.allclose(out.tau_n[2], out.tau_n[3], rtol=1e-9, atol=1e-5)
    # after the start, the first pair (lf, rh) swings even though its feet still touch
    out = c.step(_standing(params, 1.1))
    assert out.stance.tolist() == [False, True, True, False]
