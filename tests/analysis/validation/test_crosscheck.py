"""The main job's library: both models compared level by level along the gaits, and a gait outside
the workspace refused.
"""

import pytest

from leg_pin.analysis.validation import crosscheck
from leg_pin.errors import WorkspaceError
from leg_pin.motion.gait import GaitSpec


def test_every_level_agrees_on_both_gaits():
    for name, spec in crosscheck.DEFAULT_CASES.items():
        result = crosscheck.run_case(name, spec, samples=201)
        assert result.passed, crosscheck.format_table([result])
        quantities = [c.quantity.split()[0] for c in result.checks]
        assert quantities == ["GV", "D", "T", "U", "l_dot", "tau", "foot"]
        for c in result.checks:
            assert c.scale > 0 and c.max_rel <= c.tolerance_rel
    table = crosscheck.format_table([result])
    assert "-17.31 ... +17.74 N" in table and "tau (cylinder forces) [N]" in table


def test_gait_outside_the_workspace_is_refused_before_any_output(tmp_path):
    with pytest.raises(WorkspaceError, match=r"t = 0 s .* phi >= phi_min"):
        crosscheck.run_case("wide", GaitSpec(step_m=0.8), samples=51)
