"""The claims of the paper's section 3 judged on a study run: one :class:`ClaimVerdict` per claim.

The peak-force claims 1-3 are :mod:`leg_pin.analysis.study.force_claims`, the energy claims 4a-4d
:mod:`leg_pin.analysis.study.energy_claims`; each reads the sweeps it needs, applies the criteria of
:mod:`leg_pin.analysis.study.criteria` and explains the verdict with the computed quantities (no
verdict is written by hand). :func:`judge_claims` runs them all. :func:`judge_supply_claims`
(:mod:`leg_pin.analysis.study.supply_claims`) judges the energy claims again with the supply-power
index eta_hyd, beside them (not part of :func:`judge_claims`' list).
"""

from __future__ import annotations

from .energy_claims import claim_4a, claim_4c, lift_claim
from .force_claims import claim_1, claim_2, claim_3
from .results import StudyResults
from .supply_claims import SupplyVerdict, judge_supply_claims
from .verdict import ClaimVerdict

__all__ = [
    "ClaimVerdict",
    "SupplyVerdict",
    "claim_1",
    "claim_2",
    "claim_3",
    "claim_4a",
    "claim_4c",
    "judge_claims",
    "judge_supply_claims",
    "lift_claim",
]


def judge_claims(results: StudyResults) -> list[ClaimVerdict]:
    """One verdict per claim of the paper, computed from the runs."""
    return [
        claim_1(results),
        claim_2(results),
        claim_3(results),
        claim_4a(results),
        lift_claim(results, "4b", "6b"),
        claim_4c(results),
        lift_claim(results, "4d", "7b"),
    ]
