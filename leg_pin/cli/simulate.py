"""``scripts/simulate.py``: one leg's gait cycle simulated in MuJoCo (the virtual prototype).

The cylinders are position-servoed along the gait's cylinder lengths (hip fixed, stance load on
the foot, one settling cycle before the recorded one); the servo forces are compared with the
hand-derived model away from the gait's jumps, beside the paper's ADAMS range (-17.31..17.74 N).
``--csv`` writes the recorded cycle with the columns of ``scripts/gait.py``: the *simulated* foot
position, velocity and acceleration, the ground force, the simulated cylinder lengths and rates,
and the servo forces as ``tau_*``. ``--adams-check`` runs the validation gait and the straight gait
(step 0.6 m, lift 0.15 m) instead of the gait options.

Defaults: the paper's validation case (lateral, step 0.10 m, lift 0.20 m, swing 1 s, stance 1 s,
load 1200 N, height 0.80 m), 2001 samples.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..analysis.virtual_prototype import plot_checks, report, run_check, standard_checks
from ..errors import LegPinError
from ..model.params import default_parameters
from ..motion.gait import FootTrajectory
from ..motion.trajectory_csv import check_output_path, write_csv
from ._gait_options import add_gait_options, gait_spec


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit code (0 ok, 1 a target missed, 2 an error)."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_gait_options(parser)
    parser.add_argument("--csv", type=Path, default=None, help="write the simulated cycle to this CSV file")
    parser.add_argument("--figure", type=Path, default=None, help="draw the forces like the paper's Fig. 4 (PNG)")
    parser.add_argument(
        "--adams-check", action="store_true", help="run the validation and the straight gait (ignores gait options)"
    )
    args = parser.parse_args(argv)
    if args.adams_check and args.csv is not None:
        parser.error("--csv writes one gait: leave it out with --adams-check")
    try:
        for path in (args.csv, args.figure):
            if path is not None:
                check_output_path(path)
        if args.adams_check:
            checks = standard_checks(args.samples)
        else:
            checks = [run_check("gait", gait_spec(args), args.samples, default_parameters())]
        if args.csv is not None:
            c, sim = checks[0], checks[0].simulation
            traj = c.trajectory
            simulated = FootTrajectory(traj.t, sim.p, sim.v, sim.a, traj.f_ground, traj.stance, traj.spec)
            write_csv(args.csv, simulated, sim.lengths, sim.ldot, sim.tau)
        if args.figure is not None:
            plot_checks(checks, args.figure)
    except LegPinError as exc:
        message = " ".join(str(exc).split())
        print(f"simulate: error: {message}", file=sys.stderr)
        return 2
    print(report(checks))
    for path in (args.csv, args.figure):
        if path is not None:
            print(f"wrote {path}")
    return 0 if all(c.meets_targets for c in checks) else 1
