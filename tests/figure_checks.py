"""What the figure tests check of every figure: its three file formats, a refused fourth, labelled
axes and distinct lines (imported as ``from figure_checks import ...``)."""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from leg_pin.errors import OutputPathError

#: The first bytes of each figure format (an SVG opens with its XML declaration, then <svg).
MAGIC = {".png": b"\x89PNG\r\n\x1a\n", ".pdf": b"%PDF-", ".svg": b"<svg"}
#: The one-line refusal of another extension: the extension and the three allowed ones named.
REFUSAL = r"'\.jpg' is not a figure format; end the path in \.png, \.pdf or \.svg"
#: A label with a quantity (a word of 3+ letters) and a unit in brackets, e.g. "force [kN]".
QUANTITY_AND_UNIT = re.compile(r"[A-Za-z]{3,}.*\[[^\]]+\]")


def assert_every_format(draw: Callable[[Path], Any], folder: Path, stem: str = "figure") -> None:
    """``draw(path)`` writes .png, .pdf and .svg files with their formats' headers, and refuses
    .jpg with one line naming it and the three allowed (writing nothing)."""
    for suffix, magic in MAGIC.items():
        path = folder / f"{stem}{suffix}"
        draw(path)
        head = path.read_bytes()[:400]
        assert head.startswith(magic) if suffix != ".svg" else magic in head, (suffix, head[:40])
    jpg = folder / f"{stem}.jpg"
    with pytest.raises(OutputPathError, match=REFUSAL) as refused:
        draw(jpg)
    assert "\n" not in str(refused.value) and not jpg.exists()


def capture_figures(monkeypatch: pytest.MonkeyPatch, module: Any) -> list[Any]:
    """Replace ``module.save_figure`` by a recorder: the figures it was given, in order (each
    path gets a placeholder file)."""
    figures: list[Any] = []

    def record(fig: Any, path: Path, *args: Any, **kwargs: Any) -> None:
        figures.append(fig)
        Path(path).write_bytes(b"recorded")

    monkeypatch.setattr(module, "save_figure", record)
    return figures


def labelled_axes_problems(fig: Any) -> list[str]:
    """Every axis with ticks whose label lacks a quantity and a unit in brackets, as text."""
    problems = []
    for ax in fig.axes:
        axes = [("x", ax.get_xlabel(), ax.get_xticks()), ("y", ax.get_ylabel(), ax.get_yticks())]
        if hasattr(ax, "get_zlabel"):
            axes.append(("z", ax.get_zlabel(), ax.get_zticks()))
        for name, label, ticks in axes:
            shown = name != "x" or ax.xaxis.get_tick_params().get("labelbottom", True)
            if len(ticks) == 0 or not shown:
                continue  # no values on this axis (a round-off sentence, a shared time axis)
            if not QUANTITY_AND_UNIT.search(label):
                problems.append(f"{ax.get_title()!r}: {name} label {label!r}")
    return problems
