"""Sensitivity of the verdicts to the data the paper did not publish.

The whole study again with l7, l9, l10 x0.9 and x1.1, all masses x0.5 and x2, and the nominal
height 0.70-0.90 m, one change at a time.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from concurrent.futures import as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, replace
from typing import TextIO

from ..._util.children import process_pool
from ...errors import WorkerError
from ...model.params import LegParameters, resolve_parameters
from ._format import mm_text as _mm
from ._progress import Progress
from .claims import ClaimVerdict, judge_claims
from .results import StudyResults
from .settings import StudySettings
from .sweeps import run_study

#: Relative variations of the assumed lateral four-bar lengths.
GEOMETRY_FACTORS = (0.9, 1.1)


#: Factors on every mass and inertia.
MASS_FACTORS = (0.5, 2.0)


#: Nominal stance heights tried [m].
HEIGHTS_M = (0.70, 0.75, 0.85, 0.90)


def sensitivity_variants(params: LegParameters | None = None) -> list[tuple[str, LegParameters]]:
    """The parameter sets of the sensitivity study: the baseline, then one change at a time.

    l7, l9, l10 x0.9 and x1.1; every mass and inertia x0.5 and x2; nominal height 0.70, 0.75,
    0.85, 0.90 m.
    """
    params = resolve_parameters(params)
    g = params.geometry
    out = [("baseline", params)]
    for name in ("l7", "l9", "l10"):
        for f in GEOMETRY_FACTORS:
            value = getattr(g, name) * f
            out.append(
                (f"{name} x{f:g} ({_mm(value)})", params.replace(**{f"geometry__{name}": value}))
            )
    for f in MASS_FACTORS:
        out.append((f"masses x{f:g}", params.with_mass_scale(f)))
    for h in HEIGHTS_M:
        out.append((f"height {h:.2f} m", params.replace(nominal_height=h)))
    return out


@dataclass(frozen=True)
class SensitivityRow:
    """The study of one parameter set, reduced to verdicts and key numbers."""

    label: str
    verdicts: list[ClaimVerdict]
    results: StudyResults


def _variant_job(args) -> SensitivityRow:
    label, params, settings, model = args
    results = run_study(params, settings, model, label, stream=None, keep_series=False)
    return SensitivityRow(label, judge_claims(results), results.light())


def _indexed_variant_job(item) -> tuple[int, SensitivityRow]:
    k, task = item
    return k, _variant_job(task)


def light_settings(settings: StudySettings | None = None) -> StudySettings:
    """The study's settings at the sensitivity study's resolution.

    Args:
        settings: The full-resolution settings (default: :class:`StudySettings`).

    Returns:
        The same sweeps with 401 instants per Fig. 5 cycle, 256 nodes per trot, no convergence
        re-run.
    """
    settings = settings or StudySettings()
    return replace(settings, peak_samples=401, energy_samples=256, convergence=False)


def sensitivity_study(
    params: LegParameters | None = None,
    settings: StudySettings | None = None,
    model: str = "hand",
    jobs: int = 1,
    stream: TextIO | None = sys.stderr,
    variants: list[tuple[str, LegParameters]] | None = None,
) -> list[SensitivityRow]:
    """Verdicts of every claim for each variant of :func:`sensitivity_variants`.

    Args:
        params: Baseline parameters (default: the packaged ones).
        settings: Study settings (default: :func:`light_settings`).
        model: "hand" or "pinocchio".
        jobs: Worker processes (> 1 runs the variants in parallel).
        stream: Progress stream (None: silent).
        variants: Parameter sets to run (default: :func:`sensitivity_variants`).
    """
    settings = settings or light_settings()
    variants = variants if variants is not None else sensitivity_variants(params)
    tasks = [(label, p, settings, model) for label, p in variants]
    progress = Progress(f"sensitivity [{model}]", len(tasks), stream)
    rows: list[SensitivityRow | None] = [None] * len(tasks)
    if jobs > 1 and len(tasks) > 1:
        # Leaving the with block by an exception (an error, Ctrl-C, SIGTERM turned into an exception
        # by the command line) terminates the workers; they die with this process too, and a worker
        # that dies fails the study at once (concurrent.futures' broken pool) instead of hanging it.
        with process_pool(min(jobs, len(tasks)), "fork") as pool:
            futures = {
                pool.submit(_indexed_variant_job, item): item[0] for item in enumerate(tasks)
            }
            try:
                for future in as_completed(futures):
                    k, row = future.result()
                    rows[k] = row
                    progress.advance(1, tasks[k][0])
            except BrokenProcessPool:
                raise WorkerError(
                    "a sensitivity-study worker process died (killed, or out of memory); the study "
                    "stopped"
                ) from None
    else:
        for k, task in enumerate(tasks):
            rows[k] = _variant_job(task)
            progress.advance(1, task[0])
    progress.finish()
    return rows  # type: ignore[return-value]


def robust_claims(rows: Sequence[SensitivityRow]) -> dict[str, bool]:
    """Per claim, True if every variant gives the same verdict as the first row (the baseline)."""
    base = {v.claim: v.verdict for v in rows[0].verdicts}
    return {
        claim: all({v.claim: v.verdict for v in row.verdicts}[claim] == verdict for row in rows)
        for claim, verdict in base.items()
    }
