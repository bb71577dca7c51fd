"""``scripts/study.py``: the paper's analyses (Fig. 5-7) reproduced and judged, with a sensitivity study.

Writes into the output folder (default out/study/): fig5_peak_forces.png, fig6_energy_straight.png,
fig7_energy_lateral.png, hydraulics.png and report.md (claims verdict table, peak-force, energy,
hydraulic and sensitivity tables, all computed from the runs). Progress goes to stderr on stages
that take more than a second; the verdicts are printed on stdout.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from dataclasses import replace
from pathlib import Path

from ..analysis.energy import MODELS
from ..analysis.study import (
    REPORT_NAME,
    StudySettings,
    judge_claims,
    light_settings,
    model_crosscheck,
    report_markdown,
    run_study,
    sensitivity_study,
    write_figures,
    write_report,
)
from ..errors import LegPinError
from ..model.params import default_parameters


def _output_folder(path: Path) -> Path:
    if path.exists() and not path.is_dir():
        raise LegPinError(f"output folder {path} exists and is not a folder")
    path.mkdir(parents=True, exist_ok=True)
    return path


def main(argv: list[str] | None = None) -> int:
    defaults = StudySettings()
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=Path("out/study"), help="output folder (default %(default)s)")
    parser.add_argument("--model", choices=MODELS, default="hand", help="dynamics model (default %(default)s)")
    parser.add_argument(
        "--peak-samples",
        type=int,
        default=defaults.peak_samples,
        help="instants per Fig. 5 gait cycle, both ends included (default %(default)s)",
    )
    parser.add_argument(
        "--energy-samples",
        type=int,
        default=defaults.energy_samples,
        help="quadrature nodes per trot period, multiple of 8 (default %(default)s)",
    )
    parser.add_argument("--no-sensitivity", action="store_true", help="skip the sensitivity study")
    parser.add_argument("--no-convergence", action="store_true", help="skip the doubled-nodes convergence run")
    parser.add_argument(
        "--jobs",
        type=int,
        default=min(2, os.cpu_count() or 1),
        help="worker processes for the sensitivity study (default %(default)s)",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")
    args = parser.parse_args(argv)
    stream = None if args.quiet else sys.stderr
    start = time.perf_counter()
    try:
        if args.jobs < 1:
            raise LegPinError(f"--jobs = {args.jobs} breaks the limit jobs >= 1")
        settings = replace(
            defaults,
            peak_samples=args.peak_samples,
            energy_samples=args.energy_samples,
            convergence=not args.no_convergence,
        )
        out = _output_folder(args.out)
        params = default_parameters()
        results = run_study(params, settings, args.model, "baseline", stream=stream)
        verdicts = judge_claims(results)
        timings = {"baseline sweeps": results.seconds}
        sensitivity = None
        if not args.no_sensitivity:
            t0 = time.perf_counter()
            sensitivity = sensitivity_study(params, light_settings(settings), args.model, args.jobs, stream)
            timings["sensitivity"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        crosscheck = model_crosscheck(results, "pinocchio" if args.model == "hand" else "hand")
        timings["model cross-check"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        figures = write_figures(results, out)
        timings["figures"] = time.perf_counter() - t0
        timings["total before writing the report"] = time.perf_counter() - start
        write_report(out / REPORT_NAME, report_markdown(results, verdicts, sensitivity, figures, timings, crosscheck))
    except LegPinError as exc:
        print(f"study: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    for v in verdicts:
        print(f"claim {v.claim:>2}: {v.verdict:<13} {v.model}")
    failures = results.failures()
    if failures:
        print(f"{len(failures)} sweep point(s) not evaluated (see the report)")
    print(f"wrote {out / REPORT_NAME} and {len(figures)} figures in {time.perf_counter() - start:.2f} s")
    return 0
