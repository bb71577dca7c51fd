"""The paper's Fig. 4: the three cylinder forces over the gait cycle from both models.

The figure also shows the difference of the two models, one column per gait.

Drawing needs matplotlib, whose import alone costs about a second. :class:`FigureWorker` starts a
helper process (``python -m leg_pin.analysis.validation.fig4``) that imports it while the caller
computes, then draws the figure while the caller writes its other files, so the two cores of a small
machine overlap the work. The helper imports only numpy, matplotlib and this module; it reads the
cases as one ``.npz`` on its standard input and is always ended by the caller.
"""

from __future__ import annotations

import io
import os
import subprocess
import sys
from pathlib import Path
from typing import Any, cast

import numpy as np

from ..._util.atomic import save_figure
from ...errors import LegPinError
from ...model.kinematics import CYLINDERS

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


def plot_cylinder_forces(cases: list[dict], path: str | Path) -> None:
    """Draw the figure of ``cases`` (see :func:`force_case`) and write it as a PNG atomically."""
    from matplotlib.figure import Figure  # no pyplot: nothing interactive, faster start-up

    fig = Figure(figsize=(6.5 * len(cases), 10))
    axes = fig.subplots(4, len(cases), sharex="col", squeeze=False)
    for col, case in enumerate(cases):
        t, stance = case["t"], case["stance"]
        label = str(case.get("label", DEFAULT_LABEL))
        short = label.split(" (")[0]
        for j, name in enumerate(CYLINDERS):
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
            ax.set_ylabel(f"tau_{name} [N]")
            ax.grid(True, alpha=0.3)
        axes[0, col].set_title(f"{case['name']}: {case['title']}", fontsize=10)
        for j, name in enumerate(CYLINDERS):
            axes[3, col].plot(
                t, case["tau_hand"][:, j] - case["tau_pinocchio"][:, j], lw=0.8, label=name
            )
        axes[3, col].set_ylabel(f"hand - {short} [N]")
        axes[3, col].set_xlabel("t [s]")
        axes[3, col].grid(True, alpha=0.3)
        axes[3, col].legend(loc="upper left", fontsize=8)
    axes[0, 0].legend(loc="center left", fontsize=8)
    fig.subplots_adjust(left=0.08, right=0.98, top=0.94, bottom=0.05, hspace=0.12, wspace=0.22)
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


class FigureWorker:
    """A helper process that draws the figure; use as a context manager.

    Start it before the computation (it imports matplotlib meanwhile), then call :meth:`submit` and
    :meth:`wait`. Leaving the ``with`` block ends the process whatever happened.
    """

    def __init__(self) -> None:
        """Prepare a worker; the process starts on entering the ``with`` block."""
        self._process: subprocess.Popen | None = None

    def __enter__(self) -> FigureWorker:
        """Start the helper process (``python -m leg_pin.analysis.validation.fig4``).

        Returns:
            This worker.
        """
        self._process = subprocess.Popen(
            [sys.executable, "-m", "leg_pin.analysis.validation.fig4", str(os.getpid())],
            stdin=subprocess.PIPE,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
        )
        return self

    def submit(self, cases: list[dict], path: str | Path) -> None:
        """Hand the cases to the helper, which starts drawing; returns at once."""
        if self._process is None or self._process.stdin is None:
            raise LegPinError("figure worker is not running (use it as a context manager)")
        stdin, self._process.stdin = (
            self._process.stdin,
            None,
        )  # communicate() must not touch it again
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
        except subprocess.TimeoutExpired:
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
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
        self._process = None


def _main() -> int:
    from ..._util.children import die_with_parent

    if len(sys.argv) > 1:  # the parent's pid: this helper ends (cleaning up) when the parent dies
        die_with_parent(int(sys.argv[1]))
    import matplotlib.figure  # noqa: F401  (imported before the data arrives: that is the point)
    from matplotlib.backends import backend_agg  # noqa: F401

    cases, path = _unpack(sys.stdin.buffer.read())
    plot_cylinder_forces(cases, path)
    return 0


if __name__ == "__main__":
    raise SystemExit(_main())
