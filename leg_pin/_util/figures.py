"""What every figure of leg_pin shares: its file formats, line styles, legends and round-off axes.

* :func:`figure_format`: a figure is written as PNG, PDF or SVG, chosen by the path's extension
  (:func:`leg_pin._util.atomic.save_figure`); any other extension is refused with one line.
* :func:`line_styles`: up to 40 (colour, line style) pairs, no two alike, so that more lines than
  matplotlib's 10 colours stay apart (the colours first, then the same colours dashed, ...).
* :func:`legend_outside`: a legend right of the axes or below them, never on the data.
* :func:`negligible` and :func:`roundoff_text`: a panel whose values are round-off shows a sentence
  saying how small they are, not a curve that reads as a signal.
* :func:`agreement_band`: y-limits that frame the samples a comparison includes, so that spikes
  in the windows it leaves out do not flatten the band.

Nothing here imports matplotlib at import time: the figure functions import it when they draw.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from ..errors import OutputPathError

#: The figure file formats by extension (matplotlib's back-end names).
FIGURE_FORMATS = {".png": "png", ".pdf": "pdf", ".svg": "svg"}
#: matplotlib's ten default colours ("tab10"), in its order.
COLOURS = (
    "tab:blue",
    "tab:orange",
    "tab:green",
    "tab:red",
    "tab:purple",
    "tab:brown",
    "tab:pink",
    "tab:gray",
    "tab:olive",
    "tab:cyan",
)
#: Line styles of :func:`line_styles`: solid for the first ten lines, then dashed, dash-dot, dotted.
LINESTYLES = ("-", "--", "-.", ":")
#: Relative size below which a difference is round-off: the models' cross-check tolerance [-].
ROUNDOFF_REL = 1e-9


def figure_format(path: str | Path) -> str:
    """The matplotlib format of a figure file, from its extension (case-insensitive).

    Args:
        path: The figure file.

    Returns:
        ``"png"``, ``"pdf"`` or ``"svg"``.

    Raises:
        OutputPathError: Another extension, or none; the message names it and the three allowed.
    """
    suffix = Path(path).suffix
    try:
        return FIGURE_FORMATS[suffix.lower()]
    except KeyError:
        given = f"'{suffix}'" if suffix else "no extension"
        raise OutputPathError(
            f"cannot write figure {path}: {given} is not a figure format; "
            "end the path in .png, .pdf or .svg"
        ) from None


def line_styles(count: int) -> list[tuple[str, str]]:
    """``count`` (colour, line style) pairs, no two alike: 10 colours solid, then dashed, ...

    Args:
        count: Number of lines, 0..40.

    Raises:
        ValueError: ``count`` outside 0..40.
    """
    most = len(COLOURS) * len(LINESTYLES)
    if not 0 <= count <= most:
        raise ValueError(f"line_styles gives 0..{most} distinct styles, asked for {count}")
    n = len(COLOURS)
    return [(COLOURS[k % n], LINESTYLES[k // n]) for k in range(count)]


def legend_outside(ax: Any, where: str = "right", **kwargs: Any) -> Any:
    """A legend of the axes' labelled artists, right of the axes or centred below them.

    Args:
        ax: matplotlib axes.
        where: ``"right"`` (top-aligned with the axes) or ``"below"`` (under the x-axis label).
        **kwargs: Further :meth:`matplotlib.axes.Axes.legend` arguments (``ncol``, ``fontsize``,
            ``handles``, ``title``...).

    Returns:
        The legend.

    Raises:
        ValueError: ``where`` is neither ``"right"`` nor ``"below"``.
    """
    if where == "right":
        place = {"loc": "upper left", "bbox_to_anchor": (1.02, 1.0)}
    elif where == "below":
        place = {"loc": "upper center", "bbox_to_anchor": (0.5, -0.16)}
    else:
        raise ValueError(f"legend_outside: where must be 'right' or 'below', got {where!r}")
    kwargs.setdefault("fontsize", 8)
    return ax.legend(**place, borderaxespad=0.0, **kwargs)


def negligible(values: npt.ArrayLike, scale: float, rel: float = ROUNDOFF_REL) -> bool:
    """Whether every value is round-off next to ``scale``: max |values| <= rel * scale.

    Args:
        values: The values (e.g. a difference of two models' forces) [any unit].
        scale: The size they are set against, in the same unit (e.g. the largest force).
        rel: Relative size of round-off [-].
    """
    v = np.abs(np.asarray(values, dtype=float))
    return bool(v.size == 0 or np.nanmax(v) <= rel * abs(float(scale)))


def roundoff_text(ax: Any, text: str, ylabel: str) -> None:
    """Replace a panel's curves by ``text``: its values are round-off, not a signal.

    The x-axis stays (a shared time axis keeps its ticks and label); the y-axis loses its ticks
    and keeps ``ylabel``, which should say that the panel is round-off.

    Args:
        ax: matplotlib axes (nothing drawn in it yet, or its lines are removed).
        text: What the values are, e.g. "the models agree to 6.5e-09 N (round-off)".
        ylabel: The y-axis label.
    """
    for line in list(ax.lines):
        line.remove()
    ax.grid(False)
    ax.set_yticks([])
    ax.set_ylim(0.0, 1.0)
    ax.set_ylabel(ylabel)
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", fontsize=9)


def agreement_band(
    values: npt.ArrayLike,
    included: npt.ArrayLike,
    margin: float = 0.15,
    floor: float = 1.0,
) -> tuple[float, float]:
    """y-limits framing the included samples of ``values`` (all columns) and zero, with a margin.

    Args:
        values: The plotted values, (N,) or (N, k) [any unit].
        included: Mask of the samples to frame, (N,).
        margin: Margin on each side, a fraction of the framed span [-].
        floor: Smallest framed span, in the values' unit (a band of exact agreement stays visible).

    Returns:
        (lower, upper) limits, in the values' unit.
    """
    v = np.asarray(values, dtype=float)
    keep = np.asarray(included, dtype=bool)
    inside = v[keep] if keep.any() else v
    lo = min(0.0, float(np.nanmin(inside))) if inside.size else 0.0
    hi = max(0.0, float(np.nanmax(inside))) if inside.size else 0.0
    span = hi - lo
    if span < floor:
        lo, hi = lo - 0.5 * (floor - span), hi + 0.5 * (floor - span)
        span = floor
    return lo - margin * span, hi + margin * span


def runs(mask: Sequence[bool] | np.ndarray) -> list[tuple[int, int]]:
    """The runs of True in a mask, as (first, last) index pairs (both included)."""
    m = np.asarray(mask, dtype=bool)
    if not m.any():
        return []
    edges = np.flatnonzero(np.diff(np.concatenate([[0], m.astype(np.int8), [0]])))
    return [(int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2], strict=True)]
