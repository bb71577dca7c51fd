"""The MuJoCo virtual prototype of the leg (registry name ``"mujoco"``).

The paper's ADAMS check redone.

The leg of ``mjcf/hybrid_leg.xml`` (hip fixed, loops as site connects) is simulated forward in
time. Its three cylinders are **position-servoed** along the gait's cylinder lengths by the MJCF's
``*_servo`` actuators (kp = :data:`~leg_pin.model.mjcf.SERVO_KP_N_PER_M` = 1e9 N/m, kv =
:data:`~leg_pin.model.mjcf.SERVO_KV_N_S_PER_M` = 1e6 N s/m, target velocity fed through the control
so the damping acts on the tracking error only); the force actuators stay at zero and no force from
leg_pin's dynamics models is fed forward: the recorded cylinder forces are the servo forces MuJoCo
needs to make the leg follow the path. The stance load is an external force on the foot body (at
the foot point I, its centre of mass).

Set-up (documented numbers, see :mod:`leg_pin.model.mjcf`): timestep <=
:data:`~leg_pin.model.mjcf.TIMESTEP_S` = 5e-5 s (each sample interval split into equal steps no
longer than that), semi-implicit Euler, Newton solver at
tolerance 1e-12, loop ``solref`` = (1e-4 s, 1) (two timesteps), ``solimp`` d = 0.9999. Targets
between samples: cubic Hermite interpolation of the foot path (p, v), then the analytic inverse
kinematics. The initial state is the closed configuration of the first sample with its joint
velocities. With ``settle_cycles`` = 1 (default) a periodic sample sequence (one full gait cycle) is
run once to settle the servos before the recorded pass.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..._util.mujoco import import_mujoco
from ..._util.samples import sample_array
from ...errors import DynamicsModelError, SimulationError
from ...loaders.mujoco import MujocoRobot, mujoco_from_parameters
from ...model.description import ACTUATED_JOINTS, joint_values
from ...model.kinematics import inverse_kinematics
from ...model.mjcf import TIMESTEP_S
from ...model.params import LegParameters, resolve_parameters
from ..base import DynamicsResult

#: Largest loop gap tolerated during a simulation before it is declared diverged [m].
MAX_LOOP_GAP_M = 1e-3
#: Most MuJoCo steps one simulation may take, settling included (about 80 s of simulated leg time at
#: the default step, a few minutes of wall time): every accepted input finishes in bounded time.
MAX_STEPS = 1_600_000
#: Tolerance of the periodicity check of a sample sequence (p and v, first vs last sample).
PERIODIC_ATOL = 1e-9


@dataclass(frozen=True)
class SimulationResult:
    """What the MuJoCo simulation recorded at the sample instants (hip frame, SI units).

    Attributes:
        t: Sample instants, (N,) [s].
        p: Simulated foot position, (N, 3) [m].
        v: Simulated foot velocity, (N, 3) [m/s].
        a: Simulated foot acceleration, (N, 3) [m/s^2].
        tau: Servo forces (upper, lower, swing), (N, 3) [N].
        lengths: Simulated cylinder lengths, (N, 3) [m].
        ldot: Simulated cylinder rates, (N, 3) [m/s].
        lddot: Simulated cylinder accelerations, (N, 3) [m/s^2].
        target_lengths: Servo targets at the samples, (N, 3) [m].
        loop_gap_m: Largest loop gap at each sample, (N,) [m].
        timestep_s: Largest simulation step used [s].
        settle_cycles: Passes of the sample sequence run before the recorded one.
        steps: Simulation steps taken in all (settling included).
        wall_s: Wall-clock time of the simulation [s].
    """

    t: np.ndarray
    p: np.ndarray
    v: np.ndarray
    a: np.ndarray
    tau: np.ndarray
    lengths: np.ndarray
    ldot: np.ndarray
    lddot: np.ndarray
    target_lengths: np.ndarray
    loop_gap_m: np.ndarray
    timestep_s: float
    settle_cycles: int
    steps: int
    wall_s: float


def path_error(result: SimulationResult, p: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Distance between the simulated and the commanded foot position at each sample, (N,) [m]."""
    return np.linalg.norm(result.p - np.asarray(p, dtype=float), axis=1)


def _hermite(t: np.ndarray, p: np.ndarray, v: np.ndarray, tq: np.ndarray) -> np.ndarray:
    """Cubic Hermite interpolation of positions p with slopes v at instants tq, (M, 3) [m]."""
    k = np.clip(np.searchsorted(t, tq, side="right") - 1, 0, len(t) - 2)
    h = (t[k + 1] - t[k])[:, None]
    s = ((tq - t[k]) / (t[k + 1] - t[k]))[:, None]
    h00, h10, h01, h11 = (
        2 * s**3 - 3 * s**2 + 1,
        s**3 - 2 * s**2 + s,
        -2 * s**3 + 3 * s**2,
        s**3 - s**2,
    )
    return h00 * p[k] + h10 * h * v[k] + h01 * p[k + 1] + h11 * h * v[k + 1]


def _as_samples(name: str, value: npt.ArrayLike, n: int) -> npt.NDArray[np.float64]:
    """A finite (n, 3) sample array, else a model error.

    See :func:`leg_pin._util.samples.sample_array`.
    """
    return sample_array(value, 3, name, n, error=DynamicsModelError)


@dataclass(frozen=True)
class _ServoPlan:
    """The sub-step grid of a simulation and the servo controls on it (internal).

    Attributes: t: sample instants (N,) [s]; counts: steps per interval (N - 1,); step_s: the
    steps (S,) [s]; lengths_m: target cylinder lengths on the grid (S + 1, 3) [m]; ctrl: servo
    controls on the grid (S + 1, 3) [m]; sample_step: grid index of each sample (N,); rates_m_s:
    target cylinder rates on the grid (S + 1, 3) [m/s].
    """

    t: npt.NDArray[np.float64]
    counts: npt.NDArray[np.int_]
    step_s: npt.NDArray[np.float64]
    lengths_m: npt.NDArray[np.float64]
    ctrl: npt.NDArray[np.float64]
    sample_step: npt.NDArray[np.int_]
    rates_m_s: npt.NDArray[np.float64]


class MujocoModel:
    """MuJoCo virtual prototype behind the :class:`~leg_pin.dynamics.base.DynamicsModel` interface.

    Args:
        params: Leg parameters (``None``: the packaged ones); the MJCF is generated in memory from
            them.
        settle_cycles: Passes of a periodic sample sequence run before the recorded one.
        max_timestep_s: Largest simulation step [s].
        actuation: ``"ideal"``: the MJCF's stiff position servos; ``"hydraulic"``: each cylinder
            a valve-controlled position loop (:class:`~leg_pin.hydraulics.PositionLoop`) driving
            the actuator model of the parameters' ``hydraulics`` section, its force applied
            through the force actuators at every step.
    """

    name = "mujoco"

    def __init__(
        self,
        params: LegParameters | None = None,
        settle_cycles: int = 1,
        max_timestep_s: float = TIMESTEP_S,
        actuation: str = "ideal",
    ) -> None:
        """Build the MuJoCo model of the leg (see the class for the arguments).

        Raises:
            DynamicsModelError: A negative or non-integer ``settle_cycles``, a bad timestep or an
                unknown actuation.
        """
        if not (isinstance(settle_cycles, int) and settle_cycles >= 0):
            raise DynamicsModelError(
                f"settle_cycles must be an integer >= 0, got {settle_cycles!r}"
            )
        if not (math.isfinite(max_timestep_s) and 0.0 < max_timestep_s <= 1e-3):
            raise DynamicsModelError(
                f"max_timestep_s = {max_timestep_s!r} breaks the limit 0 < max_timestep_s <= 1e-3 s"
            )
        if actuation not in ("ideal", "hydraulic"):
            raise DynamicsModelError(f"actuation = {actuation!r}: must be one of ideal, hydraulic")
        self.params = resolve_parameters(params)
        self.settle_cycles = settle_cycles
        self.max_timestep_s = float(max_timestep_s)
        self.actuation = actuation
        self.robot: MujocoRobot = mujoco_from_parameters(
            self.params, actuation="servo" if actuation == "ideal" else "force"
        )

    # ------------------------------------------------------------------ set-up
    def _indices(self) -> tuple[npt.NDArray[np.int_], npt.NDArray[np.int_], npt.NDArray[np.int_]]:
        """(acting actuator ids, qpos addresses, dof addresses) of the three cylinders."""
        m = self.robot.model
        kind = "servo" if self.actuation == "ideal" else "force"
        servo = np.array([m.actuator(f"{name}_{kind}").id for name in ACTUATED_JOINTS])
        qadr = np.array([m.joint(name).qposadr[0] for name in ACTUATED_JOINTS])
        dadr = np.array([m.joint(name).dofadr[0] for name in ACTUATED_JOINTS])
        return servo, qadr, dadr

    def _joint_state(self, p0: np.ndarray, v0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Qpos of the closed configuration at foot p0 and qvel of the foot velocity v0.

        The qvel is a central difference.
        """
        m = self.robot.model
        h = 1e-6  # [s]
        feet = np.stack([p0, p0 + h * v0, p0 - h * v0])
        values = joint_values(inverse_kinematics(feet, self.params), self.params)
        qpos, qvel = m.qpos0.copy(), np.zeros(m.nv)
        for name, value in values.items():
            joint = m.joint(name)
            qpos[joint.qposadr[0]] = value[0]
            delta = (
                (value[1] - value[2] + np.pi) % (2 * np.pi) - np.pi
                if joint.type[0] == 3
                else value[1] - value[2]
            )
            qvel[joint.dofadr[0]] = delta / (2 * h)
        return qpos, qvel

    def _gap(self) -> float:
        """Largest loop gap at the positions of the last kinematics pass [m]."""
        m, d = self.robot.model, self.robot.data
        return float(
            np.linalg.norm(d.site_xpos[m.eq_obj1id] - d.site_xpos[m.eq_obj2id], axis=1).max()
        )

    def _check(self, t_s: float, record: bool, servo: np.ndarray) -> None:
        """Raise :class:`SimulationError` if the simulation is no longer trustworthy.

        That is: the state is not finite, a loop has opened beyond its limit, or a servo force has
        reached the cylinder's hydraulic limit (a servo chattering at its limit is unstable).
        """
        mujoco = import_mujoco()

        m, d = self.robot.model, self.robot.data
        phase = "" if record else " of the settling cycle"
        worst = self._gap()
        bad = d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > 0
        if bad or not (
            np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all() and worst <= MAX_LOOP_GAP_M
        ):
            raise SimulationError(
                f"MuJoCo simulation diverged by t = {t_s:.6g} s{phase}: "
                f"largest loop gap {worst:.3e} m (limit {MAX_LOOP_GAP_M:g} m), "
                f"MuJoCo's bad-acceleration warning {'on' if bad else 'off'}"
            )
        if self.actuation == "hydraulic":
            return  # the pressures, bounded by cavitation and relief, bound the force
        forces, limits = d.actuator_force[servo], m.actuator_forcerange[servo]
        at_limit = (forces <= limits[:, 0] * (1 - 1e-9)) | (forces >= limits[:, 1] * (1 - 1e-9))
        if at_limit.any():
            j = int(np.flatnonzero(at_limit)[0])
            raise SimulationError(
                f"MuJoCo simulation: the {ACTUATED_JOINTS[j]} servo force {forces[j]:.1f} N "
                f"reached the hydraulic limit [{limits[j, 0]:.1f}, {limits[j, 1]:.1f}] N "
                f"by t = {t_s:.6g} s{phase} (unstable servo at "
                f"this timestep, or a gait the cylinder cannot drive)"
            )

    # ------------------------------------------------------------------ simulation
    def simulate(
        self,
        t: npt.ArrayLike,
        p: npt.ArrayLike,
        v: npt.ArrayLike,
        f_ground: npt.ArrayLike | None = None,
    ) -> SimulationResult:
        """Servo the cylinders along the foot path (t, p, v) with the ground force, record the leg.

        Args:
            t: Sample instants, (N,) [s], strictly increasing, N >= 2.
            p: Foot positions in the hip frame, (N, 3) [m].
            v: Foot velocities, (N, 3) [m/s].
            f_ground: Force of the ground on the foot, (N, 3) [N] (``None``: zero), held over each
                interval.

        Returns:
            The :class:`SimulationResult` of the recorded pass.

        Raises:
            WorkspaceError: A sample (or an interpolated target) leaves the workspace or the
                strokes.
            DynamicsModelError: Bad shapes or times, or settling asked for a non-periodic sequence.
            SimulationError: The simulation diverged (non-finite state, a loop open beyond 1 mm).
        """
        t_s, p_m, v_m_s, f_n = self._checked_inputs(t, p, v, f_ground)
        plan = self._servo_plan(t_s, p_m, v_m_s)
        began = time.perf_counter()
        rec, gap, total = self._run(plan, p_m[0], v_m_s[0], f_n)
        if not np.isfinite(rec["tau"]).all():
            raise SimulationError("MuJoCo simulation produced non-finite servo forces")
        return SimulationResult(
            t=t_s.copy(),
            **rec,
            target_lengths=plan.lengths_m[plan.sample_step],
            loop_gap_m=gap,
            timestep_s=float(plan.step_s.max()),
            settle_cycles=self.settle_cycles,
            steps=total,
            wall_s=time.perf_counter() - began,
        )

    def _checked_inputs(
        self, t: npt.ArrayLike, p: npt.ArrayLike, v: npt.ArrayLike, f_ground: npt.ArrayLike | None
    ) -> tuple[
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
    ]:
        """The arguments of :meth:`simulate` as checked arrays.

        t (N,) [s], p, v, f (N, 3) [m, m/s, N].
        """
        t_s = np.asarray(t, dtype=float)
        if t_s.ndim != 1 or t_s.size < 2 or not np.isfinite(t_s).all() or (np.diff(t_s) <= 0).any():
            raise DynamicsModelError(
                "t: the MuJoCo model needs >= 2 finite, strictly increasing sample instants [s]"
            )
        n = t_s.size
        p_m, v_m_s = _as_samples("p", p, n), _as_samples("v", v, n)
        f_n = np.zeros((n, 3)) if f_ground is None else _as_samples("f_ground", f_ground, n)
        inverse_kinematics(
            p_m, self.params
        )  # WorkspaceError names the first sample outside the workspace
        dp, dv = np.abs(p_m[-1] - p_m[0]).max(), np.abs(v_m_s[-1] - v_m_s[0]).max()
        if self.settle_cycles and not (dp <= PERIODIC_ATOL and dv <= PERIODIC_ATOL):
            raise DynamicsModelError(
                "settling needs a periodic sample sequence (one full gait cycle: "
                f"first and last sample equal in p and v within {PERIODIC_ATOL:g}); "
                f"got |dp| = {dp:.3e} m, |dv| = {dv:.3e} m/s: use settle_cycles=0"
            )
        return t_s, p_m, v_m_s, f_n

    def _servo_plan(
        self, t: npt.NDArray[np.float64], p: npt.NDArray[np.float64], v: npt.NDArray[np.float64]
    ) -> _ServoPlan:
        """The sub-step grid and the servo controls on it.

        Each interval is split into equal steps <= max_timestep_s.
        """
        m = self.robot.model
        servo, _, dadr = self._indices()
        kp, kv = m.actuator_gainprm[servo, 0], m.dof_damping[dadr] - m.actuator_biasprm[servo, 2]
        counts = np.ceil(np.diff(t) / self.max_timestep_s - 1e-9).astype(int)
        steps = int(counts.sum()) * (1 + self.settle_cycles)
        if steps > MAX_STEPS:
            raise DynamicsModelError(
                f"simulating t = {t[0]:g}..{t[-1]:g} s at steps of at most "
                f"{self.max_timestep_s:g} s takes {steps} MuJoCo steps (settling included), "
                f"more than the limit MAX_STEPS = {MAX_STEPS} "
                f"({MAX_STEPS * self.max_timestep_s:g} s of simulated time)"
            )
        steps_h = np.repeat(np.diff(t) / counts, counts)
        start = np.repeat(np.arange(t.size - 1), counts)
        offset = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
        tq = np.append(t[start] + offset * steps_h, t[-1])
        lengths_q = inverse_kinematics(_hermite(t, p, v, tq), self.params).lengths
        ldot_q = np.gradient(lengths_q, tq, axis=0, edge_order=2)
        ctrl_q = lengths_q + (kv / kp) * ldot_q
        sample_step = np.append(
            np.cumsum(counts) - counts, counts.sum()
        )  # grid index of each sample
        return _ServoPlan(t, counts, steps_h, lengths_q, ctrl_q, sample_step, ldot_q)

    def _run(
        self,
        plan: _ServoPlan,
        p0: npt.NDArray[np.float64],
        v0: npt.NDArray[np.float64],
        f: npt.NDArray[np.float64],
    ) -> tuple[dict[str, npt.NDArray[np.float64]], npt.NDArray[np.float64], int]:
        """Step MuJoCo along the plan (settling cycles, then the recorded pass).

        Returns:
            The recorded arrays (p, v, a, tau, lengths, ldot, lddot; each (N, 3)), the loop gap per
            sample (N,) [m] and the number of steps taken.
        """
        mujoco = import_mujoco()
        m, d = self.robot.model, self.robot.data
        servo, qadr, dadr = self._indices()
        foot_body = m.body("foot").id
        t, counts, n = plan.t, plan.counts, plan.t.size
        mujoco.mj_resetData(m, d)
        d.qpos[:], d.qvel[:] = self._joint_state(p0, v0)
        d.ctrl[:] = 0.0  # ideal: the force actuators stay at zero, the servos alone carry the leg
        drive = None
        if self.actuation == "hydraulic":
            from .hydraulic_servo import HydraulicServo

            drive = HydraulicServo(self.params, m, d, servo, qadr, dadr)
        rec = {k: np.empty((n, 3)) for k in ("p", "v", "a", "tau", "lengths", "ldot", "lddot")}
        gap = np.empty(n)
        total = 0
        for cycle in range(self.settle_cycles + 1):
            record = cycle == self.settle_cycles
            for k in range(n):
                g = plan.sample_step[k]
                d.ctrl[servo] = plan.ctrl[g] if drive is None else drive.force_n()
                d.xfrc_applied[foot_body, :3] = f[k]
                if record:
                    mujoco.mj_forward(m, d)
                self._check(t[k], record, servo)
                if record:
                    rec["p"][k] = d.sensor("foot_pos").data
                    rec["v"][k] = d.sensor("foot_vel").data
                    # framelinacc reads the acceleration relative to a frame falling freely (gravity
                    # included)
                    rec["a"][k] = d.sensor("foot_acc").data + m.opt.gravity
                    rec["tau"][k] = d.actuator_force[servo] + d.qfrc_damper[dadr]
                    rec["lengths"][k] = d.qpos[qadr]
                    rec["ldot"][k] = d.qvel[dadr]
                    rec["lddot"][k] = d.qacc[dadr]
                    gap[k] = self._gap()
                if k == n - 1:
                    break
                for j in range(counts[k]):
                    m.opt.timestep = plan.step_s[g + j]
                    if drive is None:
                        d.ctrl[servo] = plan.ctrl[g + j]
                        mujoco.mj_step(m, d)
                    else:
                        drive.step(mujoco, plan.lengths_m[g + j + 1], plan.rates_m_s[g + j + 1])
                total += counts[k]
        return rec, gap, total

    def inverse_dynamics(
        self,
        p: npt.ArrayLike,
        v: npt.ArrayLike,
        a: npt.ArrayLike,
        f_ground: npt.ArrayLike | None = None,
        *,
        t: npt.ArrayLike | None = None,
    ) -> DynamicsResult:
        """Cylinder forces along a foot motion, measured in the MuJoCo simulation (servo forces).

        Args:
            p: Foot positions, (N, 3) [m], hip frame.
            v: Foot velocities, (N, 3) [m/s].
            a: Foot accelerations, (N, 3) [m/s^2] (only checked: the servos follow p and v).
            f_ground: Force of the ground on the foot, (N, 3) [N] (``None``: zero).
            t: Sample instants, (N,) [s]: required (the model simulates in time).

        Returns:
            The :class:`~leg_pin.dynamics.base.DynamicsResult`; ``details`` is the
            :class:`SimulationResult`.

        Raises:
            DynamicsModelError: ``t`` missing; see :meth:`simulate` for the others.
        """
        if t is None:
            raise DynamicsModelError(
                "the mujoco model simulates in time: pass the sample instants t [s]"
            )
        n = np.asarray(t).size
        _as_samples("a", a, n)
        result = self.simulate(t, p, v, f_ground)
        return DynamicsResult(
            self.name, result.tau, result.lengths, result.ldot, result.lddot, result
        )
