"""The paper's analyses (Fig. 5-7) reproduced and judged, with a sensitivity study.

Writes into the output folder (default out/study/): fig5_peak_forces.png, fig6_energy_straight.png,
fig7_energy_lateral.png, hydraulics.png and report.md (claims verdict table, peak-force, energy,
hydraulic and sensitivity tables, all computed from the runs). On a terminal a progress bar on
stderr counts each stage's cases (the sweeps' gaits and trots, the sensitivity study's variants)
once it lasts a second (none with --quiet); the verdicts are printed on stdout, then one
``wrote PATH`` line per file. --params studies your own leg.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import TextIO

from .._util.folder import folder_unit
from ..analysis.study import StudySettings
from ..model.params import LegParameters
from ..motion.gait import MAX_INSTANTS
from . import _options as opt
from ._paths import FolderOutput, check_outputs

#: Most worker processes of the sensitivity study.
MAX_JOBS = 64
#: The value of ``--workers``: a count in 1..MAX_JOBS.
_WORKERS = opt.count(1, MAX_JOBS)


def _former_jobs(text: str) -> int:
    """The value of ``--jobs``, the hidden former name of ``--workers``: parsed as ``--workers``.

    (A function of its own: the range is the one ``--workers`` documents in its help; this hidden
    alias has no help to print it in.)
    """
    return _WORKERS(text)


_former_jobs.__name__ = "int"  # argparse's "invalid int value: 'x'"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the output, model, count, parallelism and parameter options.

    Args:
        parser: The subcommand's parser.
    """
    defaults = StudySettings()
    opt.add_out_option(parser, "out/study", "figures and report.md (created)")
    opt.add_model_option(parser, timed=False)  # the sweeps evaluate scattered instants
    peak_instants = opt.count(2, MAX_INSTANTS)
    parser.add_argument(
        "--peak-instants",
        dest="peak_instants",
        type=peak_instants,
        default=defaults.peak_samples,
        metavar="N",
        help=f"instants per Fig. 5 gait cycle, both ends included, 2..{MAX_INSTANTS} "
        "(default %(default)s)",
    )
    opt.add_nodes_option(parser, default=defaults.energy_samples)
    parser.add_argument("--no-sensitivity", action="store_true", help="skip the sensitivity study")
    parser.add_argument(
        "--no-convergence", action="store_true", help="skip the doubled-nodes convergence run"
    )
    parser.add_argument(
        "--workers",
        type=_WORKERS,
        default=min(2, os.cpu_count() or 1),
        metavar="N",
        help=f"worker processes for the sensitivity study, 1..{MAX_JOBS} (default %(default)s)",
    )
    # The former name, still accepted (hidden): the same value as --workers, named in its errors.
    parser.add_argument(
        "--jobs",
        dest="workers",
        type=_former_jobs,
        default=argparse.SUPPRESS,
        help=argparse.SUPPRESS,
    )
    opt.add_quiet_option(parser)
    opt.add_params_option(parser)


def run(args: argparse.Namespace) -> int:
    """Run the study, judge the claims, write the figures and the report.

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0.
    """
    from .._util.progress import ending_bars
    from ..analysis.study import FIGURES, REPORT_NAME

    stream = sys.stderr if opt.show_progress(args) else None
    start = time.perf_counter()
    settings = replace(
        StudySettings(),
        peak_samples=args.peak_instants,
        energy_samples=args.nodes,
        convergence=not args.no_convergence,
    )
    outputs = FolderOutput(args.out, (REPORT_NAME, *FIGURES.values()))
    check_outputs({"--out": outputs}, opt.input_files(args))
    params = opt.leg_parameters(args)
    # locked, replaced as one unit; a bar a stage left open is ended before an interruption's line
    with ending_bars(), folder_unit(args.out, outputs.owns, f"--out {args.out}") as stage:
        verdicts, failures = _run(args, params, settings, stream, start, stage)
    for v in verdicts:
        print(f"claim {v.claim:>2}: {v.verdict:<13} {v.model}")
    if failures:
        print(f"{len(failures)} sweep point(s) not evaluated (see the report)")
    print(f"done in {time.perf_counter() - start:.2f} s")
    for name in (REPORT_NAME, *FIGURES.values()):
        print(f"wrote {args.out / name}")
    return 0


def _run(
    args: argparse.Namespace,
    params: LegParameters,
    settings: StudySettings,
    stream: TextIO | None,
    start: float,
    out: Path,
) -> tuple[list, list]:
    """The study's runs, its figures and report written into ``out``; (verdicts, failed points)."""
    from ..analysis.study import (
        REPORT_NAME,
        judge_claims,
        light_settings,
        model_crosscheck,
        report_markdown,
        run_study,
        sensitivity_study,
        write_figures,
        write_report,
    )

    results = run_study(params, settings, args.model, "baseline", stream=stream)
    verdicts = judge_claims(results)
    timings = {"baseline sweeps": results.seconds}
    sensitivity = None
    if not args.no_sensitivity:
        t0 = time.perf_counter()
        sensitivity = sensitivity_study(
            params, light_settings(settings), args.model, args.workers, stream
        )
        timings["sensitivity"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    crosscheck = model_crosscheck(results, "pinocchio" if args.model == "hand" else "hand")
    timings["model cross-check"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    figures = write_figures(results, out)
    timings["figures"] = time.perf_counter() - t0
    timings["total before writing the report"] = time.perf_counter() - start
    write_report(
        out / REPORT_NAME,
        report_markdown(results, verdicts, sensitivity, figures, timings, crosscheck),
    )
    return list(verdicts), list(results.failures())
