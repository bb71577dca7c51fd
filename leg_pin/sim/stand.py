"""The quadruped standing in MuJoCo on four feet, cylinders servoed, and leg_pin's static forces.

Model: ``mjcf/scene_quadruped.xml`` (``mjcf/quadruped.xml`` on its ground plane: free trunk, loops
as site connects, a sphere contact at each foot point, friction 1). The twelve cylinders are
position-servoed by the MJCF's ``*_servo`` actuators (kp = 1e9 N/m, kv = 1e6 N s/m); nothing from
leg_pin's dynamics is fed forward.

:func:`simulate_stand`: targets at the nominal stance (ctrl = the stance lengths), a settling time,
then a hold: the trunk height change, the sum of the four vertical contact forces against m g, and
each cylinder's servo force against leg_pin's whole-robot static forces
(:func:`whole_robot_static_forces`, the free-flyer inverse dynamics of
:mod:`leg_pin.quadruped.dynamics` with the front and hind foot loads that balance the robot). The
trot is :mod:`leg_pin.sim.servo_trot`; the text reports are
:mod:`leg_pin.analysis.quadruped.mujoco_report`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from .._util.mujoco import import_mujoco
from ..loaders.mujoco import mujoco_from_parameters
from ..model.quadruped import quadruped_from_parameters
from ..model.quadruped_description import LEG_NAMES, QuadrupedParameters, load_quadruped_parameters
from ..motion.gait import FootTrajectory, GaitSpec
from ..motion.trot import TrotSpec
from ..quadruped.dynamics import QuadrupedDynamics
from ..quadruped.trot import TrotMotion
from ._mujoco_quadruped import SAMPLE_S, MujocoQuadruped, check_span

#: Documented bounds of the simulated spans [s] (the quadruped steps at about 10,000 steps per
#: simulated second on the development machine, so these keep a run within minutes).
MAX_SETTLE_S = 10.0
MAX_HOLD_S = 30.0
#: Targets of the standing test: trunk height change [m], vertical force error, cylinder force
#: error.
STAND_TARGETS = (1e-3, 5e-3, 1e-2)


def _static_motion(params: QuadrupedParameters, loads_n: np.ndarray) -> TrotMotion:
    """The robot standing still, every foot at its stance point, for N samples.

    Foot k carries loads_n[:, k] [N].
    """
    h = params.leg.nominal_height
    n = loads_n.shape[0]
    t = np.arange(n, dtype=float)
    spec = GaitSpec(step_m=0.0, lift_m=0.0, height_m=h)
    feet = {}
    for k, leg in enumerate(LEG_NAMES):
        f = np.zeros((n, 3))
        f[:, 2] = loads_n[:, k]
        foot = np.tile([0.0, 0.0, -h], (n, 1))
        feet[leg] = FootTrajectory(
            t, foot, np.zeros((n, 3)), np.zeros((n, 3)), f, np.ones(n, dtype=bool), spec
        )
    position = np.tile([0.0, 0.0, h - params.hip_z], (n, 1))
    return TrotMotion(
        t=t,
        trot=TrotSpec("straight", 1e-3, 0.0, height_m=h, weight_n=params.robot_weight),
        trunk="fixed",
        left_limit=np.zeros(n, dtype=bool),
        trunk_position_m=position,
        trunk_velocity_m_s=np.zeros((n, 3)),
        trunk_acceleration_m_s2=np.zeros((n, 3)),
        feet=feet,
        hips_m={leg: params.hip_position(leg) for leg in LEG_NAMES},
    )


def whole_robot_static_forces(
    params: QuadrupedParameters | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """leg_pin's cylinder forces of the quadruped standing still on its four feet (stance points).

    The foot loads are the statically consistent ones: left and right feet alike (mirror symmetry),
    front and hind loads solved from the whole robot's balance (the free-flyer rows of
    :class:`~leg_pin.quadruped.dynamics.QuadrupedDynamics`: vertical force and pitch moment zero).
    The legs' own centres of mass lie off their hips, so front and hind loads differ from m g / 4.

    Args:
        params: Quadruped parameters, legs included (library default, when omitted: the packaged
            ``quadruped.yaml`` with the packaged leg; a robot of your own must be passed).

    Returns:
        (tau, loads): cylinder forces, (4, 3) [N] (legs in LEG_NAMES order; upper, lower, swing),
        and the vertical foot loads, (4,) [N].
    """
    params = params or load_quadruped_parameters()
    dynamics = QuadrupedDynamics(quadruped_from_parameters(params))
    front = np.array([leg[1] == "f" for leg in LEG_NAMES], dtype=float)
    quarter = params.robot_weight / 4
    trial = np.array(
        [np.full(4, quarter), np.full(4, quarter) + front, np.full(4, quarter) + (1 - front)]
    )
    wrench = dynamics.inverse_dynamics(_static_motion(params, trial)).base_wrench[
        :, [2, 4]
    ]  # force z, moment y
    slope = np.stack(
        [wrench[1] - wrench[0], wrench[2] - wrench[0]], axis=1
    )  # d W / d (front, hind load)
    front_load, hind_load = quarter + np.linalg.solve(slope, -wrench[0])
    loads = np.where(front > 0, front_load, hind_load)
    result = dynamics.inverse_dynamics(_static_motion(params, loads[None, :]))
    return result.tau[0], loads


@dataclass(frozen=True)
class StandResult:
    """The quadruped standing in MuJoCo (samples every SAMPLE_S over the hold).

    Attributes:
        t: Instants since the start of the hold, (N,) [s].
        trunk_height_m: Trunk-centre height, (N,) [m].
        contact_force_n: Ground force on each foot, (N, 4, 3) [N], world axes.
        tau: Servo forces, (N, 4, 3) [N] (legs in LEG_NAMES order; upper, lower, swing).
        static_tau: leg_pin's whole-robot static forces, (4, 3) [N].
        static_loads_n: The vertical foot loads behind them, (4,) [N].
        weight_n: m g of the MuJoCo model [N].
        settle_s: Settling time before the hold [s].
        wall_s: Wall-clock time of the simulation [s].
    """

    t: np.ndarray
    trunk_height_m: np.ndarray
    contact_force_n: np.ndarray
    tau: np.ndarray
    static_tau: np.ndarray
    static_loads_n: np.ndarray
    weight_n: float
    settle_s: float
    wall_s: float

    @property
    def height_change_m(self) -> float:
        """Largest minus smallest trunk height over the hold [m]."""
        return float(np.ptp(self.trunk_height_m))

    @property
    def vertical_force_error(self) -> float:
        """Largest |sum of vertical contact forces - m g| / m g over the hold."""
        total = self.contact_force_n[:, :, 2].sum(axis=1)
        return float(np.abs(total - self.weight_n).max() / self.weight_n)

    @property
    def cylinder_force_error(self) -> np.ndarray:
        """Per leg and cylinder, the hold's force error relative to the leg's largest force, (4, 3).

        Largest |tau_MuJoCo - tau_static| over the hold divided by the leg's largest |tau_static|
        (the swing cylinders carry ~0 N standing, so a per-cylinder ratio would divide by
        round-off).
        """
        scale = np.abs(self.static_tau).max(axis=1, keepdims=True)
        return np.abs(self.tau - self.static_tau).max(axis=0) / scale

    @property
    def meets_targets(self) -> bool:
        """Trunk height within 1 mm, contact forces within 0.5 % of m g, cylinders within 1 %."""
        height, force, cylinder = STAND_TARGETS
        return bool(
            self.height_change_m <= height
            and self.vertical_force_error <= force
            and self.cylinder_force_error.max() <= cylinder
        )


def simulate_stand(
    settle_s: float = 1.0,
    hold_s: float = 5.0,
    params: QuadrupedParameters | None = None,
    actuation: str = "ideal",
) -> StandResult:
    """Let the quadruped stand in MuJoCo: servos at the nominal stance, settle, then hold.

    Args:
        settle_s: Settling time before the recorded hold [s].
        hold_s: Recorded hold [s].
        params: Quadruped parameters, legs included (library default, when omitted: the packaged
            ``quadruped.yaml`` with the packaged leg; a robot of your own must be passed).
        actuation: ``"ideal"`` (the MJCF's position servos) or ``"hydraulic"`` (valve-driven
            cylinders holding the stance lengths, from rest pressures).

    Raises:
        SimulationError: The simulation diverged (non-finite state, loops open beyond 1 mm).
    """
    mujoco = import_mujoco()

    settle_s = check_span(settle_s, 0.0, MAX_SETTLE_S, "settling time settle_s", "s")
    hold_s = check_span(hold_s, 0.0, MAX_HOLD_S, "hold time hold_s", "s", lo_open=True)
    params = params or load_quadruped_parameters()
    robot = mujoco_from_parameters(
        params.leg,
        params,
        robot="quadruped",
        actuation="servo" if actuation == "ideal" else "force",
    )
    m, d = robot.model, robot.data
    mujoco.mj_resetData(m, d)
    q = MujocoQuadruped(robot, params.leg, actuation)
    d.ctrl[:] = 0.0  # ideal: force actuators off (their group is disabled too)
    d.ctrl[q.servo] = q.l_stance  # servo targets = the stance lengths
    still = np.zeros_like(q.l_stance)
    static_tau, static_loads = whole_robot_static_forces(params)
    if q.hydraulic is not None:  # impedance about the static forces, from rest pressures
        q.hydraulic.start(static_tau)
    began = time.perf_counter()
    per_sample = max(1, round(SAMPLE_S / m.opt.timestep))
    n_settle, n_hold = round(settle_s / SAMPLE_S), round(hold_s / SAMPLE_S) + 1
    for k in range(n_settle):
        q.follow(per_sample, q.l_stance, q.l_stance, still, static_tau)
        q.check(k * SAMPLE_S)
    heights, contacts, taus = [], [], []
    for k in range(n_hold):
        if k:
            q.follow(per_sample, q.l_stance, q.l_stance, still, static_tau)
        mujoco.mj_forward(m, d)
        q.check(settle_s + k * SAMPLE_S)
        heights.append(float(d.qpos[2]))
        contacts.append(q.contact_forces())
        taus.append(q.cylinder_forces())
    return StandResult(
        t=np.arange(n_hold) * SAMPLE_S,
        trunk_height_m=np.array(heights),
        contact_force_n=np.array(contacts),
        tau=np.array(taus),
        static_tau=static_tau,
        static_loads_n=static_loads,
        weight_n=q.weight_n,
        settle_s=settle_s,
        wall_s=time.perf_counter() - began,
    )
