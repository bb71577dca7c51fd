"""What the input options name: the leg's parameters, its Pinocchio model, the quadruped.

Each is read, checked and built the one way the library offers
(:func:`leg_pin.model.params.load_parameters`, :func:`leg_pin.loaders.load_pinocchio`), so a command
adds no loading logic of its own.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..model.loader import ClosedLoopLeg
    from ..model.params import LegParameters
    from ..model.quadruped import ClosedLoopQuadruped
    from ..model.quadruped_description import QuadrupedParameters


def leg_parameters(args: argparse.Namespace) -> LegParameters:
    """The leg parameters of ``--params`` (the packaged ones when not given), validated.

    Args:
        args: Parsed arguments with ``params`` (a path or ``None``).

    Raises:
        ParameterError: A missing, unknown or non-physical value (named with the key).
        ParameterFileError: The file is missing or is not valid YAML.
    """
    from ..model.params import default_parameters, load_parameters

    return default_parameters() if args.params is None else load_parameters(args.params)


def closed_loop_leg(args: argparse.Namespace, params: LegParameters) -> ClosedLoopLeg:
    """The leg's closed-loop Pinocchio model: packaged files, or built in memory from ``--params``.

    Args:
        args: Parsed arguments with ``params``.
        params: The parameters of ``--params`` (:func:`leg_parameters`).
    """
    from ..loaders import load_pinocchio

    return load_pinocchio("leg", None if args.params is None else params)


def quadruped_parameters(args: argparse.Namespace, params: LegParameters) -> QuadrupedParameters:
    """The quadruped parameters of ``--quadruped-params`` (packaged ones when not given), checked.

    Beyond the file's own checks, the legs must clear the trunk and each other at the nominal
    stance (:func:`~leg_pin.quadruped.clearance.check_clearance`), so every command refuses a
    robot whose legs collide, whether it simulates, records or only writes it.

    Args:
        args: Parsed arguments with (optionally) ``quadruped_params``.
        params: The leg parameters of ``--params``.

    Raises:
        ParameterError: A missing, unknown or non-physical value (named with the key).
        ClearanceError: Legs interfering with the trunk or each other at the nominal stance.
    """
    from ..model.quadruped_description import load_quadruped_parameters
    from ..quadruped.clearance import check_clearance

    quadruped = load_quadruped_parameters(getattr(args, "quadruped_params", None), leg=params)
    check_clearance(quadruped)
    return quadruped


def quadruped_robot(args: argparse.Namespace, params: LegParameters) -> ClosedLoopQuadruped:
    """The quadruped: packaged files, or built in memory for ``--params`` or ``--quadruped-params``.

    Args:
        args: Parsed arguments with ``params`` and (optionally) ``quadruped_params``.
        params: The leg parameters of ``--params``.

    Raises:
        ParameterError: See :func:`quadruped_parameters`.
        ClearanceError: See :func:`quadruped_parameters`.
    """
    from ..loaders import load_pinocchio

    if args.params is None and getattr(args, "quadruped_params", None) is None:
        return load_pinocchio("quadruped")
    return load_pinocchio("quadruped", quadruped_parameters(args, params))
