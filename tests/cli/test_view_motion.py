"""The view-motion command: the validation gait and a gait CSV recorded, bad input refused without
output, the live server always stopped.
"""

from __future__ import annotations

import re
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from helpers import REPO, assert_close, default_signals, process_running, wait_gone

from leg_pin.cli import main as leg_pin_main
from leg_pin.motion.gait import GaitSpec, foot_trajectory, gait_trajectory
from leg_pin.motion.trajectory_csv import COLUMNS, write_csv
from leg_pin.viewer import _scene as scene


def main(argv):
    """``leg-pin view-motion ARGV``: the subcommand through the command line's one error wrapper."""
    return leg_pin_main(["view-motion", *argv])


def _commands(path: Path) -> list[dict]:
    return scene.embedded_commands(path.read_text(encoding="utf-8"))


def _clips(commands: list[dict]) -> dict[str, dict[str, dict]]:
    (animation,) = [c for c in commands if c["type"] == "set_animation"]
    return {a["path"]: {t["name"]: t for t in a["clip"]["tracks"]} for a in animation["animations"]}


# --------------------------------------------------------------------------------------------
# Command line and bad input


def _folder_listing(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def _write_gait_csv(
    path: Path, spec: GaitSpec, samples: int = 201, foot_offset_m=(0.0, 0.0, 0.0)
) -> None:
    """A gait CSV in scripts/gait.py's format, foot path shifted by ``foot_offset_m``. The viewer
    reads t, p and f_ground only: the cylinder columns hold zeros."""
    traj = gait_trajectory(spec, samples)
    traj = type(traj)(**{**traj.__dict__, "p": traj.p + np.asarray(foot_offset_m)})
    zeros = np.zeros((samples, 3))
    write_csv(path, traj, zeros, zeros, zeros)


def test_cli_writes_the_validation_gait_and_reports_size_and_time(tmp_path, capsys):
    out = tmp_path / "gait.html"
    assert main(["--html", str(out)]) == 0
    printed = capsys.readouterr().out
    size_mb = float(re.search(r"page of ([\d.]+) MB written", printed).group(1))
    assert "recorded 101 frames (15 moving bodies)" in printed and "record + write" in printed
    assert printed.splitlines()[-1] == f"wrote {out}"  # the file on its own line
    assert abs(size_mb - out.stat().st_size / 1e6) < 0.01 and out.stat().st_size <= 2e6
    assert _folder_listing(tmp_path) == ["gait.html"]  # no temporary file left


def test_cli_records_a_gait_csv(tmp_path, capsys, leg):
    spec = GaitSpec(direction="straight", step_m=0.2)
    csv_path = tmp_path / "gait.csv"
    _write_gait_csv(csv_path, spec, samples=401)
    out = tmp_path / "csv.html"
    assert main(["--csv", str(csv_path), "--html", str(out), "--fps", "25"]) == 0
    clips = _clips(_commands(out))
    times = np.array(clips["/meshcat/leg/foot"][".position"]["times"])
    assert_close(times, np.arange(51) / 25, atol=1e-12, what="frame times [s]")
    foot = np.array(clips["/meshcat/leg/foot"][".position"]["values"]).reshape(-1, 3)
    # 25 fps frames fall on the CSV's 5 ms grid: the recorded foot is the CSV's (the gait's) foot
    # point.
    assert_close(
        foot, foot_trajectory(spec, times).p, atol=1e-12, what="foot point I from the CSV [m]"
    )


def _drop_fz_column(text: str) -> str:
    return text.replace("fz_ground", "fz", 1)


def _nan_on_second_row(text: str) -> str:
    lines = text.split("\n")
    fields = lines[2].split(",")
    fields[COLUMNS.index("px")] = "nan"
    lines[2] = ",".join(fields)
    return "\n".join(lines)


@pytest.mark.parametrize(
    ("damage", "message"),
    [
        (_drop_fz_column, "missing column(s) fz_ground"),
        (_nan_on_second_row, "column 'px' is not finite at line 3"),
    ],
    ids=["missing-column", "nan"],
)
def test_cli_rejects_a_bad_csv_and_writes_nothing(tmp_path, capsys, damage, message):
    csv_path = tmp_path / "gait.csv"
    _write_gait_csv(csv_path, GaitSpec())
    csv_path.write_text(damage(csv_path.read_text()))
    out = tmp_path / "out.html"
    assert main(["--csv", str(csv_path), "--html", str(out)]) == 2
    err = capsys.readouterr().err
    assert (
        err.count("\n") == 1 and err.startswith("leg-pin view-motion: error: ") and message in err
    )
    assert _folder_listing(tmp_path) == ["gait.csv"]


def test_cli_rejects_a_motion_outside_the_workspace(tmp_path, capsys):
    out = tmp_path / "out.html"
    assert main(["--height", "1.3", "--html", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "leaves the workspace" in err and "4 l = 1.04 m" in err
    csv_path = tmp_path / "far.csv"
    _write_gait_csv(
        csv_path, GaitSpec(), foot_offset_m=(0.0, 0.0, -0.3)
    )  # foot 1.1 m below the hip
    assert main(["--csv", str(csv_path), "--html", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "motion leaves the workspace at t = 0 s" in err
    assert _folder_listing(tmp_path) == ["far.csv"]


def test_cli_rejects_an_output_folder_that_does_not_exist(tmp_path, capsys):
    out = tmp_path / "missing" / "out.html"
    assert main(["--html", str(out)]) == 2
    err = capsys.readouterr().err
    assert (
        err == f"leg-pin view-motion: error: cannot write --html {out}: "
        f"output folder {out.parent} does not exist\n"
    )
    assert _folder_listing(tmp_path) == []


def test_cli_rejects_contradictory_options(tmp_path, capsys):
    for argv, message in [
        (
            ["--csv", "x.csv", "--step", "0.2", "--html", "o.html"],
            "--csv replaces the gait options; drop --step",
        ),
        ([], "nothing to do"),
        (["--html", "o.html", "--fps", "0"], "argument --fps: 0.0 breaks the limit 0 < fps <= 240"),
        (["--html", "o.html", "--live-seconds", "1"], "--live-seconds needs --live"),
    ]:
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert (
            err.count("\n") == 1
            and err.startswith("leg-pin view-motion: error: ")
            and message in err
        )


def test_cli_live_stops_its_server(capsys):
    assert main(["--live", "--live-seconds", "0.2", "--instants", "101"]) == 0
    printed = capsys.readouterr().out
    pid = int(re.search(r"meshcat server pid (\d+), 127\.0\.0\.1 only", printed).group(1))
    assert "live: server stopped" in printed
    assert not process_running(pid)


@pytest.mark.parametrize(
    "sig", [signal.SIGINT, signal.SIGTERM, signal.SIGKILL], ids=["sigint", "sigterm", "sigkill"]
)
def test_no_server_outlives_a_killed_cli(sig):
    """Ctrl-C, the normal way to stop --live: exit 0. SIGTERM: the CLI stops its server on the way
    out (exit 143). SIGKILL (no clean-up possible): the server notices that its parent is gone and
    exits by itself."""
    proc = subprocess.Popen(
        [
            sys.executable,
            str(REPO / "scripts" / "view_motion.py"),
            "--live",
            "--instants",
            "101",
            "--fps",
            "10",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=default_signals,  # whatever pytest inherited (nohup, a background job)
    )
    try:
        pid = None
        for line in proc.stdout:
            match = re.search(r"meshcat server pid (\d+)", line)
            if match:
                pid = int(match.group(1))
                break
        assert pid is not None, proc.stderr.read()
        assert process_running(pid)
        proc.send_signal(sig)
        expected = {signal.SIGINT: 0, signal.SIGTERM: 143, signal.SIGKILL: -signal.SIGKILL}[sig]
        assert proc.wait(timeout=10) == expected, proc.stderr.read()
        assert wait_gone(pid, 5.0), f"meshcat server {pid} outlived the CLI ({sig.name})"
        if sig == signal.SIGINT:
            assert "live: server stopped" in proc.stdout.read() and proc.stderr.read() == ""
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        proc.stdout.close()
        proc.stderr.close()
