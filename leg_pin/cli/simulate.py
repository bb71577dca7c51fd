"""One leg's gait cycle simulated in MuJoCo (the virtual prototype).

The cylinders are position-servoed along the gait's cylinder lengths (hip fixed, stance load on
the foot, one settling cycle before the recorded one); the servo forces are compared with the
hand-derived model away from the gait's jumps, beside the paper's ADAMS range (-17.31..17.74 N).
``--csv`` writes the recorded cycle with the columns of ``leg-pin gait``: the *simulated* foot
position, velocity and acceleration, the ground force, the simulated cylinder lengths and rates,
and the servo forces as ``tau_*``. ``--adams-check`` runs the validation gait and the straight gait
(step 0.6 m, lift 0.15 m) instead of the gait options. Exit 1 if a gait misses a target (17 N per
cylinder, foot within 1 mm of its path).

Defaults: the paper's validation case (lateral, step 0.10 m, lift 0.20 m, swing 1 s, stance 1 s:
--period 2, load 1200 N, height = the parameter file's nominal height), 2001 instants.
"""

from __future__ import annotations

import argparse

from ..errors import LegPinValueError
from . import _options as opt
from ._paths import check_outputs, figure_path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the gait, count, parameter and output options.

    Args:
        parser: The subcommand's parser.
    """
    opt.add_gait_options(parser, "simulate")
    opt.add_instants_option(parser, "equally spaced instants over one period, both ends included")
    opt.add_params_option(parser)
    opt.add_csv_option(parser, "write the simulated cycle to this CSV file")
    parser.add_argument(
        "--figure",
        type=figure_path,
        default=None,
        metavar="PATH",
        help="draw the forces like the paper's Fig. 4 (.png, .pdf or .svg, by the extension)",
    )
    opt.add_actuation_option(parser)
    parser.add_argument(
        "--adams-check",
        action="store_true",
        help="run the validation and the straight gait (ignores gait options)",
    )


def run(args: argparse.Namespace) -> int:
    """Simulate, compare with the hand-derived model, print the table and write the outputs.

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0 every target met, 1 a target missed.
    """
    from ..analysis.validation.virtual_prototype import (
        mujoco_model,
        plot_checks,
        report,
        run_check,
        standard_checks,
    )
    from ..motion.gait import FootTrajectory
    from ..motion.trajectory_csv import write_csv

    if args.adams_check and args.csv is not None:
        raise LegPinValueError("--csv writes one gait: leave it out with --adams-check")
    params = opt.leg_parameters(args)
    check_outputs({"--csv": args.csv, "--figure": args.figure}, opt.input_files(args))
    if args.adams_check:
        checks = standard_checks(args.instants, params, args.actuation)
    else:
        model = mujoco_model(params, args.actuation)
        checks = [run_check("gait", opt.gait_spec(args, params), args.instants, params, model)]
    if args.csv is not None:
        c, sim = checks[0], checks[0].simulation
        traj = c.trajectory
        simulated = FootTrajectory(
            traj.t, sim.p, sim.v, sim.a, traj.f_ground, traj.stance, traj.spec
        )
        write_csv(args.csv, simulated, sim.lengths, sim.ldot, sim.tau)
    if args.figure is not None:
        plot_checks(checks, args.figure)
    print(report(checks))
    for path in (args.csv, args.figure):
        if path is not None:
            print(f"wrote {path}")
    return 0 if all(c.meets_targets for c in checks) else 1
