"""The verdict on one claim (:class:`ClaimVerdict`) and what the paper says (:data:`CLAIM_TEXT`)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from .criteria import UNTESTED


@dataclass(frozen=True)
class ClaimVerdict:
    """The verdict on one claim of the paper.

    Attributes:
        claim: Identifier ("1", "2", "3", "4a" ... "4d").
        paper: What the paper says.
        model: What this model gives, with numbers.
        verdict: HOLDS, PARTLY, FAILS or UNTESTED.
        why: The reason, from the computed quantities.
        parts: Name -> True/False of each tested part (None: it could not be tested).
    """

    claim: str
    paper: str
    model: str
    verdict: str
    why: str
    parts: Mapping[str, bool | None]


#: What the paper says, per claim (section 3, as restated in the project's paper notes).
CLAIM_TEXT = {
    "1": (
        "All three cylinders reach their maximum force at the instant of touchdown, independent of "
        "the lift height (Fig. 5)."
    ),
    "2": (
        "Straight walking (lift 150 mm, step up to 900 mm): swing cylinder force 0; both planar "
        "cylinders' peak forces increase with the step; the upper one flattens at 700-900 mm."
    ),
    "3": (
        "Lateral walking (lift 200 mm, step up to 250 mm): the swing cylinder's peak force grows "
        "almost linearly with the step and is the largest of the three."
    ),
    "4a": "Fig. 6a, straight, lift 100 mm, step 100-900 mm: eta decreases, flat at 700-900 mm.",
    "4b": "Fig. 6b, straight, step 600 mm, lift 50-300 mm: eta increases with the lift.",
    "4c": (
        "Fig. 7a, lateral, lift 50 mm, step 50-250 mm: eta falls to a minimum near 100 mm, "
        "then rises."
    ),
    "4d": (
        "Fig. 7b, lateral, fixed step (100 mm here), lift 50-250 mm: eta increases with the lift."
    ),
}


def too_few_points(claim: str, evaluated: int) -> ClaimVerdict:
    """The verdict on a claim whose sweep has fewer points evaluated than its test needs: UNTESTED.

    Args:
        claim: Identifier of the claim (a key of :data:`CLAIM_TEXT`).
        evaluated: Points of the sweep that were evaluated.

    Returns:
        The UNTESTED verdict, saying how many points there were.
    """
    return ClaimVerdict(
        claim, CLAIM_TEXT[claim], f"only {evaluated} points evaluated", UNTESTED, "", {}
    )
