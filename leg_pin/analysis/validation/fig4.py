"""The paper's Fig. 4: the three cylinder forces over the gait cycle from both models.

One column per gait: the three cylinders' forces by both models (stance shaded), and below them
the models' difference. A difference that is round-off (at most 1e-9 of the largest force, as
between the hand-derived and the Pinocchio model) is given as a sentence, not drawn as a curve;
otherwise its y-limits frame the samples the comparison keeps, and the samples it leaves out
(``excluded``: the MuJoCo check's windows after the gait's jumps) are shaded in every panel and not
drawn in the difference panel, whose title says how far the difference reaches there. A cylinder
without force in a gait (the swing cylinder in straight walking) keeps a flat zero at the column's
scale and a sentence. One legend below the axes; the file is PNG, PDF or SVG by its extension.

Drawing needs matplotlib, whose import alone costs about half a second. :class:`FigureWorker`
starts a helper process that imports it and lays out the axes while the caller computes, then draws
the curves while the caller writes its other files, so the two cores of a small machine overlap the
work. On Linux the helper is forked from the caller (numpy and leg_pin already imported,
:mod:`._forked`), elsewhere it is ``python -m leg_pin.analysis.validation.fig4``, which imports
only numpy, matplotlib and this module. It reads the cases as one ``.npz`` from a pipe, in a thread
so that the caller never waits for it, and is always ended by the caller; once the figure is on
disk it exits without the interpreter's tear-down. The figure is the same, byte for byte, however
it is drawn (the axes' frame first, then the cases: :func:`plot_cylinder_forces` draws it that way
too).
"""

from __future__ import annotations

import io
import os
import subprocess
import sys
import threading
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, BinaryIO, cast

import numpy as np

from ..._util.atomic import save_figure
from ..._util.figures import agreement_band, negligible, roundoff_text, runs
from ...errors import LegPinError
from ._forked import ForkedHelper, HelperTimeout

#: How long the caller waits for the helper to finish drawing [s].
WORKER_TIMEOUT_S = 120.0
#: Seconds a stopped helper gets to remove its temporary file before it is killed.
STOP_TIMEOUT_S = 5.0


#: Legend label of the model compared with the hand-derived one, unless a case names another.
DEFAULT_LABEL = "Pinocchio (constrained RNEA)"
#: A cylinder whose force in both models stays below this share of the column's largest force
#: carries none in that gait (the swing cylinder in straight walking): its panel says so [-].
IDLE_REL = 1e-6
#: Colours and line styles of the difference curves per cylinder (apart from the models' blue and
#: orange; two that coincide stay visible).
DIFFERENCE_STYLES = (("tab:purple", "-"), ("tab:brown", "--"), ("tab:green", "-."))
#: Shading of the stance phase and of the samples a comparison leaves out.
STANCE_SHADE = {"color": "0.9", "zorder": 0}
EXCLUDED_SHADE = {"color": "tab:red", "alpha": 0.22, "lw": 0, "zorder": 0}


def force_case(
    name: str,
    title: str,
    t,
    stance,
    tau_pinocchio,
    tau_hand,
    label: str = DEFAULT_LABEL,
    excluded=None,
    excluded_label: str = "left out of the comparison",
) -> dict[str, np.ndarray | str]:
    """One column of the figure.

    Args:
        name: Case name.
        title: Column title (gait description).
        t: Instants, (N,) [s].
        stance: Stance mask, (N,).
        tau_pinocchio: Cylinder forces of the Pinocchio model, (N, 3) [N].
        tau_hand: Cylinder forces of the hand-derived model, (N, 3) [N].
        label: Legend label of the model behind ``tau_pinocchio`` (e.g. the MuJoCo virtual
            prototype).
        excluded: Mask of the samples the comparison leaves out, (N,) (default: none); they are
            shaded, and the difference panel's y-limits frame the other samples.
        excluded_label: Legend label of the shaded excluded samples.
    """
    t = np.asarray(t, dtype=float)
    return {
        "name": name,
        "title": title,
        "t": t,
        "stance": np.asarray(stance, dtype=bool),
        "tau_pinocchio": np.asarray(tau_pinocchio, dtype=float),
        "tau_hand": np.asarray(tau_hand, dtype=float),
        "label": label,
        "excluded": (
            np.zeros(t.shape, dtype=bool) if excluded is None else np.asarray(excluded, dtype=bool)
        ),
        "excluded_label": excluded_label,
    }


def _cylinder_names(cylinders: Sequence[str] | None) -> tuple[str, ...]:
    if cylinders is None:
        from ...model.kinematics import CYLINDERS  # here: the helper process gets them as arguments

        return tuple(CYLINDERS)
    return tuple(cylinders)


def _layout(columns: int, cylinders: Sequence[str]) -> tuple[Any, np.ndarray]:
    """The figure's frame without the data: axes, grids, the labels that do not depend on a case."""
    from matplotlib.figure import Figure  # no pyplot: nothing interactive, faster start-up

    fig = Figure(figsize=(6.5 * columns, 10.5))
    axes = fig.subplots(
        len(cylinders) + 1,
        columns,
        sharex="col",
        squeeze=False,
        gridspec_kw={"height_ratios": [1.0] * len(cylinders) + [0.8]},
    )
    for col in range(columns):
        for j, name in enumerate(cylinders):
            axes[j, col].set_ylabel(f"{name} cylinder force [N]")
        axes[-1, col].set_xlabel("time t [s]")
        for ax in axes[:, col]:
            ax.grid(True, alpha=0.3)
            ax.ticklabel_format(axis="y", style="plain", useOffset=False)
    fig.subplots_adjust(left=0.09, right=0.98, top=0.94, bottom=0.1, hspace=0.2, wspace=0.25)
    return fig, axes


def _shade(ax: Any, case: dict, stance: bool) -> None:
    """The stance phase (if ``stance``) and the excluded samples' windows, behind the curves."""
    t, label = case["t"], str(case.get("excluded_label", ""))
    if stance and case["stance"].any():
        ax.axvspan(t[case["stance"]][0], t[case["stance"]][-1], label="stance", **STANCE_SHADE)
    for first, last in runs(case.get("excluded", np.zeros(t.shape, dtype=bool))):
        end = t[min(last + 1, t.size - 1)]  # the window reaches the next (included) sample
        ax.axvspan(t[first], max(end, t[last]), label=label, **EXCLUDED_SHADE)


def _draw_forces(axes: np.ndarray, case: dict, cylinders: Sequence[str]) -> None:
    """The two models' forces, one cylinder per panel; an idle cylinder's panel says so."""
    t, label = case["t"], str(case.get("label", DEFAULT_LABEL))
    both = np.abs(np.concatenate([case["tau_pinocchio"], case["tau_hand"]]))
    scale = float(both.max()) if both.size else 0.0
    for j, name in enumerate(cylinders):
        ax = axes[j]
        ax.plot(t, case["tau_pinocchio"][:, j], lw=2.5, color="tab:blue", label=label)
        ax.plot(
            t,
            case["tau_hand"][:, j],
            lw=1.0,
            ls="--",
            color="tab:orange",
            label="hand-derived Lagrangian",
        )
        _shade(ax, case, stance=True)
        largest = float(both[:, j].max()) if both.size else 0.0
        if scale > 0 and negligible(both[:, j], scale, IDLE_REL):
            ax.set_ylim(-0.05 * scale, 0.05 * scale)  # a flat zero at the column's scale
            size = "= 0 N" if largest == 0 else f"<= {largest:.1e} N"
            ax.text(
                0.5,
                0.8,
                f"no {name} cylinder force in this gait: |tau| {size} in both models",
                transform=ax.transAxes,
                ha="center",
                fontsize=8,
            )


def _newtons(value: float) -> str:
    return "0 N" if value == 0 else f"{value:.1e} N"


def _difference_text(case: dict, cylinders: Sequence[str], name: str, scale: float) -> str:
    """The sentence of a difference panel whose values are round-off."""
    diff = np.abs(case["tau_hand"] - case["tau_pinocchio"])
    largest = diff.max(axis=0) if diff.size else np.zeros(len(cylinders))
    worst = float(largest.max())
    share = f"{worst / scale:.0e} of the largest force" if scale > 0 else "no force at all"
    per = ", ".join(f"{c} {_newtons(v)}" for c, v in zip(cylinders, largest, strict=True))
    return (
        f"hand-derived and {name} forces agree to {_newtons(worst)}\n"
        f"({share}: round-off, not drawn)\nlargest |difference|: {per}"
    )


def _draw_difference(ax: Any, case: dict, cylinders: Sequence[str]) -> None:
    """The difference of the models: a sentence if it is round-off, else curves.

    The curves' y-limits frame the compared samples; the excluded windows are shaded and not
    drawn, and the panel's title says how far the difference reaches in them.
    """
    name = str(case.get("label", DEFAULT_LABEL)).split(" (")[0]
    diff = case["tau_hand"] - case["tau_pinocchio"]
    both = np.abs(np.concatenate([case["tau_pinocchio"], case["tau_hand"]]))
    scale = float(both.max()) if both.size else 0.0
    if negligible(diff, scale):
        roundoff_text(
            ax, _difference_text(case, cylinders, name, scale), f"hand - {name}\n(round-off)"
        )
        return
    t = case["t"]
    excluded = np.asarray(case.get("excluded", np.zeros(t.shape, dtype=bool)), dtype=bool)
    shown = np.where(excluded[:, None], np.nan, diff)  # the left-out samples are not drawn
    for j, cyl in enumerate(cylinders):
        colour, style = DIFFERENCE_STYLES[j % len(DIFFERENCE_STYLES)]
        ax.plot(t, shown[:, j], lw=1.1, color=colour, ls=style, label=f"difference, {cyl} cylinder")
    _shade(ax, case, stance=False)
    lo, hi = agreement_band(diff, ~excluded)
    ax.set_ylim(lo, hi)
    ax.set_ylabel(f"force difference\nhand - {name} [N]")
    if excluded.any():
        ax.set_title(
            "not drawn in the red windows, where it reaches "
            f"{diff[excluded].min():+,.0f} .. {diff[excluded].max():+,.0f} N",
            fontsize=8,
        )


def _figure_legend(fig: Any, axes: np.ndarray) -> None:
    """One legend for the whole figure, below the axes: every label once, in drawing order."""
    entries: dict[str, Any] = {}
    for ax in axes.T.flat:  # column by column: the models, the shading, then the differences
        for handle, text in zip(*ax.get_legend_handles_labels(), strict=True):
            entries.setdefault(text, handle)
    if entries:
        fig.legend(
            list(entries.values()),
            list(entries),
            loc="lower center",
            bbox_to_anchor=(0.5, 0.0),
            ncol=min(4, len(entries)),
            fontsize=8,
            frameon=False,
        )


def _draw_cases(axes: np.ndarray, cases: list[dict], cylinders: Sequence[str]) -> None:
    """The cases' curves, shading, titles and the legend into a :func:`_layout` frame."""
    for col, case in enumerate(cases):
        _draw_forces(axes[:-1, col], case, cylinders)
        _draw_difference(axes[-1, col], case, cylinders)
        axes[0, col].set_title(f"{case['name']}: {case['title']}", fontsize=10)
    _figure_legend(axes[0, 0].figure, axes)


def plot_cylinder_forces(
    cases: list[dict], path: str | Path, cylinders: Sequence[str] | None = None
) -> None:
    """Draw the figure of ``cases`` (see :func:`force_case`) and write it atomically.

    Args:
        cases: The columns, one :func:`force_case` each.
        path: Destination ``.png``, ``.pdf`` or ``.svg`` (by its extension); its folder must exist.
        cylinders: Names of the three cylinders, in the columns' order of ``tau`` (default:
            :data:`leg_pin.model.kinematics.CYLINDERS`).
    """
    names = _cylinder_names(cylinders)
    fig, axes = _layout(len(cases), names)
    _draw_cases(axes, cases, names)
    save_figure(fig, path)


def _pack(cases: list[dict], path: Path) -> bytes:
    arrays: dict[str, np.ndarray] = {"path": np.array(str(path)), "count": np.array(len(cases))}
    for k, case in enumerate(cases):
        for key, value in case.items():
            arrays[f"{k}/{key}"] = np.asarray(value)
    buffer = io.BytesIO()
    # numpy's stub types savez's **kwds alongside its bool keyword allow_pickle, which a str-keyed
    # mapping could name; these keys ("path", "count", "<k>/<key>") never do.
    np.savez(buffer, **cast("dict[str, Any]", arrays))
    return buffer.getvalue()


def _unpack(data: bytes) -> tuple[list[dict], Path]:
    with np.load(io.BytesIO(data), allow_pickle=False) as z:
        cases = []
        for k in range(int(z["count"])):
            keys = ("t", "stance", "tau_pinocchio", "tau_hand", "excluded")
            case = {key: z[f"{k}/{key}"] for key in keys}
            for key in ("name", "title", "label", "excluded_label"):
                case[key] = str(z[f"{k}/{key}"])
            cases.append(case)
        return cases, Path(str(z["path"]))


#: Whether :class:`FigureWorker` forks its helper by default (Linux): the child starts with this
#: process's modules (numpy, leg_pin) imported. Elsewhere it starts a fresh interpreter (macOS's
#: system libraries are not safe to use in a forked child).
FORK_BY_DEFAULT = sys.platform.startswith("linux")


class FigureWorker:
    """A helper process that draws the figure; use as a context manager.

    Start it before the computation (it imports matplotlib meanwhile), then call :meth:`submit` and
    :meth:`wait`. Leaving the ``with`` block ends the process whatever happened.

    Args:
        columns: The number of cases the figure will have, if known: the helper then lays out the
            axes while the caller computes (0: once the cases arrive).
        fork: Fork the helper from this process (``None``: :data:`FORK_BY_DEFAULT`) rather than
            start ``python -m leg_pin.analysis.validation.fig4``.
    """

    def __init__(self, columns: int = 0, fork: bool | None = None) -> None:
        """Prepare a worker; the process starts on entering the ``with`` block."""
        self._columns = int(columns)
        self._fork = FORK_BY_DEFAULT if fork is None else bool(fork)
        self._process: subprocess.Popen | ForkedHelper | None = None

    def __enter__(self) -> FigureWorker:
        """Start the helper process.

        Returns:
            This worker.
        """
        argv = [str(os.getpid()), str(self._columns), *_cylinder_names(None)]
        if self._fork:
            self._process = ForkedHelper(lambda stream: _serve(argv, stream))
        else:
            self._process = subprocess.Popen(
                [sys.executable, "-m", "leg_pin.analysis.validation.fig4", *argv],
                stdin=subprocess.PIPE,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.PIPE,
            )
        return self

    @property
    def submitted(self) -> bool:
        """Whether the cases were handed to the helper (:meth:`submit`)."""
        return self._process is not None and self._process.stdin is None

    def submit(self, cases: list[dict], path: str | Path) -> None:
        """Hand the cases to the helper, which starts drawing; returns at once."""
        if self._process is None or self._process.stdin is None:
            raise LegPinError("figure worker is not running (use it as a context manager)")
        stdin, self._process.stdin = self._process.stdin, None  # communicate() must not touch it
        try:
            stdin.write(_pack(cases, Path(path).resolve()))
            stdin.close()
        except BrokenPipeError:  # the helper died; wait() reports why
            pass

    def wait(self) -> None:
        """Wait until the figure is written.

        Raises:
            LegPinError: The helper failed (its error message is included) or timed out.
        """
        process = self._process
        if process is None:
            raise LegPinError("figure worker is not running (use it as a context manager)")
        try:
            _, err = process.communicate(timeout=WORKER_TIMEOUT_S)
        except (subprocess.TimeoutExpired, HelperTimeout):
            process.kill()
            raise LegPinError(
                f"figure worker did not finish within {WORKER_TIMEOUT_S:g} s"
            ) from None
        if process.returncode != 0:
            lines = err.decode(errors="replace").strip().splitlines()
            raise LegPinError(
                f"figure worker failed: {lines[-1] if lines else f'exit code {process.returncode}'}"
            )

    def __exit__(self, *exc: object) -> None:
        """End the helper process if it still runs (whatever happened in the ``with`` block).

        Args:
            *exc: The exception type, value and traceback of the ``with`` block (ignored).
        """
        process = self._process
        if process is not None and process.poll() is None:
            process.terminate()  # SIGTERM: a write in progress removes its temporary file first
            try:
                process.wait(timeout=STOP_TIMEOUT_S)
            except (subprocess.TimeoutExpired, HelperTimeout):
                process.kill()
                process.wait()
        self._process = None


#: Major ticks made per axis while the helper waits for the cases (drawing makes any more it needs).
TICKS_AHEAD = 12


def _make_ticks(axes: np.ndarray) -> None:
    """Make the axes' tick objects ahead of the drawing (a third of its time), as it would.

    A tick is made from the axis's first one with its properties; drawing uses as many as its
    locator asks for and makes the missing ones, so the pixels do not depend on how many were made
    before (the tests compare the bytes).
    """
    for ax in axes.flat:
        ax.xaxis.get_major_ticks(TICKS_AHEAD)
        ax.yaxis.get_major_ticks(TICKS_AHEAD)


def _read_in_background(stream: BinaryIO) -> Callable[[], bytes]:
    """Read ``stream`` to its end in a thread, so its writer never waits; the call returns it."""
    data: list[bytes] = []
    reader = threading.Thread(target=lambda: data.append(stream.read()), daemon=True)
    reader.start()

    def result() -> bytes:
        reader.join()
        return data[0] if data else b""

    return result


def _serve(argv: list[str], stream: BinaryIO) -> None:
    """The helper: ``argv`` = ``PARENT_PID [COLUMNS CYLINDER ...]``, the cases read from ``stream``.

    Args:
        argv: The parent's pid, the expected number of columns and the cylinder names.
        stream: Where the packed cases arrive (the helper's standard input or a pipe).
    """
    from ..._util.children import die_with_parent

    if argv:  # the parent's pid: this helper ends (cleaning up) when the parent dies
        die_with_parent(int(argv[0]))
    columns, cylinders = (int(argv[1]), argv[2:]) if len(argv) > 2 else (0, [])
    received = _read_in_background(stream)
    # matplotlib is imported, and the axes laid out, before the data arrives: that is the point
    layout = _layout(columns, cylinders) if columns > 0 else None
    if layout is not None:
        _make_ticks(layout[1])
    cases, path = _unpack(received())
    names = _cylinder_names(cylinders or None)
    if layout is None or len(cases) != columns:
        layout = _layout(len(cases), names)
    _draw_cases(layout[1], cases, names)
    save_figure(layout[0], path)


if __name__ == "__main__":
    _serve(sys.argv[1:], sys.stdin.buffer)  # an error: its traceback on stderr, exit code 1
    sys.stderr.flush()
    os._exit(0)  # the figure is on disk: skip the interpreter's tear-down of matplotlib
