"""One leg's gait cycle (paper eq. 105-106) through a dynamics model: forces as a CSV or a summary.

--csv writes t, p, v, a, ground force, cylinder lengths, rates and forces (SI units); without it
a short summary is printed.

Defaults: the paper's validation case (lateral, step 0.10 m, lift 0.20 m, swing 1 s, stance 1 s,
load 1200 N, height = the parameter file's nominal height, 0.80 m), 2001 instants, hand-derived
Lagrangian model, the packaged leg (--params: your own leg parameter file).
"""

from __future__ import annotations

import argparse

import numpy as np

from ..dynamics.base import DynamicsResult
from ..dynamics.registry import get_model
from ..model.kinematics import CYLINDERS
from ..model.params import LegParameters
from ..motion.gait import FootTrajectory, GaitSpec, check_workspace, gait_trajectory
from ..motion.trajectory_csv import write_csv
from . import _options as opt
from ._finite import require_finite
from ._paths import output_file


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the gait, count, model, parameter and output options.

    Args:
        parser: The subcommand's parser.
    """
    opt.add_gait_options(parser)
    opt.add_instants_option(parser, "equally spaced instants over one period, both ends included")
    opt.add_model_option(parser)
    opt.add_params_option(parser)
    opt.add_csv_option(parser, "write the samples to this CSV file")


def run_dynamics(model: str, traj: FootTrajectory, params: LegParameters) -> DynamicsResult:
    """Cylinder lengths, rates and forces along ``traj`` with a model of the registry.

    Args:
        model: A registered dynamics model ("hand", "pinocchio", ...).
        traj: The foot trajectory [m, m/s, m/s^2, N].
        params: Leg parameters.

    Returns:
        The :class:`~leg_pin.dynamics.base.DynamicsResult` (tau, lengths, ldot, each (N, 3)).
    """
    return get_model(model, params).inverse_dynamics(
        traj.p, traj.v, traj.a, traj.f_ground, t=traj.t
    )


def summary(spec: GaitSpec, traj: FootTrajectory, result: DynamicsResult, model: str) -> str:
    """Peak force, its instant and phase, stroke and rate range per cylinder, as text.

    Args:
        spec: The gait.
        traj: Its trajectory.
        result: The model's forces [N], lengths [m] and rates [m/s] along it.
        model: The model's registry name.
    """
    tau, lengths, ldot = (np.asarray(getattr(result, name)) for name in ("tau", "lengths", "ldot"))
    lines = [
        f"{spec.direction} gait: step {spec.step_m:g} m, lift {spec.lift_m:g} m, "
        f"swing {spec.swing_s:g} s, "
        f"stance {spec.stance_s:g} s, load {spec.load_n:g} N, height {spec.height_m:g} m; "
        f"{len(traj)} samples, model {model}",
        f"{'cylinder':<9} {'peak |tau| [N]':>14} {'at t [s]':>9} {'phase':>7} "
        f"{'stroke [m]':>19} {'ldot [m/s]':>19}",
    ]
    for j, name in enumerate(CYLINDERS):
        i = int(np.argmax(np.abs(tau[:, j])))
        phase = "stance" if traj.stance[i] else "swing"
        lines.append(
            f"{name:<9} {abs(tau[i, j]):14.2f} {traj.t[i]:9.4f} {phase:>7} "
            f"{lengths[:, j].min():9.5f}..{lengths[:, j].max():.5f} "
            f"{ldot[:, j].min():+9.5f}..{ldot[:, j].max():+.5f}"
        )
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Run the gait through the model; write the CSV or print the summary.

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0.
    """
    if args.csv is not None:
        output_file(args.csv, "--csv", opt.input_files(args))
    params = opt.leg_parameters(args)
    spec = opt.gait_spec(args, params)
    traj = gait_trajectory(spec, args.instants)
    check_workspace(traj, params)
    result = run_dynamics(args.model, traj, params)
    require_finite(
        {name: np.asarray(getattr(result, name)) for name in ("tau", "lengths", "ldot")},
        "gait result",
    )
    if args.csv is not None:
        write_csv(args.csv, traj, result.lengths, result.ldot, result.tau)
        print(f"wrote {args.csv} ({len(traj)} samples, model {args.model})")
    else:
        print(summary(spec, traj, result, args.model))
    return 0
