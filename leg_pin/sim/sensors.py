"""The quadruped's sensors in MuJoCo: what the robot's controller reads when it reads its sensors.

:class:`SensorSuite` reads the MJCF's ``<sensor>`` block (``mjcf/quadruped.xml``) by name: the
trunk IMU on site ``trunk_imu`` (``trunk_framequat``, ``trunk_gyro``, ``trunk_accelerometer``), the
foot touch sensors (``<leg>_foot_touch``: the normal force on the foot sphere [N], a touch above
:attr:`~leg_pin.control.estimation.ImuNoise.touch_threshold_n`) and the cylinders' position and
rate sensors (``<leg>_cylinder_<upper|lower|swing>_jointpos`` / ``_jointvel``), and gives the
:class:`~leg_pin.control.estimation.SensorReading` of the state estimator
(:mod:`leg_pin.control.estimation`) with the noise, biases and latency of
:class:`~leg_pin.control.estimation.ImuNoise` (:class:`~leg_pin.control.estimation.NoisySensors`).

MuJoCo computes sensors inside ``mj_step`` only if ``mjDSBL_SENSOR`` is off, at the state a step
starts from (before it integrates). :meth:`SensorSuite.prepare`, called after the steps of a
control period, computes them for the state reached at less cost than sensors on every substep:
the acceleration stage's sensors (accelerometer, touch: ``mj_rnePostConstraint`` on the last
step's forces, the acceleration of the last step: what moved the velocity to the one read), then
the kinematics and the position and velocity stages' sensors at the new ``qpos`` / ``qvel``
(``mj_kinematics``, ``mj_comPos``, ``mj_sensorPos``, ``mj_comVel``, ``mj_sensorVel``). The next
``mj_step`` recomputes all of it, so the dynamics are unchanged (the tests check it).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from .._util.mujoco import import_mujoco
from ..control.estimation import ImuNoise, NoisySensors, SensorReading
from ..errors import LegPinValueError
from ..model.description import ACTUATED_JOINTS
from ..model.quadruped_description import LEG_NAMES

#: The IMU's site and its sensors (the velocimeter gives the accelerometer's period mean).
IMU_SITE = "trunk_imu"
IMU_SENSORS = ("trunk_framequat", "trunk_gyro", "trunk_accelerometer", "trunk_velocimeter")
#: What the accelerometer reports: ``"mean"``, the mean specific force over the control period
#: (what an IMU's averaging gives, from the velocimeter's change over the period); ``"sample"``,
#: MuJoCo's accelerometer, the specific force of the period's last step.
ACCELEROMETERS = ("mean", "sample")


def _sensor_rows(model: Any, name: str, dim: int) -> np.ndarray:
    """The ``sensordata`` rows of sensor ``name``, which must have ``dim`` numbers."""
    try:
        sensor = model.sensor(name)
    except KeyError:
        raise LegPinValueError(f"the model has no sensor {name!r}") from None
    if int(sensor.dim[0]) != dim:
        raise LegPinValueError(f"sensor {name!r}: {int(sensor.dim[0])} numbers, expected {dim}")
    return int(sensor.adr[0]) + np.arange(dim)


def _check_imu_site(model: Any) -> None:
    """Check that the IMU site sits at the trunk origin, along its axes (as the filter assumes)."""
    try:
        site = model.site(IMU_SITE)
    except KeyError:
        raise LegPinValueError(f"the model has no site {IMU_SITE!r} (the trunk IMU)") from None
    if int(site.bodyid[0]) != model.body("trunk").id:
        raise LegPinValueError(f"site {IMU_SITE!r} is not on the trunk body")
    offset = float(np.abs(site.pos).max())
    turn = float(np.abs(np.asarray(site.quat) - [1.0, 0.0, 0.0, 0.0]).max())
    if offset > 1e-9 or turn > 1e-9:
        raise LegPinValueError(
            f"site {IMU_SITE!r}: position {site.pos.tolist()} m, quaternion {site.quat.tolist()}: "
            "the IMU must sit at the trunk origin, along its axes (within 1e-9)"
        )


class SensorSuite:
    """The quadruped's sensors (see the module docstring).

    Args:
        model: The compiled quadruped, ``mujoco.MjModel`` (its ``<sensor>`` block as generated).
        noise: The sensors' :class:`~leg_pin.control.estimation.ImuNoise` (default: the defaults).
        seed: Seed of the noise and biases.
        accelerometer: One of :data:`ACCELEROMETERS`: ``"mean"`` (default), the mean specific
            force over the period since the last reading, R_mid^T ((R_k v_k - R_j v_j) / (t_k -
            t_j) - g) from the velocimeter at the IMU site (R_mid: the mean of the two rotations;
            the first reading: MuJoCo's accelerometer); ``"sample"``, MuJoCo's accelerometer alone.

    Attributes:
        model: The ``mujoco.MjModel``.
        noise: The :class:`~leg_pin.control.estimation.ImuNoise`.
        errors: The :class:`~leg_pin.control.estimation.NoisySensors` (the run's biases, the
            latency queue).
        accelerometer: As given.

    Raises:
        LegPinValueError: A sensor missing or of the wrong size, the IMU site not at the trunk
            origin, or an unknown accelerometer.
    """

    def __init__(
        self, model: Any, noise: ImuNoise | None = None, seed: int = 0, accelerometer: str = "mean"
    ) -> None:
        """Look every sensor up by name (see the class docstring)."""
        if accelerometer not in ACCELEROMETERS:
            raise LegPinValueError(
                f"accelerometer = {accelerometer!r}: must be one of {', '.join(ACCELEROMETERS)}"
            )
        self._mujoco = import_mujoco()
        self.model, self.accelerometer = model, accelerometer
        self.noise = noise or ImuNoise()
        self.errors = NoisySensors(self.noise, seed)
        _check_imu_site(model)
        self._quat, self._gyro, self._accel, self._velocity = (
            _sensor_rows(model, name, dim)
            for name, dim in zip(IMU_SENSORS, (4, 3, 3, 3), strict=True)
        )
        self._touch = np.concatenate(
            [_sensor_rows(model, f"{leg}_foot_touch", 1) for leg in LEG_NAMES]
        )
        cylinders = [[f"{leg}_{c}" for c in ACTUATED_JOINTS] for leg in LEG_NAMES]
        self._lengths, self._rates = (
            np.array([[_sensor_rows(model, f"{n}_{kind}", 1)[0] for n in row] for row in cylinders])
            for kind in ("jointpos", "jointvel")
        )
        #: Every row read, in one index, the noisy ones in the order of the noise draws
        #: (:class:`~leg_pin.control.estimation.NoisySensors`): gyro 0:3, accelerometer 3:6,
        #: velocimeter 6:9, lengths 9:21, rates 21:33, quaternion 33:37, touch 37:41.
        self._rows = np.concatenate(
            [self._gyro, self._accel, self._velocity, self._lengths.ravel(), self._rates.ravel()]
            + [self._quat, self._touch]
        )
        self._flag = int(self._mujoco.mjtDisableBit.mjDSBL_SENSOR)
        self._opt = model.opt
        mj = self._mujoco
        #: What :meth:`prepare` calls, in order (see the module docstring).
        self._stages = (
            mj.mj_sensorAcc, mj.mj_kinematics, mj.mj_comPos, mj.mj_sensorPos, mj.mj_comVel,
            mj.mj_sensorVel,
        )  # fmt: skip
        self._quat2mat = mj.mju_quat2Mat
        self._gravity = np.asarray(model.opt.gravity, dtype=float).copy()
        #: The last reading's instant [s], rotation, world velocity [m/s] and mean specific force.
        self._last: tuple[float, np.ndarray, np.ndarray, np.ndarray] | None = None

    def prepare(self, data: Any) -> None:
        """Compute the sensors for the state ``data`` has reached (after ``mj_step``).

        Acceleration-stage sensors of the last step, position and velocity ones at the current
        state (see the module docstring); ``mjDSBL_SENSOR`` is left as it was.

        Args:
            data: The ``mujoco.MjData``.
        """
        m, opt = self.model, self._opt
        flags = opt.disableflags
        opt.disableflags = flags & ~self._flag
        try:
            for stage in self._stages:
                stage(m, data)
        finally:
            opt.disableflags = flags

    def touch_forces_n(self, data: Any) -> np.ndarray:
        """The touch sensors' normal forces, (4,) [N] (as computed last)."""
        return data.sensordata[self._touch].copy()

    def _specific_force(self, t_s: float, rotation: np.ndarray, values: np.ndarray) -> np.ndarray:
        """The accelerometer's reading at ``t_s`` [s], trunk axes [m/s^2] (see the class).

        ``values``: the rows of ``_rows``. The reading kept for the next one is an array of its
        own (not a view of ``values``).
        """
        sample = values[3:6]
        if self.accelerometer == "sample":
            return sample
        velocity = rotation @ values[6:9]
        last = self._last
        if last is None:
            force = sample.copy()
        elif t_s <= last[0]:  # read again at the same instant: the same period's mean
            force = last[3]
        else:
            mean_acc = (velocity - last[2]) / (t_s - last[0])
            force = (0.5 * (rotation + last[1])).T @ (mean_acc - self._gravity)
        if last is None or t_s > last[0]:
            self._last = (t_s, rotation, velocity, force)
        return force

    def _values(self, data: Any, t_s: float) -> tuple[np.ndarray, np.ndarray]:
        """The rotation and the rows of ``_rows`` (a new array), the accelerometer's the reading's.

        The accelerometer's rows (3:6) hold what :meth:`_specific_force` gives.

        Args:
            data: The ``mujoco.MjData`` (its ``sensordata``).
            t_s: Instant of the reading [s].
        """
        values = data.sensordata[self._rows]
        flat = np.empty(9)
        self._quat2mat(flat, values[33:37])
        rotation = flat.reshape(3, 3)
        values[3:6] = self._specific_force(t_s, rotation, values)
        return rotation, values

    def exact(self, data: Any, t_s: float) -> SensorReading:
        """The sensors' values as computed last, no noise, no latency.

        With the ``"mean"`` accelerometer, call it once per control step, in order (its period
        runs from the last call).

        Args:
            data: The ``mujoco.MjData`` (its ``sensordata``).
            t_s: Instant of the reading [s].
        """
        rotation, values = self._values(data, t_s)
        return SensorReading(
            t_s=t_s,
            rotation=rotation,
            gyro_rad_s=values[0:3],
            accel_m_s2=values[3:6],
            lengths_m=values[9:21].reshape(4, 3),
            rates_m_s=values[21:33].reshape(4, 3),
            touch=values[37:41] > self.noise.touch_threshold_n,
        )

    def read(self, data: Any, t_s: float, *, compute: bool = True) -> SensorReading:
        """What the controller reads at ``t_s``: the sensors with their noise, biases and latency.

        The noise of :meth:`exact`'s reading at ``t_s`` (``errors``), with no reading of the exact
        values in between.

        Args:
            data: The ``mujoco.MjData``.
            t_s: Instant of the control step [s].
            compute: Call :meth:`prepare` first (False: the caller has computed the sensors, e.g.
                with sensors on in its last ``mj_step``).
        """
        if compute:
            self.prepare(data)
        rotation, values = self._values(data, t_s)
        touch = values[37:41] > self.noise.touch_threshold_n
        return self.errors.read_values(t_s, rotation, values, touch)


def measure_sensor_costs_us(model: str = "fast", control_steps: int = 300) -> dict[str, float]:
    """The sensors' cost per 1 ms control step on the quadruped standing on its servos [us].

    Each median over ``control_steps`` steps: ``"steps"``, the control period's MuJoCo steps with
    sensors off (``mjDSBL_SENSOR``, as the walk runs); ``"steps_sensors_on"``, the same with
    MuJoCo computing every sensor in every step; ``"prepare"``, :meth:`SensorSuite.prepare` after
    the steps; ``"read"``, :meth:`SensorSuite.read` without it (noise, biases, latency).

    Args:
        model: The quadruped's MuJoCo model, ``"precise"`` (5e-5 s steps, 20 per control step) or
            ``"fast"`` (1 ms) or ``"learning"`` (2 ms: one step per control step).
        control_steps: Control steps timed per quantity, >= 1.

    Raises:
        LegPinValueError: An unknown model or a count below 1.
    """
    from ..loaders.mujoco import mujoco_from_parameters

    if not (isinstance(control_steps, int) and control_steps >= 1):
        raise LegPinValueError(f"control_steps = {control_steps!r}: must be an integer >= 1")
    mujoco = import_mujoco()
    robot = mujoco_from_parameters(None, None, "quadruped", actuation="servo", model=model)
    m, d = robot.model, robot.data
    flag = int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
    mujoco.mj_resetDataKeyframe(m, d, m.key("stance").id)
    mujoco.mj_forward(m, d)
    suite = SensorSuite(m)
    substeps = max(1, round(1e-3 / m.opt.timestep))
    times: dict[str, list[float]] = {
        k: [] for k in ("steps", "steps_sensors_on", "prepare", "read")
    }
    for i in range(2 * control_steps):
        on = i % 2 == 1
        m.opt.disableflags = m.opt.disableflags & ~flag if on else m.opt.disableflags | flag
        tic = time.perf_counter()
        mujoco.mj_step(m, d, nstep=substeps)
        times["steps_sensors_on" if on else "steps"].append(time.perf_counter() - tic)
        m.opt.disableflags |= flag
        tic = time.perf_counter()
        suite.prepare(d)
        times["prepare"].append(time.perf_counter() - tic)
        tic = time.perf_counter()
        suite.read(d, i * 1e-3, compute=False)
        times["read"].append(time.perf_counter() - tic)
    return {k: float(np.median(v)) * 1e6 for k, v in times.items()}
