"""The trunk's state from the robot's sensors: an IMU, the cylinders' position sensors, foot touch.

No MuJoCo here (:mod:`leg_pin.sim.sensors` reads the simulated sensors).

Sensors (:class:`SensorReading`, errors :class:`ImuNoise`, applied by :class:`NoisySensors`): the
trunk IMU's orientation (its own attitude filter: world-from-trunk rotation), gyroscope (angular
velocity, trunk axes) and accelerometer (specific force a - g, trunk axes: +9.81 m/s^2 up at rest,
the mean over the sample period ending at the reading, as an IMU's averaged output), the twelve
cylinder lengths and rates, one touch flag per foot. Each with white noise, the IMU with a constant
bias per run, all delivered ``latency_s`` late. The defaults are typical of tactical-grade MEMS
IMUs (docs/estimation.md gives the figures and the datasheet class they stand for).

Estimator (:class:`StateEstimator`): the linear Kalman filter of MIT Cheetah 3 (Bledt et al. 2018,
after Bloesch et al. 2013), orientation and angular velocity taken from the IMU as they are. State,
world axes, 18 numbers: x = [p (trunk origin, where the IMU sits), v (its velocity), s_1..s_4 (the
four feet)].

* Process, every dt: p += v dt + u dt^2 / 2, v += u dt, u = R a_meas + g (R: the mean of the
  reading's rotation and the last one's, a_meas being the period's mean); a stance foot rolls
  (below) and may slip (a random walk of ``slip_m_s``); a swing foot is not estimated.
* Measurements of each foot in contact: its point, s_i - p = R r_i (r_i = hip_i + foot_i, the
  forward kinematics of its lengths), and the leg odometry, v = s_dot_i - R (r_dot_i + omega x r_i)
  (r_dot_i = J_i l_dot_i, the foot Jacobian at the measured point). A swing foot's rows are left
  out, and a foot whose contact is new is re-initialised at its kinematic point p + R r_i (with p's
  covariance). Feet that have just touched down are trusted gradually (``settle_s``).
* The feet roll: the foot sphere turns with its leg's axis (it slides in a collar hinged at the
  pantograph's centre G = I / 2, so it points from the hip pivot O to the foot I), and rolling on
  level ground its centre moves at s_dot_i = omega_f x (radius e_z), omega_f = R (omega + r_leg x
  r_dot_leg / |r_leg|^2) (r_leg: the foot from its hip). At 0.6 m/s that is 25 mm/s: without it
  the odometry measured a MuJoCo walk 4 % slow.
* No absolute measurement: the terrain is unknown, so the position (the height too) is relative to
  where the feet stood at :meth:`StateEstimator.reset`; it drifts slowly, a little at each
  touchdown.

Covariances (per axis, :class:`EstimatorSettings`): process noise of v per step (sigma_a^2 + g^2
sigma_att^2 + sigma_acc^2) dt^2, of a stance foot (slip dt)^2; measurement noise of a foot point
R J sigma_l^2 J^T R^T + (sigma_kin^2 + sigma_att^2 |r|^2) I, of the odometry R J sigma_ldot^2 J^T
R^T + (sigma_odo^2 + sigma_g^2 |r|^2 + sigma_att^2 |r_dot + omega x r|^2) I, with the noise figures
of :class:`ImuNoise` and the model errors of :class:`EstimatorSettings`.

One update costs some 20 us (:func:`measure_estimator_update_us`): the filter is compiled with
numba (numpy's per-call overhead made the same filter cost over 100 us).
"""

from __future__ import annotations

import functools
import math
import time
import types
from collections import deque
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from ..errors import LegPinValueError
from ..model.mjcf import FOOT_RADIUS_M
from ..model.quadruped_description import LEG_NAMES, QuadrupedParameters
from .controller import Measurement
from .leg_maps import SIGNS, LegMaps


@dataclass(frozen=True)
class ImuNoise:
    """The errors of the robot's sensors.

    White noise is given as a standard deviation per sample at the 1 kHz control rate (a noise
    density N [unit/sqrt(Hz)] is N sqrt(1000 Hz) per sample); biases as the standard deviation of a
    constant drawn once per run, per axis. Defaults: typical of tactical-grade MEMS IMUs and of
    magnetostrictive cylinder position sensors (docs/estimation.md).

    Attributes:
        accel_noise_m_s2: Accelerometer white noise per sample [m/s^2] (0.02: 0.63 mm/s/sqrt(s),
            a velocity random walk of 0.038 m/s/sqrt(h)).
        accel_bias_m_s2: Accelerometer bias, constant per run [m/s^2] (0.01: about 1 mg).
        gyro_noise_rad_s: Gyroscope white noise per sample [rad/s] (1.4e-3: an angle random walk of
            0.15 deg/sqrt(h)).
        gyro_bias_rad_s: Gyroscope bias, constant per run [rad/s] (1e-4: about 20 deg/h).
        attitude_noise_rad: White noise of the reported orientation, per axis and sample [rad].
        tilt_bias_rad: Roll and pitch error of the IMU's attitude filter, constant per run [rad]
            (1.7e-3: 0.1 deg).
        yaw_bias_rad: Heading error, constant per run (a slowly drifting yaw) [rad].
        length_noise_m: Cylinder position sensor white noise per sample [m].
        rate_noise_m_s: Cylinder rate white noise per sample [m/s].
        touch_threshold_n: A foot touches when its touch sensor reads more than this [N].
        latency_s: Every reading is delivered this long after it was taken [s], in [0, 1].
    """

    accel_noise_m_s2: float = 0.02
    accel_bias_m_s2: float = 0.01
    gyro_noise_rad_s: float = 1.4e-3
    gyro_bias_rad_s: float = 1.0e-4
    attitude_noise_rad: float = 1.7e-4
    tilt_bias_rad: float = 1.7e-3
    yaw_bias_rad: float = 8.7e-3
    length_noise_m: float = 1.0e-5
    rate_noise_m_s: float = 1.0e-3
    touch_threshold_n: float = 20.0
    latency_s: float = 1.0e-3

    def __post_init__(self) -> None:
        """Check every field.

        Raises:
            LegPinValueError: A field that is not a finite number >= 0, or a latency above 1 s.
        """
        _check_fields(self, "ImuNoise")
        if self.latency_s > 1.0:
            raise LegPinValueError(f"ImuNoise.latency_s = {self.latency_s!r}: must be <= 1 s")

    @classmethod
    def none(cls, latency_s: float = 0.0) -> ImuNoise:
        """Perfect sensors: no noise, no bias; the default touch threshold.

        Args:
            latency_s: The latency kept [s] (default none).
        """
        zero = {
            f.name: 0.0 for f in fields(cls) if f.name not in ("touch_threshold_n", "latency_s")
        }
        return cls(**zero, latency_s=latency_s)


@dataclass(frozen=True)
class EstimatorSettings:
    """The filter's model errors and start (standard deviations per axis).

    Attributes:
        kinematics_m: Error of a foot point from the leg model (leg compliance, the contact's give)
            [m].
        odometry_m_s: Error of a foot's leg-odometry velocity beyond its sensors' [m/s].
        slip_m_s: Random-walk rate of a stance foot's point (slip) [m/s].
        settle_s: A touchdown's foot is trusted gradually over this time: its odometry covariance
            divided by t / settle_s, its slip rate multiplied by settle_s / t [s] (0: at once).
        initial_velocity_m_s: Uncertainty of the velocity given to :meth:`StateEstimator.reset`
            [m/s].
        accel_m_s2: Process noise of the velocity beyond the accelerometer's white noise (its
            bias, unmodelled) [m/s^2].
        foot_radius_m: Radius of the foot spheres [m]: a stance foot rolls (it turns with its
            leg's axis, hip to foot), its centre moving at omega_foot x (radius e_z) on level
            ground (0: a point foot).
    """

    kinematics_m: float = 5.0e-4
    odometry_m_s: float = 0.02
    slip_m_s: float = 0.01
    settle_s: float = 0.02
    initial_velocity_m_s: float = 0.05
    accel_m_s2: float = 0.05
    foot_radius_m: float = FOOT_RADIUS_M

    def __post_init__(self) -> None:
        """Check every field.

        Raises:
            LegPinValueError: A field that is not a finite number >= 0.
        """
        _check_fields(self, "EstimatorSettings")


def _check_fields(obj: object, name: str) -> None:
    """Every field of the dataclass ``obj`` a finite number >= 0, or a LegPinValueError."""
    for f in fields(obj):  # type: ignore[arg-type]
        value = getattr(obj, f.name)
        ok = isinstance(value, int | float) and not isinstance(value, bool)
        if not (ok and math.isfinite(value) and value >= 0.0):
            raise LegPinValueError(f"{name}.{f.name} = {value!r}: must be a finite number >= 0")


@dataclass(frozen=True)
class SensorReading:
    """What the sensors deliver at one control step.

    Attributes:
        t_s: Instant it is delivered [s] (the controller's clock).
        rotation: World-from-trunk rotation as the IMU reports it, (3, 3).
        gyro_rad_s: Angular velocity, trunk axes, (3,) [rad/s].
        accel_m_s2: Specific force a - g, trunk axes, (3,) [m/s^2] (+9.81 up at rest), the mean
            over the sample period ending at ``sampled_s``.
        lengths_m: Cylinder lengths, (4, 3) [m] (legs in LEG_NAMES order; upper, lower, swing).
        rates_m_s: Cylinder rates, (4, 3) [m/s].
        touch: Whether each foot touches, (4,) bool.
        sampled_s: Instant the sensors sampled it [s] (None: ``t_s``).
    """

    t_s: float
    rotation: np.ndarray
    gyro_rad_s: np.ndarray
    accel_m_s2: np.ndarray
    lengths_m: np.ndarray
    rates_m_s: np.ndarray
    touch: np.ndarray
    sampled_s: float | None = None

    @property
    def sample_time_s(self) -> float:
        """Instant the sensors sampled the reading [s]."""
        return self.t_s if self.sampled_s is None else self.sampled_s


#: The array fields of a reading and their shapes.
_SHAPES = {
    "rotation": (3, 3),
    "gyro_rad_s": (3,),
    "accel_m_s2": (3,),
    "lengths_m": (4, 3),
    "rates_m_s": (4, 3),
    "touch": (4,),
}


def check_shapes(reading: SensorReading) -> None:
    """Check the shapes of a reading's arrays.

    Args:
        reading: The :class:`SensorReading`.

    Raises:
        LegPinValueError: A field of the wrong shape (named).
    """
    for name, shape in _SHAPES.items():
        value = getattr(reading, name)
        if getattr(value, "shape", None) != shape and np.shape(value) != shape:
            raise LegPinValueError(
                f"SensorReading.{name}: shape {np.shape(value)}, expected {shape}"
            )


def check_reading(reading: SensorReading) -> None:
    """Check a reading's shapes and values.

    Args:
        reading: The :class:`SensorReading`.

    Raises:
        LegPinValueError: A field of the wrong shape or with a value that is not finite (named).
    """
    check_shapes(reading)
    for name in ("t_s", *_SHAPES):
        try:
            value = np.asarray(getattr(reading, name), dtype=float)
        except (TypeError, ValueError):
            raise LegPinValueError(f"SensorReading.{name}: not numbers") from None
        if not np.isfinite(value).all():
            raise LegPinValueError(f"SensorReading.{name} = {value.tolist()}: not finite")


def rotation_exp(vector_rad: np.ndarray) -> np.ndarray:
    """The rotation of a rotation vector (Rodrigues' formula), (3, 3).

    Args:
        vector_rad: Axis times angle, (3,) [rad].
    """
    x, y, z = np.asarray(vector_rad, dtype=float).tolist()
    return _rotation_exp(x, y, z)


def _rotation_exp(x: float, y: float, z: float) -> np.ndarray:
    """:func:`rotation_exp` of the rotation vector (x, y, z) [rad], given as floats."""
    angle2 = x * x + y * y + z * z
    if angle2 < 1e-16:  # the series: sin(a) / a and (1 - cos(a)) / a^2
        a, b = 1.0 - angle2 / 6.0, 0.5 - angle2 / 24.0
    else:
        angle = math.sqrt(angle2)
        a, b = math.sin(angle) / angle, (1.0 - math.cos(angle)) / angle2
    return np.array(
        [
            *(1.0 - b * (y * y + z * z), b * x * y - a * z, b * x * z + a * y),
            *(b * x * y + a * z, 1.0 - b * (x * x + z * z), b * y * z - a * x),
            *(b * x * z - a * y, b * y * z + a * x, 1.0 - b * (x * x + y * y)),
        ]
    ).reshape(3, 3)


@dataclass(frozen=True)
class SensorBias:
    """The constant errors of one run's sensors (drawn once).

    Attributes:
        accel_m_s2: Accelerometer bias, trunk axes, (3,) [m/s^2].
        gyro_rad_s: Gyroscope bias, trunk axes, (3,) [rad/s].
        attitude_rad: Orientation error (roll, pitch, yaw), world axes, (3,) [rad]: the reported
            rotation is exp(attitude) R.
    """

    accel_m_s2: np.ndarray
    gyro_rad_s: np.ndarray
    attitude_rad: np.ndarray


class NoisySensors:
    """A run's sensor errors: biases drawn once, white noise on every sample, the latency.

    Args:
        noise: The :class:`ImuNoise`.
        seed: Seed of the random generator (biases and noise).

    Attributes:
        noise: The :class:`ImuNoise`.
        bias: The run's :class:`SensorBias`.
    """

    def __init__(self, noise: ImuNoise, seed: int = 0) -> None:
        """Draw the biases (see the class docstring)."""
        self.noise = noise
        self._rng = np.random.default_rng(seed)
        n = noise
        draw = self._rng.standard_normal(9)
        tilt = np.array([n.tilt_bias_rad, n.tilt_bias_rad, n.yaw_bias_rad])
        self.bias = SensorBias(
            n.accel_bias_m_s2 * draw[:3], n.gyro_bias_rad_s * draw[3:6], tilt * draw[6:]
        )
        #: Per-sample standard deviations of (gyro, accel, attitude, lengths, rates), (33,).
        self._sigma = np.repeat(
            [
                n.gyro_noise_rad_s,
                n.accel_noise_m_s2,
                n.attitude_noise_rad,
                n.length_noise_m,
                n.rate_noise_m_s,
            ],
            [3, 3, 3, 12, 12],
        )
        #: The readings taken and not yet superseded, oldest first: (sampled_s, rotation, gyro,
        #: accelerometer, lengths, rates, touch) each.
        self._queue: deque[tuple] = deque()

    def _attitude(self, rotation: np.ndarray, e: np.ndarray) -> np.ndarray:
        """The reported rotation of the exact ``rotation``: exp(bias + noise ``e[6:9]``) R."""
        b = self.bias
        if self.noise.attitude_noise_rad > 0 or b.attitude_rad.any():
            return _rotation_exp(*(b.attitude_rad + e[6:9]).tolist()) @ rotation
        return rotation

    def sample(self, exact: SensorReading) -> SensorReading:
        """The reading the sensors give of an exact one (noise and biases, no latency).

        Args:
            exact: The exact :class:`SensorReading` (touch as detected).
        """
        e = self._sigma * self._rng.standard_normal(33)
        b = self.bias
        return SensorReading(
            exact.t_s,
            self._attitude(exact.rotation, e),
            exact.gyro_rad_s + b.gyro_rad_s + e[:3],
            exact.accel_m_s2 + b.accel_m_s2 + e[3:6],
            exact.lengths_m + e[9:21].reshape(4, 3),
            exact.rates_m_s + e[21:].reshape(4, 3),
            exact.touch,
            exact.sample_time_s,
        )

    def deliver(self, reading: SensorReading, t_s: float) -> SensorReading:
        """Queue a reading; return the newest one taken at least ``latency_s`` before ``t_s``.

        The first ones, before a reading that old exists: the oldest one queued.

        Args:
            reading: The reading just taken.
            t_s: The instant of delivery [s].

        Returns:
            The delayed reading, its ``t_s`` the delivery's, ``sampled_s`` when it was taken.
        """
        r = reading
        return self._deliver(
            (r.sample_time_s, r.rotation, r.gyro_rad_s, r.accel_m_s2, r.lengths_m, r.rates_m_s,
             r.touch),
            t_s,
        )  # fmt: skip

    def _deliver(self, taken: tuple, t_s: float) -> SensorReading:
        """:meth:`deliver` of a reading given as a queue entry (see ``_queue``)."""
        queue = self._queue
        queue.append(taken)
        due = t_s - self.noise.latency_s + 1e-9
        while len(queue) > 1 and queue[1][0] <= due:
            queue.popleft()
        r = queue[0]
        return SensorReading(t_s, r[1], r[2], r[3], r[4], r[5], r[6], r[0])

    def __call__(self, exact: SensorReading, t_s: float) -> SensorReading:
        """Noise, biases and latency: :meth:`sample`, then :meth:`deliver` at ``t_s`` [s].

        Args:
            exact: The exact :class:`SensorReading` sampled now.
            t_s: The instant of delivery [s].
        """
        return self.deliver(self.sample(exact), t_s)

    def read_values(
        self, t_s: float, rotation: np.ndarray, values: np.ndarray, touch: np.ndarray
    ) -> SensorReading:
        """:meth:`__call__` at ``t_s`` [s] of the exact reading sampled at ``t_s``, given flat.

        The same draws and the same arithmetic as :meth:`sample` then :meth:`deliver`, with
        fewer arrays (the walk's sensors, :meth:`leg_pin.sim.sensors.SensorSuite.read`).

        Args:
            t_s: The instant the reading is sampled and delivered at [s].
            rotation: The exact rotation, (3, 3).
            values: The exact values in the order of the noise draws: gyro 0:3, accelerometer
                3:6 (6:9 not read), lengths 9:21, rates 21:33 (legs in LEG_NAMES order), (>= 33,);
                written into (its gyro and accelerometer biased), so the caller's own.
            touch: The touch flags, (4,) bool.
        """
        e = self._sigma * self._rng.standard_normal(33)
        b = self.bias
        rotation = self._attitude(rotation, e)
        values[0:3] += b.gyro_rad_s
        values[3:6] += b.accel_m_s2
        noisy = values[:33] + e  # new: what the reading's arrays are views of
        return self._deliver(
            (t_s, rotation, noisy[0:3], noisy[3:6], noisy[9:21].reshape(4, 3),
             noisy[21:33].reshape(4, 3), touch),
            t_s,
        )  # fmt: skip


# ------------------------------------------------------------------ the filter, compiled (numba)
# The _kf_* functions are plain Python run by numba (:func:`_kernel`): loops over the few numbers
# of one step cost microseconds compiled, where numpy's per-call overhead cost over 100 us a step.
# State x: p (0:3), v (3:6), the feet (6:18); cov its covariance. The 24 measurements y: the foot
# points R r_k (3k:3k+3), then the odometry s_dot_k - R (r_dot_k + omega x r_k) (12+3k:15+3k),
# s_dot_k the foot's rolling (``roll``, world); their 3x3 covariance blocks: points 0..3, odometry
# 4..7. cfg: dt, q_p, q_v, slip, settle, kin^2, odo^2, gyro^2, attitude^2, length^2, rate^2 (noise
# variances), gravity (3), the feet's radius.


def _kf_finite(
    rot: np.ndarray, omega: np.ndarray, acc: np.ndarray, rates: np.ndarray
) -> int:  # pragma: no cover - run compiled
    """0, or the first input that is not finite: 1 rotation, 2 gyro, 3 accel, 5 rates."""
    for i in range(3):
        for j in range(3):
            if not np.isfinite(rot[i, j]):
                return 1
        if not np.isfinite(omega[i]):
            return 2
        if not np.isfinite(acc[i]):
            return 3
    for k in range(4):
        for i in range(3):
            if not np.isfinite(rates[k, i]):
                return 5
    return 0


def _kf_legs(
    statics: np.ndarray,
    fresh: bool,
    jac: np.ndarray,
    foot: np.ndarray,
    rates: np.ndarray,
    omega: np.ndarray,
    rot: np.ndarray,
    hips: np.ndarray,
    signs: np.ndarray,
    radius: float,
    r: np.ndarray,
    vrel: np.ndarray,
    roll: np.ndarray,
    y: np.ndarray,
) -> None:  # pragma: no cover - run compiled
    """The legs' points r, velocities vrel (trunk), feet rolling (world), the 24 measurements y."""
    for k in range(4):
        if fresh:  # J = -statics^T, mirrored: the hip frame's
            for i in range(3):
                for j in range(3):
                    jac[k, i, j] = -statics[k, j, i] * signs[k, i]
        leg = np.empty(3)  # the foot from its hip
        for i in range(3):
            leg[i] = signs[k, i] * foot[k, i]
            r[k, i] = hips[k, i] + leg[i]
        for i in range(3):
            s = 0.0
            for j in range(3):
                s += jac[k, i, j] * rates[k, j]
            vrel[k, i] = s
        # the foot turns with the leg axis (hip to foot): (leg x leg_dot) / |leg|^2, plus omega
        n2 = leg[0] ** 2 + leg[1] ** 2 + leg[2] ** 2
        w = np.empty(3)
        w[0] = omega[0] + (leg[1] * vrel[k, 2] - leg[2] * vrel[k, 1]) / n2
        w[1] = omega[1] + (leg[2] * vrel[k, 0] - leg[0] * vrel[k, 2]) / n2
        w[2] = omega[2] + (leg[0] * vrel[k, 1] - leg[1] * vrel[k, 0]) / n2
        vrel[k, 0] += omega[1] * r[k, 2] - omega[2] * r[k, 1]
        vrel[k, 1] += omega[2] * r[k, 0] - omega[0] * r[k, 2]
        vrel[k, 2] += omega[0] * r[k, 1] - omega[1] * r[k, 0]
        ww = np.empty(3)
        for i in range(3):
            sp, sv, sw = 0.0, 0.0, 0.0
            for j in range(3):
                sp += rot[i, j] * r[k, j]
                sv += rot[i, j] * vrel[k, j]
                sw += rot[i, j] * w[j]
            y[3 * k + i] = sp
            y[12 + 3 * k + i] = -sv
            ww[i] = sw
        # a sphere rolling on level ground: its centre moves at w x (radius e_z)
        roll[k, 0], roll[k, 1], roll[k, 2] = radius * ww[1], -radius * ww[0], 0.0
        for i in range(3):
            y[12 + 3 * k + i] += roll[k, i]


def _kf_predict(
    x: np.ndarray,
    cov: np.ndarray,
    since: np.ndarray,
    contact: np.ndarray,
    rot: np.ndarray,
    rot_prev: np.ndarray,
    acc: np.ndarray,
    roll: np.ndarray,
    cfg: np.ndarray,
) -> None:  # pragma: no cover - run compiled
    """Propagate x, cov by dt: p += v dt + u dt^2/2, v += u dt, s_k += roll_k dt.

    u = R_mid a + g, R_mid the mean of this reading's rotation and the last one's (the specific
    force is the period's mean).
    """
    dt, slip, settle = cfg[0], cfg[3], cfg[4]
    for i in range(3):
        u = cfg[11 + i]
        for j in range(3):
            u += 0.5 * (rot[i, j] + rot_prev[i, j]) * acc[j]
        x[i] += dt * x[3 + i] + 0.5 * dt * dt * u
        x[3 + i] += dt * u
    for i in range(3):  # A cov A^T, A = [[I, dt I, 0], [0, I, 0], [0, 0, I]]
        for j in range(18):
            cov[i, j] += dt * cov[3 + i, j]
    for i in range(18):
        for j in range(3):
            cov[i, j] += dt * cov[i, 3 + j]
    for i in range(3):
        cov[i, i] += cfg[1]
        cov[3 + i, 3 + i] += cfg[2]
    for k in range(4):
        since[k] = since[k] + dt if contact[k] else 0.0
        if contact[k]:
            for i in range(3):
                x[6 + 3 * k + i] += dt * roll[k, i]
            q = slip * dt
            if settle > 0.0 and since[k] < settle:  # a foot just down may still slide
                q *= settle / max(since[k], dt)
            for i in range(3):
                cov[6 + 3 * k + i, 6 + 3 * k + i] += q * q


def _kf_blocks(
    rot: np.ndarray,
    jac: np.ndarray,
    r: np.ndarray,
    vrel: np.ndarray,
    since: np.ndarray,
    cfg: np.ndarray,
    blocks: np.ndarray,
) -> None:  # pragma: no cover - run compiled
    """The measurements' 3x3 covariance blocks, world axes."""
    dt, settle, kin2, odo2, gyro2 = cfg[0], cfg[4], cfg[5], cfg[6], cfg[7]
    att2, len2, rate2 = cfg[8], cfg[9], cfg[10]
    rj = np.empty((3, 3))
    for k in range(4):
        for i in range(3):
            for j in range(3):
                s = 0.0
                for m in range(3):
                    s += rot[i, m] * jac[k, m, j]
                rj[i, j] = s
        r2 = r[k, 0] ** 2 + r[k, 1] ** 2 + r[k, 2] ** 2
        v2 = vrel[k, 0] ** 2 + vrel[k, 1] ** 2 + vrel[k, 2] ** 2
        trust = min(1.0, max(since[k], dt) / settle) if settle > 0.0 else 1.0
        for i in range(3):
            for j in range(3):
                jj = rj[i, 0] * rj[j, 0] + rj[i, 1] * rj[j, 1] + rj[i, 2] * rj[j, 2]
                iso = 1.0 if i == j else 0.0
                blocks[k, i, j] = len2 * jj + iso * (kin2 + att2 * r2)
                blocks[4 + k, i, j] = (rate2 * jj + iso * (odo2 + gyro2 * r2 + att2 * v2)) / trust


def _kf_touchdown(
    x: np.ndarray,
    cov: np.ndarray,
    was: np.ndarray,
    contact: np.ndarray,
    y: np.ndarray,
    blocks: np.ndarray,
) -> None:  # pragma: no cover - run compiled
    """Each foot whose contact is new placed at p + R r_k, with p's covariance plus its own."""
    for k in range(4):
        if contact[k] and not was[k]:
            b = 6 + 3 * k
            for i in range(3):
                x[b + i] = x[i] + y[3 * k + i]
                for j in range(18):
                    cov[b + i, j] = cov[i, j]
            for i in range(3):
                for j in range(18):
                    cov[j, b + i] = cov[j, i]
            for i in range(3):
                for j in range(3):
                    cov[b + i, b + j] += blocks[k, i, j]
        was[k] = contact[k]


def _kf_solve(s: np.ndarray, rhs: np.ndarray) -> bool:  # pragma: no cover - run compiled
    """Solve s z = rhs in place (Cholesky, s symmetric positive definite); False if s is not."""
    m = s.shape[0]
    low = np.zeros((m, m))
    for j in range(m):
        d = s[j, j]
        for k in range(j):
            d -= low[j, k] * low[j, k]
        if not d > 0.0:
            return False
        low[j, j] = np.sqrt(d)
        for i in range(j + 1, m):
            t = s[i, j]
            for k in range(j):
                t -= low[i, k] * low[j, k]
            low[i, j] = t / low[j, j]
    for c in range(rhs.shape[1]):
        for i in range(m):  # L z = b
            t = rhs[i, c]
            for k in range(i):
                t -= low[i, k] * rhs[k, c]
            rhs[i, c] = t / low[i, i]
        for i in range(m - 1, -1, -1):  # L^T w = z
            t = rhs[i, c]
            for k in range(i + 1, m):
                t -= low[k, i] * rhs[k, c]
            rhs[i, c] = t / low[i, i]
    return True


def _kf_column(q: int) -> tuple[int, int]:  # pragma: no cover - run compiled
    """(+1 state, -1 state or -1) of measurement q: s_k - p for a point, v for the odometry."""
    if q < 12:
        return 6 + q, q % 3
    return 3 + (q - 12) % 3, -1


def _kf_correct(
    x: np.ndarray, cov: np.ndarray, contact: np.ndarray, y: np.ndarray, blocks: np.ndarray
) -> bool:  # pragma: no cover - run compiled
    """The Kalman update with the stance feet's rows; False: innovation covariance not positive."""
    rows = np.empty(24, dtype=np.int64)
    m = 0
    for base in (0, 12):
        for k in range(4):
            if contact[k]:
                for i in range(3):
                    rows[m] = base + 3 * k + i
                    m += 1
    if m == 0:
        return True
    pht = np.empty((18, m))  # cov H^T
    for c in range(m):
        plus, minus = _kf_column(rows[c])
        for i in range(18):
            pht[i, c] = cov[i, plus] - (cov[i, minus] if minus >= 0 else 0.0)
    s = np.empty((m, m))
    rhs = np.empty((m, 19))  # [H cov | innovation]
    for a in range(m):
        plus, minus = _kf_column(rows[a])
        for c in range(m):
            s[a, c] = pht[plus, c] - (pht[minus, c] if minus >= 0 else 0.0)
        for i in range(18):
            rhs[a, i] = pht[i, a]
        rhs[a, 18] = y[rows[a]] - x[plus] + (x[minus] if minus >= 0 else 0.0)
    for g in range(m // 3):
        block = rows[3 * g] // 3
        for i in range(3):
            for j in range(3):
                s[3 * g + i, 3 * g + j] += blocks[block, i, j]
    if not _kf_solve(s, rhs):
        return False
    for i in range(18):
        for c in range(m):
            x[i] += pht[i, c] * rhs[c, 18]
        for j in range(18):
            t = 0.0
            for c in range(m):
                t += pht[i, c] * rhs[c, j]
            cov[i, j] -= t
    for i in range(18):
        for j in range(i):
            cov[i, j] = cov[j, i] = 0.5 * (cov[i, j] + cov[j, i])
    return True


def _kf_step(
    x: np.ndarray,
    cov: np.ndarray,
    since: np.ndarray,
    was: np.ndarray,
    contact: np.ndarray,
    rot: np.ndarray,
    rot_prev: np.ndarray,
    omega: np.ndarray,
    acc: np.ndarray,
    foot: np.ndarray,
    statics: np.ndarray,
    fresh: bool,
    jac: np.ndarray,
    rates: np.ndarray,
    hips: np.ndarray,
    signs: np.ndarray,
    cfg: np.ndarray,
    feet: np.ndarray,
) -> int:  # pragma: no cover - run compiled
    """One filter step; 0, a not-finite input's code (:func:`_kf_finite`) or 9 (not positive)."""
    code = _kf_finite(rot, omega, acc, rates)
    if code:
        return code
    r, vrel, roll, y = np.empty((4, 3)), np.empty((4, 3)), np.empty((4, 3)), np.empty(24)
    blocks = np.empty((8, 3, 3))
    _kf_legs(statics, fresh, jac, foot, rates, omega, rot, hips, signs, cfg[14], r, vrel, roll, y)
    _kf_predict(x, cov, since, contact, rot, rot_prev, acc, roll, cfg)
    _kf_blocks(rot, jac, r, vrel, since, cfg, blocks)
    _kf_touchdown(x, cov, was, contact, y, blocks)
    if not _kf_correct(x, cov, contact, y, blocks):
        return 9
    for k in range(4):
        for i in range(3):
            feet[k, i] = x[6 + 3 * k + i] if contact[k] else x[i] + y[3 * k + i]
    return 0


@functools.lru_cache(maxsize=1)
def _kernel() -> Any:
    """:func:`_kf_step` compiled, its helpers with it (numba, imported here: on first use only).

    Each ``_kf_`` function is compiled from a copy whose globals name the compiled versions of the
    others; numba's cache (``cache=True``, keyed on this file) keeps them between processes.
    """
    from numba import njit

    jit: Any = njit  # its options below are numba's, beyond its type stubs
    names = [n for n in globals() if n.startswith("_kf_")]
    namespace: dict[str, Any] = {"np": np, "__name__": __name__}
    for name in names:
        plain = globals()[name]
        copy = types.FunctionType(plain.__code__, namespace, name, plain.__defaults__)
        copy.__qualname__ = plain.__qualname__
        options = {"error_model": "numpy", "no_cpython_wrapper": name != "_kf_step"}
        try:
            namespace[name] = jit(cache=True, **options)(copy)
        except RuntimeError:  # no writable cache folder: compile in each process
            namespace[name] = jit(cache=False, **options)(copy)
    return namespace["_kf_step"]


#: The kernel's codes of a not-finite reading field.
_NOT_FINITE = {1: "rotation", 2: "gyro_rad_s", 3: "accel_m_s2", 5: "rates_m_s"}


class StateEstimator:
    """The trunk's position and velocity from the sensors (see the module docstring).

    Building one compiles the filter (numba, some seconds once per installation) or loads it from
    numba's cache, and the legs' maps (:class:`~leg_pin.control.leg_maps.LegMaps`).

    Args:
        params: Quadruped parameters (hips, legs, gravity).
        dt_s: The update period [s] (one reading per update), in (0, 0.1].
        noise: The sensors' :class:`ImuNoise` the covariances are derived from (default: the
            defaults).
        settings: The :class:`EstimatorSettings` (default: the defaults).

    Attributes:
        dt_s: The update period [s].
        noise: The :class:`ImuNoise`.
        settings: The :class:`EstimatorSettings`.
        maps: The legs' :class:`~leg_pin.control.leg_maps.LegMaps`.
        hips_m: Hip points in the trunk frame, (4, 3) [m].
    """

    def __init__(
        self,
        params: QuadrupedParameters,
        dt_s: float,
        noise: ImuNoise | None = None,
        settings: EstimatorSettings | None = None,
    ) -> None:
        """Set up the filter at rest at the origin (see :meth:`reset`)."""
        if not (isinstance(dt_s, int | float) and math.isfinite(dt_s) and 0.0 < dt_s <= 0.1):
            raise LegPinValueError(f"dt_s = {dt_s!r}: must be a number of seconds in (0, 0.1]")
        self.dt_s = float(dt_s)
        self.noise, self.settings = noise or ImuNoise(), settings or EstimatorSettings()
        self.maps = LegMaps(params)
        self.hips_m = np.stack([params.hip_position(leg) for leg in LEG_NAMES])
        n, s, dt = self.noise, self.settings, self.dt_s
        g = params.leg.gravity
        q_v = ((n.accel_noise_m_s2**2 + (g * n.attitude_noise_rad) ** 2) + s.accel_m_s2**2) * dt**2
        self._cfg = np.array(
            [dt, 0.25 * q_v * dt**2, q_v, s.slip_m_s, s.settle_s, s.kinematics_m**2]
            + [s.odometry_m_s**2, n.gyro_noise_rad_s**2, n.attitude_noise_rad**2]
            + [n.length_noise_m**2, n.rate_noise_m_s**2, 0.0, 0.0, -g, s.foot_radius_m]
        )
        stance = np.tile([0.0, 0.0, -params.leg.nominal_height], (4, 1))
        self._zero = np.zeros((4, 3))
        self._foot = self.maps.compiled.forward_kinematics(
            self.maps.evaluate(stance, self._zero, self._zero).lengths_m
        )
        self._affine = self.maps.compiled.allocate(4)
        self._jacobian = np.zeros((4, 3, 3))
        self._feet_m = np.full((4, 3), np.nan)
        self._step = _kernel()
        self.reset(np.zeros(3))
        self._warm_up()

    def _warm_up(self) -> None:
        """Compile (or load) the kernel now, on a copy of the state (left as it is)."""
        self.maps.compiled.affine_inverse_dynamics(self._foot, self._zero, self._zero, self._affine)
        contact = np.ones(4, dtype=bool)
        self._step(
            self._x.copy(), self._p.copy(), self._since.copy(), self._was.copy(), contact,
            np.eye(3), np.eye(3), np.zeros(3), np.zeros(3), self._foot, self._affine.statics, True,
            self._jacobian, self._zero, self.hips_m, SIGNS, self._cfg, self._feet_m.copy(),
        )  # fmt: skip

    def reset(self, position_m: np.ndarray, velocity_m_s: np.ndarray | None = None) -> None:
        """Start again: the trunk at ``position_m`` [m] moving at ``velocity_m_s`` [m/s] (world).

        Every foot touching at the next update is placed at its kinematic point.

        Args:
            position_m: Trunk origin in the world, (3,) [m].
            velocity_m_s: Its velocity, (3,) [m/s] (default at rest).

        Raises:
            LegPinValueError: Not three finite numbers.
        """
        p = _vector(position_m, "position_m")
        v = _vector(np.zeros(3) if velocity_m_s is None else velocity_m_s, "velocity_m_s")
        self._x = np.concatenate([p, v, np.zeros(12)])
        self._p = np.zeros((18, 18))
        self._p[3:6, 3:6] = self.settings.initial_velocity_m_s**2 * np.eye(3)
        self._was = np.zeros(4, dtype=bool)
        self._rot_prev: np.ndarray | None = None  # the last reading's rotation
        self._since = np.zeros(4)

    @property
    def position_m(self) -> np.ndarray:
        """The estimated trunk origin, world, (3,) [m] (relative to the feet at :meth:`reset`)."""
        return self._x[:3].copy()

    @property
    def velocity_m_s(self) -> np.ndarray:
        """The estimated trunk velocity, world, (3,) [m/s]."""
        return self._x[3:6].copy()

    @property
    def feet_m(self) -> np.ndarray:
        """Feet at the last update, world, (4, 3) [m]: stance feet estimated, others kinematic."""
        return self._feet_m.copy()

    @property
    def covariance(self) -> np.ndarray:
        """The state covariance, (18, 18) (p [m], v [m/s], the feet [m])."""
        return self._p.copy()

    def update(
        self,
        reading: SensorReading,
        stance: np.ndarray | None = None,
        *,
        shapes_checked: bool = False,
    ) -> Measurement:
        """One filter step: predict with the IMU, correct with the stance legs.

        Args:
            reading: The :class:`SensorReading` (one per ``dt_s``).
            stance: Feet the filter treats as standing, (4,) bool (default: ``reading.touch``).
            shapes_checked: The reading's arrays have their shapes by construction (those of
                :meth:`leg_pin.sim.sensors.SensorSuite.read`, slices of fixed sizes): their check
                is skipped; every other check stays.

        Returns:
            The controller's :class:`~leg_pin.control.controller.Measurement`: the estimated trunk
            position and velocity, the reading's rotation, gyro (as the angular velocity),
            lengths, rates and touch (as the contact).

        Raises:
            LegPinValueError: A reading field of the wrong shape or not finite (named; the state
                is left as it was).
            WorkspaceError: Cylinder lengths that do not assemble a leg (lengths past an end of the
                stroke are read at that end: a sensor's noise).
        """
        if not shapes_checked:
            check_shapes(reading)
        return self._update(reading, stance)

    def _update(self, reading: SensorReading, stance: np.ndarray | None = None) -> Measurement:
        """:meth:`update` after its shape check (the reading's shapes are right)."""
        lengths = np.ascontiguousarray(reading.lengths_m, dtype=float)
        if not (math.isfinite(reading.t_s) and math.isfinite(sum(lengths.ravel().tolist()))):
            check_reading(reading)
        lengths, _ = self.maps.within_stroke(lengths)  # past an end stop: the sensor's noise
        compiled = self.maps.compiled
        foot = compiled.forward_kinematics(lengths, out=self._foot)
        try:  # the Jacobian at the measured points; else (a point beyond a limit) the last one
            compiled.affine_inverse_dynamics(foot, self._zero, self._zero, self._affine)
            fresh = True
        except LegPinValueError:
            fresh = False
        touch = np.asarray(reading.touch, dtype=bool)
        contact = touch if stance is None else np.asarray(stance, dtype=bool)
        rot = np.ascontiguousarray(reading.rotation, dtype=float)
        omega = np.ascontiguousarray(reading.gyro_rad_s, dtype=float)
        acc = np.ascontiguousarray(reading.accel_m_s2, dtype=float)
        rates = np.ascontiguousarray(reading.rates_m_s, dtype=float)
        last = rot if self._rot_prev is None else self._rot_prev
        code = self._step(
            self._x, self._p, self._since, self._was, contact, rot, last, omega, acc, foot,
            self._affine.statics, fresh, self._jacobian, rates, self.hips_m, SIGNS, self._cfg,
            self._feet_m,
        )  # fmt: skip
        if code in _NOT_FINITE:
            check_reading(reading)
        if code:
            raise LegPinValueError(
                f"the filter's innovation covariance is not positive definite ({self.settings})"
            )
        self._rot_prev = rot.copy()
        return Measurement(
            t_s=reading.t_s,
            trunk_position_m=self._x[:3].copy(),
            trunk_rotation=rot,
            trunk_velocity_m_s=self._x[3:6].copy(),
            trunk_angular_velocity_rad_s=omega,
            lengths_m=lengths,
            rates_m_s=rates,
            contact=touch,
        )


def _vector(value: object, name: str) -> np.ndarray:
    """``value`` as three finite floats, or a LegPinValueError naming ``name``."""
    try:
        out = np.array(value, dtype=float)
    except (TypeError, ValueError):
        out = np.full(1, np.nan)
    if out.shape != (3,) or not np.isfinite(out).all():
        raise LegPinValueError(f"{name} = {value!r}: expected three finite numbers")
    return out


def measure_estimator_update_us(
    repeats: int = 2000, params: QuadrupedParameters | None = None
) -> float:
    """The mean time of one :meth:`StateEstimator.update` on a standing trot's readings [us].

    The diagonal pairs alternate in contact every 300 updates (touchdowns included).

    Args:
        repeats: Updates timed, >= 1.
        params: Quadruped parameters (default: the packaged ones).
    """
    from ..model.quadruped_description import load_quadruped_parameters

    if not (isinstance(repeats, int) and repeats >= 1):
        raise LegPinValueError(f"repeats = {repeats!r}: must be an integer >= 1")
    params = params or load_quadruped_parameters()
    est = StateEstimator(params, 1e-3)
    h = params.leg.nominal_height
    stance = np.tile([0.0, 0.0, -h], (4, 1))
    lengths = est.maps.evaluate(stance, 0 * stance, 0 * stance).lengths_m
    pairs = np.array([[True, False, False, True], [False, True, True, False]])
    readings = [
        SensorReading(
            t_s=0.0,
            rotation=np.eye(3),
            gyro_rad_s=np.zeros(3),
            accel_m_s2=np.array([0.0, 0.0, params.leg.gravity]),
            lengths_m=lengths,
            rates_m_s=np.zeros((4, 3)),
            touch=touch,
        )
        for touch in pairs
    ]
    est.reset(np.array([0.0, 0.0, h]))
    est.update(readings[0])
    tic = time.perf_counter()
    for i in range(repeats):
        est.update(readings[i // 300 % 2])
    return (time.perf_counter() - tic) / repeats * 1e6
