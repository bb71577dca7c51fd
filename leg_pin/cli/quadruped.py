"""The whole quadruped trotting, against the fixed-hip single-leg analysis and the HyQ baseline.

Fixed-hip single-leg analysis against the whole-robot inverse dynamics with the trunk carried,
and the HyQ serial-leg baseline; writes a Markdown report
(``quadruped_report.md``) and a JSON summary (``quadruped_summary.json``) into --out.

Main case (trot options; default: straight, step 0.6 m, lift 0.10 m, period 1 s, the paper's
Fig. 6b step): per-leg peak cylinder forces and energies with the trunk fixed (hips fixed, the
paper's analysis) and moving (stance feet not slipping), the energy index eta and the unbalanced
base wrench. Sweep (unless --no-sweep): the energy sweeps of Fig. 6a (straight, lift 0.10 m, steps
0.1-0.9 m) and Fig. 7a (lateral, lift 0.05 m, steps 0.05-0.25 m). HyQ (unless --no-hyq):
``leg_pin.baselines.hyq.compare_with_hybrid`` on the same sweeps. On a terminal a progress bar on
stderr counts the stages (the main case, each sweep trot, HyQ; none with --quiet); stdout gets the
headline and one ``wrote PATH`` line per file. --params / --quadruped-params: your own leg /
trunk, built in memory.
"""

from __future__ import annotations

import argparse
import json

from .._util.folder import folder_unit
from ..analysis.quadruped.report import REPORT_NAME, SUMMARY_NAME
from ..motion.gait import MAX_INSTANTS
from ..motion.quadrature import DEFAULT_NODES
from ..quadruped.dynamics import PEAK_SAMPLES
from . import _options as opt
from ._finite import require_finite
from ._paths import FolderOutput, check_outputs

#: Most peak-search instants per period: the largest even count within the instants' limit.
MAX_PEAK_INSTANTS = MAX_INSTANTS // 2 * 2


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the output, trot, count, switch and parameter options.

    Args:
        parser: The subcommand's parser.
    """
    opt.add_out_option(parser, "quadruped_out", f"{REPORT_NAME} and {SUMMARY_NAME} (created)")
    opt.add_gait_options(parser, "quadruped")
    opt.add_nodes_option(parser, default=DEFAULT_NODES)
    peak_instants = opt.count(2, MAX_PEAK_INSTANTS, multiple=2)
    parser.add_argument(
        "--peak-instants",
        dest="peak_instants",
        type=peak_instants,
        default=PEAK_SAMPLES,
        metavar="N",
        help="peak-search instants per period, an even number (the switch at T/2 on the grid) in "
        f"2..{MAX_PEAK_INSTANTS} (default %(default)d)",
    )
    parser.add_argument("--no-sweep", action="store_true", help="skip the Fig. 6a / 7a sweeps")
    parser.add_argument("--no-hyq", action="store_true", help="skip the HyQ baseline")
    opt.add_quiet_option(parser)
    opt.add_params_option(parser)
    opt.add_quadruped_params_option(parser)


def run(args: argparse.Namespace) -> int:
    """Build the report in the library, write it and the summary, print the headline.

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0.
    """
    from .._util.atomic import write_atomic
    from .._util.progress import progress_bar
    from ..analysis.quadruped import build_report
    from ..analysis.quadruped.report import sweep_trots

    outputs = FolderOutput(args.out, (REPORT_NAME, SUMMARY_NAME))
    check_outputs({"--out": outputs}, opt.input_files(args))
    params = opt.leg_parameters(args)
    trot = opt.trot_spec(args, params)
    robot = opt.quadruped_robot(args, params)
    # stages: the main case, each sweep trot, HyQ (build_report reports each one it finishes)
    stages = 1 + (0 if args.no_sweep else len(sweep_trots(trot.period_s, trot.height_m)))
    stages += 0 if args.no_hyq else 1
    show = opt.show_progress(args)
    # the folder is locked from here on; both files are replaced together at the end
    with (
        folder_unit(args.out, outputs.owns, f"--out {args.out}") as stage,
        progress_bar(stages, "stage", "quadruped", show=show) as bar,
    ):
        report, summary = build_report(
            robot,
            trot,
            nodes=args.nodes,
            peak_instants=args.peak_instants,
            sweep=not args.no_sweep,
            hyq=not args.no_hyq,
            progress=lambda text: bar.update(1),
        )
        bar.close()  # the bar's line ended before the files are written and named
        # peak_change is nan by definition where a fixed-trunk peak is round-off
        # (TrunkComparison.peak_change)
        require_finite(summary, "quadruped summary", undefined=("peak_change",))
        write_atomic(stage / REPORT_NAME, report)
        write_atomic(stage / SUMMARY_NAME, json.dumps(summary, indent=2) + "\n")
    m = summary["main"]
    print(
        f"eta fixed {m['fixed']['eta']:.4f}, moving {m['moving']['eta']:.4f} "
        f"({100 * m['eta_change']:+.2f} %); "
        f"peak unbalanced base force {m['moving']['base_force_peak_n']:.0f} N, moment "
        f"{m['moving']['base_moment_peak_nm']:.0f} N m"
    )
    print(f"wrote {args.out / REPORT_NAME}")
    print(f"wrote {args.out / SUMMARY_NAME}")
    return 0
