"""``leg-pin design`` (leg_pin/cli/design.py): JSON summary, bad input as one line and exit 2, the
script on a pool."""

from __future__ import annotations

import json
import math
import subprocess
import sys

from helpers import REPO

from leg_pin.cli import main as cli_main


def main(argv: list[str]) -> int:
    return cli_main(["design", *argv])


def test_cli_bad_input_is_a_clear_error(tmp_path, capsys):
    assert main(["--budget", "0", "--out", str(tmp_path), "--quiet"]) == 2
    assert "budget = 0 breaks the limit budget >= 1" in capsys.readouterr().err
    assert main(["--scheduler", "nonsense://x:1", "--out", str(tmp_path), "--quiet"]) == 2
    assert "not a Dask address" in capsys.readouterr().err


def test_cli_json(tmp_path, capsys):
    argv = [
        "--budget",
        "24",
        "--seed",
        "1",
        "--workers",
        "1",
        "--out",
        str(tmp_path),
        "--json",
        "--quiet",
    ]
    assert main([*argv, "--no-virtual-prototype"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["evaluations"] == 24 and "peak_force_n" in summary["baseline"]
    assert all(math.isfinite(p["peak_force_n"]) and p["params_file"] for p in summary["pareto"])


def test_design_script_runs_on_a_two_worker_pool(tmp_path):
    # spawned workers import the main script: scripts/design.py must not run its command then
    done = subprocess.run(
        [
            sys.executable,
            str(REPO / "scripts" / "design.py"),
            "--budget",
            "24",
            "--seed",
            "1",
            "--workers",
            "2",
            "--out",
            str(tmp_path / "out"),
            "--json",
            "--quiet",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert json.loads(done.stdout)["evaluations"] == 24
