"""``leg-pin design`` (``scripts/design.py``): multi-objective design of the leg (NSGA-II).

Runs locally or on Dask.

Searches the geometry (and, if the problem says so, the cylinder's bore, rod and supply pressure)
of the design problem (``leg_pin/data/design_problem.yaml``, or ``--problem``) for the designs
that minimise its objectives (by default the peak cylinder force over the paper's Fig. 5 gait set
and the energy index of the nominal trots; also the robot's peak supply flow or mean hydraulic
power over the trots), under the stroke, dead-point, workspace and hydraulic constraints.
Evaluations run on a local process pool over ``--workers`` cores (default: all), or on the Dask
scheduler at ``--scheduler ADDRESS``; the same ``--seed`` gives the same Pareto front on any
back-end. Writes into ``--out``: pareto.csv, front.png, one folder per Pareto
design (params.yaml for ``--params``, its URDF and loop sidecar) and report.md. A progress bar
goes to stderr; Ctrl-C stops and writes what finished (exit code 130).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .._util.folder import folder_unit
from ..design.backends.cluster import CONNECT_TIMEOUT_S, MAX_CONNECT_TIMEOUT_S, DaskBackend
from ..design.backends.factory import check_backend_options, make_backend
from ..design.backends.local import MAX_WORKERS, LocalBackend
from ..design.nsga2 import MAX_BUDGET, check_budget, check_seed, optimise
from ..design.outputs import (
    DESIGN_FOLDER_PATTERN,
    FRONT_PNG,
    PARETO_CSV,
    REPORT_NAME,
    write_outputs,
)
from ..design.problem import load_problem
from ..motion.bounds import Bound
from ._options import add_params_option, input_files, leg_parameters, number
from ._paths import FolderOutput, check_outputs


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The command's options.

    Args:
        parser: The parser to extend.
    """
    parser.add_argument(
        "--budget",
        type=int,
        default=480,
        metavar="N",
        help=f"design evaluations, 1..{MAX_BUDGET} (default %(default)s)",
    )
    parser.add_argument(
        "--seed",
        type=int,
        default=0,
        metavar="N",
        help="seed of the optimiser, >= 0 (default %(default)s)",
    )
    parser.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help=f"local worker processes, 1..{MAX_WORKERS} (default: every core)",
    )
    parser.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="Dask scheduler address (tcp://host:8786) instead of local",
    )
    parser.add_argument(
        "--connect-timeout",
        type=number(Bound(0.0, MAX_CONNECT_TIMEOUT_S, "s", lo_open=True), "connect_timeout"),
        default=None,
        metavar="SECONDS",
        help="with --scheduler: seconds allowed to reach the scheduler "
        "and complete its handshake, "
        f"(0, {MAX_CONNECT_TIMEOUT_S:g}] (default {CONNECT_TIMEOUT_S:g})",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=Path("out/design"),
        metavar="DIR",
        help="output folder (created; default %(default)s)",
    )
    parser.add_argument(
        "--problem",
        type=Path,
        default=None,
        metavar="PATH",
        help="design problem YAML (default: the packaged one)",
    )
    add_params_option(parser)
    parser.add_argument("--json", action="store_true", help="print the summary as JSON on stdout")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument(
        "--no-virtual-prototype",
        action="store_true",
        help="skip the MuJoCo virtual prototype of the chosen designs in the report "
        "(about 5 s per design)",
    )


def run(args: argparse.Namespace) -> int:
    """Run the optimisation and write the outputs.

    Args:
        args: Parsed options of :func:`add_arguments`.

    Returns:
        0 on success, 130 if interrupted (the outputs of what finished are written).

    Raises:
        LegPinError: Bad input (the command line turns it into exit 2).
    """
    check_backend_options(args.workers, args.scheduler, args.connect_timeout)
    check_budget(args.budget)
    check_seed(args.seed)
    outputs = FolderOutput(args.out, (PARETO_CSV, FRONT_PNG, REPORT_NAME), DESIGN_FOLDER_PATTERN)
    check_outputs({"--out": outputs}, input_files(args))
    base = leg_parameters(args) if args.params is not None else None
    problem = load_problem(args.problem, base)
    # the folder is locked from here on and replaced as a whole at the end (leg_pin._util.folder)
    with folder_unit(args.out, outputs.owns, f"--out {args.out}") as stage:
        backend: DaskBackend | LocalBackend | None = None
        try:
            backend = make_backend(args.workers, args.scheduler, args.connect_timeout)
            result = optimise(
                problem, args.budget, args.seed, backend, progress=None if not args.quiet else False
            )
        finally:
            if backend is not None:
                backend.close()
        summary = write_outputs(
            result, stage, virtual_prototype=not args.no_virtual_prototype, shown_as=args.out
        )
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        specs = problem.objective_specs
        baseline = summary["baseline"]
        print(
            f"{summary['evaluations']} evaluations, {summary['feasible_evaluations']} feasible, "
            f"{len(summary['pareto'])} Pareto designs; paper's design "
            + ", ".join(o.cli_text(baseline[o.name]).strip() for o in specs)
        )
        for entry in summary["pareto"]:
            mark = f"  <- {entry['chosen']}" if entry["chosen"] else ""
            columns = "  ".join(o.cli_text(entry[o.name]) for o in specs)
            print(f"  {columns}  {entry['params_file']}{mark}")
        for path in _files_written(args.out, outputs):  # not under --json: stdout is the JSON
            print(f"wrote {path}")
    if result.interrupted:
        print(
            "leg-pin design: interrupted: wrote the results of the evaluations that finished",
            file=sys.stderr,
        )
        return 130
    return 0


def _files_written(out: Path, outputs: FolderOutput) -> list[Path]:
    """The files of the run in ``out`` (the folder entries it owns, their files), sorted."""
    entries = sorted(p for p in out.iterdir() if outputs.owns(p.name))
    files = (f for p in entries for f in ([p] if p.is_file() else sorted(p.rglob("*"))))
    return [f for f in files if f.is_file()]
