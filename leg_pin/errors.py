"""Exceptions raised by leg_pin. All derive from :class:`LegPinError` (a ``ValueError``)."""


class LegPinError(ValueError):
    """Base class of every error leg_pin raises for bad input."""


class ParameterError(LegPinError):
    """A parameter file or value is missing, unknown, non-numeric or non-physical."""


class WorkspaceError(LegPinError):
    """A foot point, cylinder length or joint angle lies outside the leg's limits."""


class SingularityError(LegPinError):
    """A configuration is at (or numerically at) a true singularity of the mechanism."""


class ModelFileError(LegPinError):
    """A URDF or loop-closure sidecar file is missing or inconsistent."""
