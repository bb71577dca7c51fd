"""The project's main job: the hand-derived model against Pinocchio along the paper's gaits.

Runs the paper's validation gait and a straight gait through the
hand-derived Lagrangian model and Pinocchio's constrained dynamics, prints their largest
differences per quantity, writes Fig. 4 and the gait CSVs into --out, and exits 1 if the models
disagree beyond tolerance. With --params the leg and its loops are built in memory from your
parameter file and the gaits run at its nominal height. On a terminal a progress bar on stderr
counts each gait's forces and checks (it shows only on a run longer than a second, e.g. with a large
--instants; none with --quiet).
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import time
import types
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from .._util.folder import folder_unit
from . import _options as opt
from ._paths import FolderOutput, check_outputs

#: The default gaits, ``leg_pin.analysis.validation.crosscheck.DEFAULT_CASES`` (not imported here,
#: it loads Pinocchio).
CASE_NAMES = ("validation_lateral", "straight")
#: Files written into --out (Fig. 4 and both models' CSVs of both default gaits).
OUTPUT_NAMES = (
    "fig4_cylinder_forces.png",  # first: the figure
    *(f"{case}_{model}.csv" for case in CASE_NAMES for model in ("hand", "pinocchio")),
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the output, count and parameter options.

    Args:
        parser: The subcommand's parser.
    """
    opt.add_out_option(parser, "out/crosscheck", "Fig. 4 and both models' gait CSVs (created)")
    opt.add_instants_option(parser, "instants per gait period")
    opt.add_params_option(parser)
    opt.add_quiet_option(parser)


def run(args: argparse.Namespace) -> int:
    """Compare the models along both gaits; write the outputs.

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0 if the models agree, 1 if they disagree beyond tolerance.
    """
    start = time.perf_counter()
    outputs = FolderOutput(args.out, OUTPUT_NAMES)
    check_outputs({"--out": outputs}, opt.input_files(args))
    from ..analysis.validation.fig4 import FigureWorker

    # The figure is drawn by a helper process (forked on Linux) that imports matplotlib and lays out
    # the axes while this one imports Pinocchio and the models (hence the imports here, after the
    # helper has started) and runs them; it gets the forces as soon as both models have them and
    # draws while this process compares the other levels and writes the CSVs. The folder is locked
    # and its files replaced as one unit (leg_pin._util.folder); the helper is stopped before the
    # staging folder is swapped in or removed.
    with (
        folder_unit(args.out, outputs.owns, f"--out {args.out}") as stage,
        FigureWorker(columns=len(CASE_NAMES)) as worker,
    ):
        from ..analysis.validation.crosscheck import (
            DEFAULT_CASES,
            format_table,
            run_cases,
            write_crosscheck_outputs,
        )

        params = opt.leg_parameters(args)
        leg = opt.closed_loop_leg(args, params)
        cases = {
            name: dataclasses.replace(spec, height_m=params.nominal_height)
            for name, spec in DEFAULT_CASES.items()
        }
        with _progress(2 * len(cases), opt.show_progress(args)) as bar:
            results = run_cases(
                cases,
                args.instants,
                leg=leg,
                params=params,
                forces_done=lambda columns: worker.submit(columns, stage / OUTPUT_NAMES[0]),
                step_done=bar.update,
            )
        print(format_table(results))
        written = write_crosscheck_outputs(results, stage, worker)
    for path in written:
        print(f"wrote {args.out / Path(path).name}")
    ok = all(r.passed for r in results)
    print(f"{'models agree' if ok else 'MODELS DISAGREE'} ({time.perf_counter() - start:.2f} s)")
    return 0 if ok else 1


@contextlib.contextmanager
def _progress(total: int, show: bool) -> Iterator[Any]:
    """The crosscheck's bar (each gait's forces, then its checks), or a silent stand-in.

    tqdm is imported only when a bar is drawn: the job stays under a second without it.
    """
    if not show:
        yield types.SimpleNamespace(update=lambda n=1: None)
        return
    from .._util.progress import progress_bar

    with progress_bar(total, "step", "crosscheck", show=True) as bar:
        yield bar
