"""Every exception leg_pin raises, in one hierarchy.

:class:`LegPinError` is the base of all of them. Bad values (a parameter, a foot point, a gait
option) derive from ``ValueError`` as well; problems with a file (missing, unreadable, malformed,
not writable) derive from :class:`LegPinFileError`, an ``OSError``, never from ``ValueError``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy as np


class LegPinError(Exception):
    """Base class of every error leg_pin raises."""


# ------------------------------------------------------------------------------ bad values
class LegPinValueError(LegPinError, ValueError):
    """A value is invalid: out of range, non-finite, of the wrong shape or type."""


class ParameterError(LegPinValueError):
    """A parameter value is missing, unknown, non-numeric or non-physical."""


class WorkspaceError(LegPinValueError):
    """A foot point, cylinder length or joint angle lies outside the leg's limits.

    Raisers that check a sampled trajectory pass where it first fails as keyword arguments; each
    attribute stays ``None`` when the raiser does not know it.

    Args:
        message: The error's text.
        sample: Index of the first sample outside the limits.
        time_s: Instant of that sample [s].
        foot_m: Foot point of that sample, shape (3,) [m] (hip frame).
        limit: Name of the limit that sample breaks (e.g. ``"KFE limit"``).

    Attributes:
        sample, time_s, foot_m, limit: As given.
    """

    def __init__(
        self,
        message: str,
        *,
        sample: int | None = None,
        time_s: float | None = None,
        foot_m: np.ndarray | None = None,
        limit: str | None = None,
    ) -> None:
        """Keep the message and the fields."""
        super().__init__(message)
        self.sample = sample
        self.time_s = time_s
        self.foot_m = foot_m
        self.limit = limit


class PoseWorkspaceError(WorkspaceError):
    """One sample of a batch of foot points, leg angles or cylinder lengths breaks a limit.

    Raised by the kinematics.

    The message reads ``"<what>: <where>, <detail>"``, e.g.
    ``"foot point outside the workspace: sample 3, foot point [...] m (theta = ...,
    lengths = [...] m), violates theta <= theta_max = 120 deg"``.

    Args:
        what: What is outside, e.g. ``"foot point outside the workspace"``.
        where: Which sample, e.g. ``"sample 3"``.
        detail: The pose and the limit it breaks (the message after ``where``).
        sample: Index of the sample outside the limits, as for :class:`WorkspaceError`.
        foot_m: Its foot point, shape (3,) [m] (hip frame), as for :class:`WorkspaceError`.
        limit: The limit it breaks, as for :class:`WorkspaceError`.

    Attributes:
        what, where, detail: As given; ``detail`` says the point and its limit without the sample.
    """

    def __init__(
        self,
        what: str,
        where: str,
        detail: str,
        *,
        sample: int | None = None,
        foot_m: np.ndarray | None = None,
        limit: str | None = None,
    ) -> None:
        """Compose the message from the fields."""
        super().__init__(f"{what}: {where}, {detail}", sample=sample, foot_m=foot_m, limit=limit)
        self.what = what
        self.where = where
        self.detail = detail

    def __reduce__(self):
        """Pickle by the fields (a helper process's error comes back whole)."""
        fields = {"sample": self.sample, "foot_m": self.foot_m, "limit": self.limit}
        return _rebuild, (type(self), (self.what, self.where, self.detail), fields)


class GaitWorkspaceError(WorkspaceError):
    """A sampled gait trajectory leaves the leg's workspace.

    Raised by :func:`leg_pin.motion.gait.check_workspace`.

    The message reads
    ``"gait trajectory leaves the workspace at t = <time_s> s (<phase> phase, sample <sample>
    of <samples>): <where>; <outside> of <samples> samples are outside, between t = <time_s> s
    and t = <last_time_s> s"``.

    Args:
        sample: Index of the first sample outside the workspace.
        samples: Number of samples of the trajectory.
        time_s: Instant of the first sample outside [s].
        last_time_s: Instant of the last sample outside [s].
        outside: Number of samples outside.
        stance: Whether the first sample outside is in the stance phase (else the swing phase).
        where: Where that sample is and the limit it breaks, e.g.
            ``"foot point [...] m (...), violates <limit>"``.
        foot_m: Foot point of the first sample outside, (3,) [m] (hip frame).
        limit: The limit it breaks, when known.

    Attributes:
        samples, last_time_s, outside, stance, where: As given; ``sample``, ``time_s``, ``foot_m``
            and ``limit`` as for :class:`WorkspaceError`.
    """

    def __init__(
        self,
        *,
        sample: int,
        samples: int,
        time_s: float,
        last_time_s: float,
        outside: int,
        stance: bool,
        where: str,
        foot_m: np.ndarray,
        limit: str | None = None,
    ) -> None:
        """Compose the message from the fields."""
        phase = "stance" if stance else "swing"
        super().__init__(
            f"gait trajectory leaves the workspace at t = {time_s:.6g} s ({phase} phase, "
            f"sample {sample} of {samples}): {where}; {outside} of {samples} samples are "
            f"outside, between t = {time_s:.6g} s and t = {last_time_s:.6g} s",
            sample=sample,
            time_s=time_s,
            foot_m=foot_m,
            limit=limit,
        )
        self.samples = samples
        self.last_time_s = last_time_s
        self.outside = outside
        self.stance = stance
        self.where = where

    def __reduce__(self):
        """Pickle by the fields (a helper process's error comes back whole)."""
        fields = {
            "sample": self.sample,
            "samples": self.samples,
            "time_s": self.time_s,
            "last_time_s": self.last_time_s,
            "outside": self.outside,
            "stance": self.stance,
            "where": self.where,
            "foot_m": self.foot_m,
            "limit": self.limit,
        }
        return _rebuild, (type(self), (), fields)


class MujocoAssemblyError(WorkspaceError):
    """MuJoCo cannot assemble a leg: a pose its model is built at lies outside the workspace.

    The message reads
    ``"cannot assemble the leg for MuJoCo at its stance pose (foot at (0, 0, -h) m): <reason>"``
    when the stance pose is the one outside (``stance_height_m`` = h), else ``"cannot
    assemble the leg for MuJoCo: <reason>"``.

    Args:
        reason: Why (the underlying workspace error's text).
        stance_height_m: The leg's nominal stance height h [m] when its stance pose is the one
            outside.

    Attributes:
        reason, stance_height_m: As given.
    """

    def __init__(self, reason: str, stance_height_m: float | None = None) -> None:
        """Compose the message from the fields."""
        at = (
            ""
            if stance_height_m is None
            else f" at its stance pose (foot at (0, 0, {-stance_height_m!r}) m)"
        )
        super().__init__(f"cannot assemble the leg for MuJoCo{at}: {reason}")
        self.reason = reason
        self.stance_height_m = stance_height_m

    def __reduce__(self):
        """Pickle by the fields (a helper process's error comes back whole)."""
        return _rebuild, (type(self), (self.reason, self.stance_height_m), {})


def _rebuild(cls: type, args: tuple, kwargs: dict) -> BaseException:
    """Unpickle an error whose constructor takes its fields.

    See :meth:`GaitWorkspaceError.__reduce__`.
    """
    return cls(*args, **kwargs)


class SingularityError(LegPinValueError):
    """A configuration is at (or numerically at) a true singularity of the mechanism."""


class GaitError(LegPinValueError):
    """A gait specification is invalid (unknown direction, non-positive duration, ...)."""


class TrotError(GaitError):
    """A trot specification or trot request is invalid."""


class EnergyError(LegPinValueError):
    """An energy-index request is invalid (bad quadrature, nodes or weights)."""


class HydraulicsError(LegPinValueError):
    """A hydraulic cylinder specification or force array is invalid."""


class ClearanceError(LegPinValueError):
    """Legs of the quadruped collide with each other or enter the trunk."""


class QuadrupedMotionError(LegPinValueError):
    """A whole-robot motion is inconsistent (shapes, legs, non-finite samples)."""


class ViewerError(LegPinValueError):
    """A recording request is invalid (configurations, times, frames, scene extras)."""


class DynamicsModelError(LegPinValueError):
    """An unknown dynamics model name, or a model asked for something it cannot give."""


class DesignError(LegPinValueError):
    """A design-optimisation request is invalid.

    The budget, the bounds, the scheduler address or the problem file is wrong.
    """


class WorkerError(LegPinError):
    """A helper process (a pool worker) died before it finished its task."""


class SimulationError(DynamicsModelError):
    """A forward simulation diverged (non-finite state, loops opening beyond their limit)."""


# ------------------------------------------------------------------------------ file problems
class HydraulicRangeError(SimulationError):
    """A chamber pressure left the finite range: the simulation stops and writes nothing.

    Args:
        message: The error's text (names the cylinder, and the instant when known).
        cylinder: Index of the first such cylinder (in the actuators' order).
        time_s: The instant [s] (None where the raiser does not know it).

    Attributes:
        cylinder, time_s: As given.
    """

    def __init__(self, message: str, *, cylinder: int, time_s: float | None = None) -> None:
        """Keep the message and the fields."""
        super().__init__(message)
        self.cylinder = cylinder
        self.time_s = time_s


class LegPinFileError(LegPinError, OSError):
    """A file is missing, unreadable, malformed or cannot be written."""


class ModelFileError(LegPinFileError):
    """A URDF or loop-closure sidecar file is missing or inconsistent."""


class ParameterFileError(LegPinFileError):
    """A parameter file is missing, unreadable or not valid YAML."""


class TrajectoryFileError(LegPinFileError):
    """A gait CSV file is missing, malformed or inconsistent."""


class OutputPathError(LegPinFileError):
    """An output path cannot be written (missing folder, folder given as a file, no permission)."""


class MujocoWarning(UserWarning):
    """A warning MuJoCo raised while compiling or simulating (e.g. an unstable step).

    MuJoCo's own default prints it and appends it to ``MUJOCO_LOG.TXT`` in the current directory;
    leg_pin routes it here instead (:func:`leg_pin.loaders.mujoco.import_mujoco`), so that a command
    shows it as one ``warning:`` line and leaves no file it did not name.
    """
