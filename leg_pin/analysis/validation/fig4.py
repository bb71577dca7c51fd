"""The paper's Fig. 4: the three cylinder forces over the gait cycle from both models.

The figure also shows the difference of the two models, one column per gait.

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
from ...errors import LegPinError
from ._forked import ForkedHelper, HelperTimeout

#: How long the caller waits for the helper to finish drawing [s].
WORKER_TIMEOUT_S = 120.0
#: Seconds a stopped helper gets to remove its temporary file before it is killed.
STOP_TIMEOUT_S = 5.0


#: Legend label of the model compared with the hand-derived one, unless a case names another.
DEFAULT_LABEL = "Pinocchio (constrained RNEA)"


def force_case(
    name: str, title: str, t, stance, tau_pinocchio, tau_hand, label: str = DEFAULT_LABEL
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
    """
    return {
        "name": name,
        "title": title,
        "t": np.asarray(t, dtype=float),
        "stance": np.asarray(stance, dtype=bool),
        "tau_pinocchio": np.asarray(tau_pinocchio, dtype=float),
        "tau_hand": np.asarray(tau_hand, dtype=float),
        "label": label,
    }


def _cylinder_names(cylinders: Sequence[str] | None) -> tuple[str, ...]:
    if cylinders is None:
        from ...model.kinematics import CYLINDERS  # here: the helper process gets them as arguments

        return tuple(CYLINDERS)
    return tuple(cylinders)


def _layout(columns: int, cylinders: Sequence[str]) -> tuple[Any, np.ndarray]:
    """The figure's frame without the data: axes, grids, the labels that do not depend on a case."""
    from matplotlib.figure import Figure  # no pyplot: nothing interactive, faster start-up

    fig = Figure(figsize=(6.5 * columns, 10))
    axes = fig.subplots(len(cylinders) + 1, columns, sharex="col", squeeze=False)
    for col in range(columns):
        for j, name in enumerate(cylinders):
            axes[j, col].set_ylabel(f"tau_{name} [N]")
            axes[j, col].grid(True, alpha=0.3)
        axes[-1, col].set_xlabel("t [s]")
        axes[-1, col].grid(True, alpha=0.3)
    fig.subplots_adjust(left=0.08, right=0.98, top=0.94, bottom=0.05, hspace=0.12, wspace=0.22)
    return fig, axes


def _draw_cases(axes: np.ndarray, cases: list[dict], cylinders: Sequence[str]) -> None:
    """The cases' curves, stance shading, titles and legends into a :func:`_layout` frame."""
    for col, case in enumerate(cases):
        t, stance = case["t"], case["stance"]
        label = str(case.get("label", DEFAULT_LABEL))
        for j in range(len(cylinders)):
            ax = axes[j, col]
            ax.plot(t, case["tau_pinocchio"][:, j], lw=2.5, color="tab:blue", label=label)
            ax.plot(
                t,
                case["tau_hand"][:, j],
                lw=1.0,
                ls="--",
                color="tab:orange",
                label="hand-derived Lagrangian",
            )
            if stance.any():
                ax.axvspan(t[stance][0], t[stance][-1], color="0.9", zorder=0)
        axes[0, col].set_title(f"{case['name']}: {case['title']}", fontsize=10)
        diff = axes[-1, col]
        for j, name in enumerate(cylinders):
            diff.plot(t, case["tau_hand"][:, j] - case["tau_pinocchio"][:, j], lw=0.8, label=name)
        diff.set_ylabel(f"hand - {label.split(' (')[0]} [N]")
        diff.legend(loc="upper left", fontsize=8)
    axes[0, 0].legend(loc="center left", fontsize=8)


def plot_cylinder_forces(
    cases: list[dict], path: str | Path, cylinders: Sequence[str] | None = None
) -> None:
    """Draw the figure of ``cases`` (see :func:`force_case`) and write it as a PNG atomically.

    Args:
        cases: The columns, one :func:`force_case` each.
        path: Destination PNG; its folder must exist.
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
            case = {key: z[f"{k}/{key}"] for key in ("t", "stance", "tau_pinocchio", "tau_hand")}
            case["name"], case["title"] = str(z[f"{k}/name"]), str(z[f"{k}/title"])
            case["label"] = str(z[f"{k}/label"]) if f"{k}/label" in z else DEFAULT_LABEL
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
