"""Formatting for the study's verdicts, report and figures: millimetres, Markdown tables, labels."""

from __future__ import annotations

from collections.abc import Sequence

CYLINDER_LABELS = {"upper": "upper (AB)", "lower": "lower (CD)", "swing": "swing (KN)"}


def _cell(text) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def table(header: Sequence[str], rows: Sequence[Sequence]) -> list[str]:
    lines = [
        "| " + " | ".join(_cell(h) for h in header) + " |",
        "|" + "|".join("---" for _ in header) + "|",
    ]
    lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in rows]
    return lines


def mm_value(x: float) -> str:
    """A length as a whole number of millimetres, without the unit.

    Args:
        x: Length [m].

    Returns:
        E.g. "150" for 0.15.
    """
    return f"{1000 * x:.0f}"


def mm_text(x: float) -> str:
    """A length as a whole number of millimetres with the unit.

    Args:
        x: Length [m].

    Returns:
        E.g. "150 mm" for 0.15.
    """
    return f"{1000 * x:.0f} mm"
