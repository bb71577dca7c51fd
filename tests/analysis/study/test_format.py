"""Text formatting of the study: millimetres and Markdown tables whose cells cannot break the
table."""

from __future__ import annotations

from leg_pin.analysis.study._format import CYLINDER_LABELS, mm_text, mm_value, table


def test_millimetres_are_rounded_to_whole_numbers():
    assert mm_value(0.15) == "150" and mm_text(0.0755) == "76 mm" and mm_value(0.0) == "0"


def test_table_escapes_pipes_and_newlines():
    lines = table(["a", "b|c"], [["x|y", "two\nlines"]])
    assert lines[0] == "| a | b\\|c |" and lines[1] == "|---|---|"
    assert lines[2] == "| x\\|y | two lines |"
    # every row has as many unescaped separators as the header
    assert {line.replace("\\|", "").count("|") for line in lines} == {3}


def test_cylinder_labels_name_each_cylinder_and_its_points():
    assert list(CYLINDER_LABELS) == ["upper", "lower", "swing"]
    assert CYLINDER_LABELS["lower"] == "lower (CD)"
