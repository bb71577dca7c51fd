"""The paper's section 3 study (Fig. 5-7): sweeps, claim verdicts, sensitivity, report, figures.

* :mod:`.settings`: the sweeps and resolutions (:class:`StudySettings`);
* :mod:`.sweeps`: running them (:func:`run_study`, :func:`peak_sweeps`, :func:`energy_sweeps`);
* :mod:`.results`: what a run gives (:class:`StudyResults` of :class:`Sweep` of :class:`PeakPoint` /
  :class:`EnergyPoint`);
* :mod:`.criteria`: the verdict criteria, pure functions of sampled curves;
* :mod:`.claims`: the verdicts (:func:`judge_claims`, one :class:`ClaimVerdict` per claim), from
  :mod:`.force_claims` (claims 1-3) and :mod:`.energy_claims` (4a-4d); :mod:`.verdict`: the verdict
  type; :mod:`.supply_claims`: claims 4a-4d again with the supply-power index eta_hyd
  (:func:`judge_supply_claims`);
* :mod:`.sensitivity`: the study again with the unpublished data varied (:func:`sensitivity_study`);
* :mod:`.report`, :mod:`.tables`, :mod:`.figures`: the Markdown report and the figures.
"""

from __future__ import annotations

from .claims import ClaimVerdict, SupplyVerdict, judge_claims, judge_supply_claims
from .figures import FIGURES, write_figures
from .report import REPORT_NAME, report_markdown, write_report
from .results import EnergyPoint, PeakPoint, StudyResults, Sweep
from .sensitivity import SensitivityRow, light_settings, robust_claims, sensitivity_study
from .settings import StudySettings
from .sweeps import energy_sweeps, model_crosscheck, peak_sweeps, run_study

__all__ = [
    "FIGURES",
    "REPORT_NAME",
    "ClaimVerdict",
    "EnergyPoint",
    "PeakPoint",
    "SensitivityRow",
    "StudyResults",
    "StudySettings",
    "SupplyVerdict",
    "Sweep",
    "energy_sweeps",
    "judge_claims",
    "judge_supply_claims",
    "light_settings",
    "model_crosscheck",
    "peak_sweeps",
    "report_markdown",
    "robust_claims",
    "run_study",
    "sensitivity_study",
    "write_figures",
    "write_report",
]
