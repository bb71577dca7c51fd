"""The study package's public names: each importable from the package and defined where it says."""

from __future__ import annotations

import leg_pin.analysis.study as study


def test_every_public_name_is_importable_and_defined_in_a_submodule():
    assert len(study.__all__) == len(set(study.__all__))
    for name in study.__all__:
        obj = getattr(study, name)
        module = getattr(obj, "__module__", None)
        if module is not None:  # constants (FIGURES, REPORT_NAME) have none
            assert module.startswith("leg_pin.analysis.study."), (name, module)
            assert not hasattr(obj, "__path__")  # a function or class, not a submodule
