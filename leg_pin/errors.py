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

    Raisers that check a sampled trajectory fill in where it first fails; each attribute stays
    ``None`` when the raiser does not know it.

    Attributes:
        sample: Index of the first sample outside the limits.
        time_s: Instant of that sample [s].
        foot_m: Foot point of that sample, shape (3,) [m] (hip frame).
        limit: Name of the limit that sample breaks (e.g. ``"KFE limit"``).
    """

    sample: int | None = None
    time_s: float | None = None
    foot_m: np.ndarray | None = None
    limit: str | None = None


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
    """A design-optimisation request is invalid (budget, bounds, scheduler address, problem file)."""


class WorkerError(LegPinError):
    """A helper process (a pool worker) died before it finished its task."""


class SimulationError(DynamicsModelError):
    """A forward simulation diverged (non-finite state, loops opening beyond their limit)."""


# ------------------------------------------------------------------------------ file problems
class LegPinFileError(LegPinError, OSError):
    """A file is missing, unreadable, malformed or cannot be written."""


class ModelFileError(LegPinFileError):
    """A URDF or loop-closure sidecar file is missing or inconsistent."""


class ParameterFileError(LegPinFileError):
    """A parameter file is missing, unreadable or not valid YAML."""


class TrajectoryFileError(LegPinFileError):
    """A gait CSV file is missing, malformed or inconsistent."""


class OutputPathError(LegPinFileError):
    """An output path cannot be written (missing folder, a folder given as a file, no permission)."""


class MujocoWarning(UserWarning):
    """A warning MuJoCo raised while compiling or simulating (e.g. an unstable step).

    MuJoCo's own default prints it and appends it to ``MUJOCO_LOG.TXT`` in the current directory;
    leg_pin routes it here instead (:func:`leg_pin.loaders.mujoco.import_mujoco`), so that a command
    shows it as one ``warning:`` line and leaves no file it did not name.
    """
