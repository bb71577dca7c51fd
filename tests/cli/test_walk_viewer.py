"""``walk --viewer``: refused with one line where no window can open, before anything is simulated;
the walk's step hook is called once per control step and leaves the walk the same, bit for bit;
the pacing holds a fast simulation back to real time; closing the window stops the walk as Ctrl-C
does.

No test opens a real window (CI has no display): the viewer's handle is a stand-in.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from leg_pin.cli import _viewer, main
from leg_pin.errors import LegPinValueError
from leg_pin.motion.trot import TrotSpec
from leg_pin.sim.walk import RECORD_HZ, WalkResult, WalkSpec, simulate_walk

#: A short walk on the 1 ms model: 2 s of start-up and 0.3 s measured.
SHORT = ["--model", "fast", "--duration", "0.3"]


def _short_spec() -> WalkSpec:
    return WalkSpec(TrotSpec("straight", 0.3, 0.15, 1.0, height_m=0.8), 0.3, model="fast")


def _arrays(result: WalkResult) -> dict[str, np.ndarray]:
    return {
        f.name: getattr(result, f.name)
        for f in dataclasses.fields(result)
        if isinstance(getattr(result, f.name), np.ndarray)
    }


class FakeHandle:
    """What the walk uses of ``mujoco.viewer.launch_passive``'s handle; closed after ``open_for``
    syncs (None: never)."""

    def __init__(self, open_for: int | None = None) -> None:
        self.open_for, self.synced, self.closed = open_for, 0, False
        self.cam = type("Camera", (), {})()

    def is_running(self) -> bool:
        return not self.closed and (self.open_for is None or self.synced < self.open_for)

    def sync(self) -> None:
        self.synced += 1

    def lock(self):
        return contextlib.nullcontext()

    def close(self) -> None:
        self.closed = True


class FakeClock:
    """A wall clock that advances by what is slept and by what a step costs."""

    def __init__(self) -> None:
        self.now, self.slept = 100.0, []

    def __call__(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        self.slept.append(seconds)
        self.now += seconds


# ---------------------------------------------------------------------------- no display
def test_no_display_is_refused_in_one_line_before_anything_runs(monkeypatch, tmp_path, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(sys, "platform", "linux")
    calls = []
    monkeypatch.setattr("leg_pin.sim.walk.simulate_walk", lambda *a, **k: calls.append(a))
    monkeypatch.setattr(_viewer, "check_window", lambda: calls.append("window"))
    table, figure = tmp_path / "walk.csv", tmp_path / "walk.png"
    argv = ["walk", "--viewer", "--json", "--csv", str(table), "--figure", str(figure)]
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err.splitlines() == [
        "leg-pin walk: error: --viewer needs a display (neither DISPLAY nor WAYLAND_DISPLAY is set)"
    ]
    assert calls == [] and list(tmp_path.iterdir()) == []  # nothing simulated, nothing written


def test_the_display_check_reads_the_platform_s_variables():
    _viewer.check_display({"DISPLAY": ":0"}, "linux")
    _viewer.check_display({"WAYLAND_DISPLAY": "wayland-0"}, "linux")
    _viewer.check_display({}, "darwin")  # no such variable there: the window's opening decides
    _viewer.check_display({}, "win32")
    for environ in ({}, {"DISPLAY": ""}, {"WAYLAND_DISPLAY": ""}):
        with pytest.raises(LegPinValueError, match="--viewer needs a display"):
            _viewer.check_display(environ, "linux")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="an X11 display name")
def test_a_display_that_cannot_open_a_window_is_refused_with_glfw_s_reason(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "WAYLAND_DISPLAY"}
    env["DISPLAY"] = ":4567"  # no X server there
    table = tmp_path / "walk.csv"
    run = subprocess.run(
        [sys.executable, "-m", "leg_pin", "walk", "--viewer", *SHORT, "--csv", str(table)],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
        timeout=120,
    )
    assert run.returncode == 2, run.stderr
    lines = run.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("leg-pin walk: error: --viewer "), run.stderr
    assert "cannot open a window" in lines[0] or "needs MuJoCo's viewer" in lines[0]
    assert run.stdout == "" and list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------------------- the step hook
def test_the_hook_is_called_once_per_control_step_and_changes_nothing():
    plain = simulate_walk(_short_spec())
    seen: list[float] = []

    def hook(model, data, t_s: float) -> None:
        assert data.time == pytest.approx(t_s, abs=1e-9)  # the state it is given is at t
        seen.append(t_s)

    hooked = simulate_walk(_short_spec(), step_hook=hook)
    assert len(seen) == hooked.control_steps == plain.control_steps == 2301  # 0..2.3 s at 1 kHz
    assert seen == [i / 1000.0 for i in range(len(seen))]
    a, b = _arrays(plain), _arrays(hooked)
    assert a.keys() == b.keys() and len(a) >= 15
    for name in a:
        assert np.array_equal(a[name], b[name]), name  # bit for bit
    assert (plain.fell_at_s, plain.qp_solves) == (hooked.fell_at_s, hooked.qp_solves)


def test_the_viewer_hook_shows_every_step_and_changes_nothing():
    plain = simulate_walk(_short_spec())
    handle, clock = FakeHandle(), FakeClock()
    live = _viewer.LiveViewer(lambda m, d: handle, _viewer.RealTimePacer(clock, clock.sleep))
    shown = simulate_walk(_short_spec(), step_hook=live)
    live.close()
    assert handle.synced == live.syncs == shown.control_steps and handle.closed
    assert handle.cam.trackbodyid >= 1  # the camera follows the trunk
    for name, values in _arrays(plain).items():
        assert np.array_equal(values, getattr(shown, name)), name
    assert live._data.qpos.tolist() == shown.qpos[-1].tolist()  # it showed the last state


# ---------------------------------------------------------------------------- pacing
def test_a_faster_simulation_is_held_back_to_real_time():
    clock = FakeClock()
    pacer = _viewer.RealTimePacer(clock, clock.sleep)
    start = clock.now
    for i in range(1001):  # 1 s at 1 kHz, each step costing 0.2 ms of wall time
        pacer.wait(i / 1000.0)
        clock.now += 0.0002
    assert clock.now - start == pytest.approx(1.0 + 0.0002, abs=1e-9)  # real time, not 0.2 s
    assert len(clock.slept) == 1000 and all(s == pytest.approx(0.0008) for s in clock.slept)


def test_a_slower_simulation_is_shown_as_it_runs_never_hurried():
    clock = FakeClock()
    pacer = _viewer.RealTimePacer(clock, clock.sleep, max_lag_s=0.1)
    for i in range(1000):  # each 1 ms step costs 3 ms: a third of real time
        pacer.wait(i / 1000.0)
        assert clock.now - (pacer.origin_s + i / 1000.0) <= 0.1 + 0.003  # never far behind
        clock.now += 0.003
    assert clock.slept == []
    # then faster than real time: the lag (at most 0.1 s) is made up, then real time is kept
    lag = clock.now - (pacer.origin_s + 1.0)
    assert 0.0 <= lag <= 0.1 + 0.003
    start = clock.now
    for i in range(1000, 1300):  # 0.3 s, each 1 ms step costing 0.1 ms
        pacer.wait(i / 1000.0)
        clock.now += 0.0001
    assert clock.now - start == pytest.approx(0.3 - lag, abs=0.001)


def test_the_first_step_sets_the_origin_and_a_late_one_moves_it():
    clock = FakeClock()
    pacer = _viewer.RealTimePacer(clock, clock.sleep, max_lag_s=0.1)
    assert pacer.wait(5.0) == 0.0 and pacer.origin_s == clock.now - 5.0  # any start time
    clock.now += 0.05
    assert pacer.wait(5.001) == 0.0 and pacer.origin_s == 95.0  # 49 ms late: still made up
    clock.now += 1.0
    assert pacer.wait(5.002) == 0.0 and pacer.origin_s == clock.now - 5.002  # 1 s late: moved
    assert pacer.wait(5.012) == pytest.approx(0.01) and clock.slept == [pytest.approx(0.01)]


# ---------------------------------------------------------------------------- the command
def _fake_viewer(monkeypatch, handle: FakeHandle) -> None:
    monkeypatch.setenv("DISPLAY", ":0")
    monkeypatch.setattr(_viewer, "check_window", lambda: None)
    monkeypatch.setattr(_viewer, "launch_passive", lambda model, data: handle)


def test_the_walk_s_outputs_are_the_same_with_the_viewer(monkeypatch, tmp_path, capsys):
    plain, shown = tmp_path / "plain.csv", tmp_path / "shown.csv"
    code = main(["walk", *SHORT, "--json", "--csv", str(plain)])
    without = capsys.readouterr().out
    handle = FakeHandle()
    _fake_viewer(monkeypatch, handle)
    assert main(["walk", *SHORT, "--viewer", "--json", "--csv", str(shown)]) == code
    assert plain.read_bytes() == shown.read_bytes()
    with_viewer = json.loads(capsys.readouterr().out)  # stdout is the JSON alone
    timing = {"wall_s", "simulation_s", "control_step_us"}  # the wall clock's, paced or not
    assert {k: v for k, v in with_viewer.items() if k not in timing} == {
        k: v for k, v in json.loads(without).items() if k not in timing
    }
    assert handle.synced == 2301 and handle.closed  # every control step; closed at the end


def test_closing_the_window_stops_the_walk_as_ctrl_c_does(monkeypatch, tmp_path, capsys):
    table = tmp_path / "walk.csv"
    _fake_viewer(monkeypatch, FakeHandle(open_for=1000))
    assert main(["walk", *SHORT, "--viewer", "--csv", str(table)]) == 130
    out, err = capsys.readouterr()
    assert out.splitlines() == [f"wrote {table}"]
    assert err.splitlines() == [
        "leg-pin walk: viewer closed at t = 1.000 s of 2.3 s: wrote the walk up to then"
    ]
    lines = table.read_text().splitlines()
    assert (
        lines[0] == "# interrupted at t = 1.000 s (viewer closed): the walk stopped before its end"
    )
    t = np.loadtxt(table, delimiter=",", skiprows=3, ndmin=2)[:, 0]
    assert np.allclose(t, np.arange(t.size) / RECORD_HZ, atol=1e-9, rtol=0.0)
    assert t[-1] == pytest.approx(0.995)  # every sample before t = 1 s, in the start-up
