"""The checks of a chosen design: what :mod:`.outputs` (the writer) runs and :mod:`.report` shows.

Both modules use these records, so they live below both; :mod:`.outputs` re-exports them.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class CrossCheck:
    """Forces of one design by the hand model and another model on the same samples.

    Attributes:
        model: The other model's registry name.
        samples: Samples compared.
        max_rel_error: max |tau_other - tau_hand| / max |tau_hand| [-].
        passed: Whether it is <= :data:`~leg_pin.design._files.CROSSCHECK_RTOL`.
    """

    model: str
    samples: int
    max_rel_error: float
    passed: bool


@dataclass(frozen=True)
class PrototypeCheck:
    """A chosen design's validation and straight gaits through the MuJoCo virtual prototype.

    Attributes:
        gait: "validation" or "straight" (at the design's own nominal stance height).
        max_force_difference_n: Per cylinder, largest |tau_MuJoCo - tau_hand| away from the jumps,
            (3,) [N].
        max_path_error_m: Largest distance of the simulated foot from its path [m].
        meets_targets: Within 17 N per cylinder and 1 mm.
    """

    gait: str
    max_force_difference_n: tuple[float, float, float]
    max_path_error_m: float
    meets_targets: bool
