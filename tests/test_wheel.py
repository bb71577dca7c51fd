"""A plain (non-editable) wheel carries the URDF and parameter files and finds them when
installed."""

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from helpers import REPO


@pytest.mark.slow
def test_wheel_ships_the_urdf_files(tmp_path):
    """A plain (non-editable) wheel must carry the URDF files and find them when installed."""
    build = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            str(REPO),
            "--no-deps",
            "--no-build-isolation",
            "-q",
            "-w",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert build.returncode == 0, build.stderr
    (wheel,) = tmp_path.glob("leg_pin-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    for needed in (
        "leg_pin/urdf/hybrid_leg.urdf",
        "leg_pin/urdf/hybrid_leg.loops.yaml",
        "leg_pin/data/hybrid_leg.yaml",
        "leg_pin/py.typed",  # PEP 561: type checkers read the package's annotations
    ):
        assert needed in names
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    probe = (
        "import leg_pin.model.loader as m; from leg_pin.loaders import load_pinocchio; "
        "leg = load_pinocchio(); print(m.urdf_dir()); print(leg.model.nq)"
    )
    env = dict(os.environ, PYTHONPATH=str(site))
    run = subprocess.run(
        [sys.executable, "-c", probe],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    found, nq = run.stdout.split()
    assert Path(found) == site / "leg_pin" / "urdf" and nq == "15"
