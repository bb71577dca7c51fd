"""``walk --viewer``: MuJoCo's interactive viewer on the running walk, paced to real time.

The viewer (``mujoco.viewer.launch_passive``) shows a copy of the walk's model with data of its
own: at every control step (:func:`~leg_pin.sim.walk.simulate_walk`'s ``step_hook``) the walk's
state (``qpos``, ``qvel``, ``act``, ``time``) is copied into it, its positions and contacts computed
(``mj_forward``) and the viewer synced. Whatever the window does (a body dragged, a reset, an
option changed in its panels) acts on that copy only, so the walk is the same, bit for bit, with
or without the viewer. A simulation faster than real time (the fast and learning models) is held
back to it, each step waiting for the wall clock (:class:`RealTimePacer`); a slower one is shown
as fast as it runs. The camera follows the trunk.

Where no window can be opened the walk is refused before anything is simulated
(:func:`check_display`, :func:`check_window`): on Linux when neither ``DISPLAY`` nor
``WAYLAND_DISPLAY`` is set, and wherever GLFW cannot open one. Closing the window ends the walk as
Ctrl-C does (:class:`ViewerClosed`); the window is closed when the walk ends.
"""

from __future__ import annotations

import copy
import importlib
import os
import sys
import threading
import time
from collections.abc import Callable, Mapping
from typing import Any

from ..errors import LegPinValueError

#: Longest lag behind real time [s] the pacing makes up for: a simulation slower than that is
#: shown as it runs (the pace restarts from where it is), never hurried on to catch up.
MAX_LAG_S = 0.1
#: Seconds allowed for the viewer's threads to end once its window is closed [s].
CLOSE_TIMEOUT_S = 5.0
#: The viewer's camera: distance to the trunk [m], elevation [deg] (negative: from above).
CAMERA_DISTANCE_M, CAMERA_ELEVATION_DEG = 3.0, -20.0


class ViewerClosed(KeyboardInterrupt):  # noqa: N818 (a stop like Ctrl-C, which it subclasses)
    """The viewer's window was closed during the walk: the walk stops there, as on Ctrl-C.

    Attributes:
        at_s: The simulated time the walk had reached [s].
    """

    def __init__(self, at_s: float) -> None:
        """Hold the instant.

        Args:
            at_s: The simulated time reached [s].
        """
        super().__init__(f"the viewer's window was closed at t = {at_s:.3f} s")
        self.at_s = at_s


def check_display(environ: Mapping[str, str] = os.environ, platform: str = sys.platform) -> None:
    """Refuse ``--viewer`` where no display can be: on Linux, neither DISPLAY nor WAYLAND_DISPLAY.

    Args:
        environ: The environment.
        platform: ``sys.platform``.

    Raises:
        LegPinValueError: No display (one line saying why).
    """
    if platform.startswith("linux") and not (
        environ.get("DISPLAY") or environ.get("WAYLAND_DISPLAY")
    ):
        raise LegPinValueError(
            "--viewer needs a display (neither DISPLAY nor WAYLAND_DISPLAY is set)"
        )


def _glfw_text(description: Any) -> str:
    return (
        description.decode(errors="replace") if isinstance(description, bytes) else str(description)
    )


def check_window() -> None:
    """Refuse ``--viewer`` where GLFW cannot open a window: it opens and closes a hidden one.

    MuJoCo's viewer opens its window in a thread of its own, and a failure there ends the process
    (exit 1, a line of MuJoCo's); this check finds it first, on this thread, with GLFW's reason.

    Raises:
        LegPinValueError: No window (GLFW's reason), or the viewer's package is missing.
    """
    try:
        import glfw

        _mujoco_viewer()  # its import needs glfw's library
    except ImportError as exc:
        raise LegPinValueError(
            f"--viewer needs MuJoCo's viewer and GLFW (pip install glfw): {exc}"
        ) from None
    errors: list[str] = []
    previous = glfw.set_error_callback(lambda code, text: errors.append(_glfw_text(text)))
    try:
        if not glfw.init():
            reason = errors[-1] if errors else "GLFW could not be initialised"
            raise LegPinValueError(f"--viewer cannot open a window: {reason}")
        glfw.window_hint(glfw.VISIBLE, glfw.FALSE)
        window = glfw.create_window(32, 32, "leg-pin", None, None)
        glfw.default_window_hints()
        if not window:
            reason = errors[-1] if errors else "GLFW could not create one"
            raise LegPinValueError(f"--viewer cannot open a window: {reason}")
        glfw.destroy_window(window)
    finally:
        glfw.set_error_callback(previous)  # type: ignore[arg-type]  # None: GLFW's default
        glfw.terminate()  # as it was found: MuJoCo's viewer initialises GLFW in its own thread


class RealTimePacer:
    """Holds a simulation back to real time: :meth:`wait` returns once the wall clock is there.

    The first call sets the origin (simulated time ``t`` at the wall time of that call). A step
    ahead of the wall clock sleeps until it is due; one behind by more than ``max_lag_s`` moves the
    origin to now (shown as it runs, not hurried on to catch up).

    Args:
        clock: The wall clock [s] (``time.perf_counter``).
        sleep: Sleeps a number of seconds (``time.sleep``).
        max_lag_s: The lag made up for [s].
    """

    def __init__(
        self,
        clock: Callable[[], float] = time.perf_counter,
        sleep: Callable[[float], None] = time.sleep,
        max_lag_s: float = MAX_LAG_S,
    ) -> None:
        """Keep the clock and the sleep; no origin yet."""
        self.clock, self.sleep, self.max_lag_s = clock, sleep, max_lag_s
        self.origin_s: float | None = None  # the wall time of simulated time 0 [s]

    def wait(self, t_s: float) -> float:
        """Return when the wall clock has reached simulated time ``t_s`` [s].

        Args:
            t_s: The simulated time about to be shown [s].

        Returns:
            The time slept [s].
        """
        now = self.clock()
        if self.origin_s is None:
            self.origin_s = now - t_s
            return 0.0
        ahead = self.origin_s + t_s - now
        if ahead > 0.0:
            self.sleep(ahead)
            return ahead
        if -ahead > self.max_lag_s:
            self.origin_s = now - t_s
        return 0.0


def _mujoco_viewer() -> Any:
    """``mujoco.viewer``, MuJoCo imported first with leg_pin's warning handler."""
    from .._util.mujoco import import_mujoco

    import_mujoco()
    return importlib.import_module("mujoco.viewer")


def launch_passive(model: Any, data: Any) -> Any:
    """MuJoCo's passive viewer on ``model`` and ``data`` (its handle).

    Args:
        model: The ``MjModel`` shown.
        data: Its ``MjData``.
    """
    return _mujoco_viewer().launch_passive(model, data)


class LiveViewer:
    """The walk's ``step_hook``: a viewer window, opened at the first step, synced at each.

    Args:
        launch: Opens the viewer on (model, data) and returns its handle (``is_running()``,
            ``sync()``, ``lock()``, ``cam``, ``close()``); default :func:`launch_passive`.
        pacer: Holds the steps back to real time (default :class:`RealTimePacer`).
    """

    def __init__(
        self,
        launch: Callable[[Any, Any], Any] | None = None,
        pacer: RealTimePacer | None = None,
    ) -> None:
        """Nothing is opened before the first step."""
        self.launch, self.pacer = launch, pacer or RealTimePacer()
        self.handle: Any = None
        self.syncs = 0  # the steps shown
        self._mujoco: Any = None
        self._model: Any = None
        self._data: Any = None
        self._threads: set[threading.Thread] = set()

    def __call__(self, model: Any, data: Any, t_s: float) -> None:
        """Show the walk's state at ``t_s`` [s], once the wall clock is there.

        Args:
            model: The walk's ``MjModel`` (read only).
            data: The walk's ``MjData`` (read only).
            t_s: The simulated time its state is at [s].

        Raises:
            ViewerClosed: The window was closed.
        """
        if self.handle is None:
            self._open(model)
        elif not self.handle.is_running():
            raise ViewerClosed(t_s)
        view = self._data
        view.qpos[:] = data.qpos
        view.qvel[:] = data.qvel
        view.act[:] = data.act
        view.time = data.time
        self._mujoco.mj_forward(self._model, view)
        self.pacer.wait(t_s)
        self.handle.sync()
        self.syncs += 1

    def _open(self, model: Any) -> None:
        """Open the viewer on a copy of ``model``, its camera following the trunk."""
        from .._util.mujoco import import_mujoco

        self._mujoco = mujoco = import_mujoco()
        self._model = copy.copy(model)
        self._data = mujoco.MjData(self._model)
        before = set(threading.enumerate())
        self.handle = (self.launch or launch_passive)(self._model, self._data)
        self._threads = set(threading.enumerate()) - before
        with self.handle.lock():
            cam = self.handle.cam
            cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
            cam.trackbodyid = self._model.body("trunk").id
            cam.distance, cam.elevation = CAMERA_DISTANCE_M, CAMERA_ELEVATION_DEG

    def close(self) -> None:
        """Close the window (if open) and wait for the viewer's threads to end."""
        if self.handle is None:
            return
        self.handle.close()
        deadline = time.perf_counter() + CLOSE_TIMEOUT_S
        for thread in self._threads:
            thread.join(max(0.0, deadline - time.perf_counter()))
