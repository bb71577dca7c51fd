"""Reliability of the commands, cause by cause (issue: a user's own leg can be viewed, work is
bounded before it starts, limits as documented, one rule for output paths, plausible parameters).

In process through the command line's one error wrapper (``leg_pin.cli.main``) where that is
enough, so the tests stay quick; the signal, concurrency and killed-process tests are in
``test_helper_processes.py``.
"""

from __future__ import annotations

import re
import shutil
import time
from pathlib import Path

import pytest
import yaml

from leg_pin.cli import main
from leg_pin.motion.gait import GaitSpec
from leg_pin.viewer import _scene as scene

DATA = Path(__file__).resolve().parents[2] / "leg_pin" / "data"


def _trunk_boxes(page: Path) -> list[tuple[float, float, float]]:
    boxes = []
    for command in scene.embedded_commands(page.read_text(encoding="utf-8")):
        if command["type"] == "set_object" and command["path"].startswith(
            "/meshcat/quadruped/trunk/"
        ):
            for geometry in command["object"].get("geometries", []):
                if geometry.get("type") == "BoxGeometry":
                    boxes.append((geometry["width"], geometry["height"], geometry["depth"]))
    return boxes


def _error(capsys) -> str:
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    return lines[0]


# --------------------------------------------------------------- 1. a user's own leg is viewed
@pytest.mark.slow
def test_the_viewers_draw_the_parameter_files_given(tmp_path, capsys):
    leg_copy = tmp_path / "my_leg.yaml"
    shutil.copy(DATA / "hybrid_leg.yaml", leg_copy)
    page = tmp_path / "leg.html"
    assert main(["view-motion", "--params", str(leg_copy), "--html", str(page), "--fps", "5"]) == 0
    assert any(
        c["path"].startswith("/meshcat/leg/") for c in scene.embedded_commands(page.read_text())
    )
    quadruped = yaml.safe_load((DATA / "quadruped.yaml").read_text())
    quadruped["trunk"]["size_m"] = [1.5, 0.5, 0.4]
    trunk_file = tmp_path / "my_quadruped.yaml"
    trunk_file.write_text(yaml.safe_dump(quadruped))
    page = tmp_path / "trot.html"
    argv = [
        "view-quadruped",
        "--quadruped-params",
        str(trunk_file),
        "--html",
        str(page),
        "--periods",
        "1",
    ]
    assert main([*argv, "--fps", "4", "--params", str(leg_copy)]) == 0
    assert _trunk_boxes(page) == [
        (1.5, 0.5, 0.4)
    ]  # the file's trunk, not the packaged 1.2 x 0.5 x 0.25 m
    page = tmp_path / "mujoco_trot.html"
    argv = ["mujoco-quadruped", "--quadruped-params", str(trunk_file), "--html", str(page)]
    # no settling: the standing test may miss its targets (exit 1); the trot's page is written
    # either way
    assert main([*argv, "--settle", "0", "--hold", "0.05", "--periods", "0.05"]) in (0, 1)
    assert _trunk_boxes(page) == [(1.5, 0.5, 0.4)]
    capsys.readouterr()


# --------------------------------------------------------------- 4. work bounded before it starts
@pytest.mark.parametrize(
    "argv, words",
    [
        (["--period", "2000", "--periods", "20"], ["40000 s simulated", "limit is 60 s"]),
        (["--period", "30", "--periods", "20"], ["600 s simulated", "limit is 60 s"]),
        (["--step", "100"], ["--step", "0 < step_m <= 10 m"]),
        (["--step", "5"], ["lf leg", "leaves the workspace"]),
    ],
)
def test_mujoco_quadruped_refuses_before_simulating(argv, words, capsys):
    start = time.perf_counter()
    assert main(["mujoco-quadruped", *argv]) == 2
    assert time.perf_counter() - start < 2.0  # refused before the 5 s standing test, not after it
    line = _error(capsys)
    assert all(word in line for word in words), line


def test_a_design_problem_that_sizes_too_much_work_is_refused_by_name():
    from leg_pin.design.problem import default_problem_dict, problem_from_dict
    from leg_pin.errors import DesignError

    for section, key, value, words in [
        (
            "constraints",
            "workspace_grid",
            10**6,
            "workspace_grid = 1000000: must be an integer in [2, 100]",
        ),
        ("energy_trots", "samples", 2**40, "energy_trots.samples"),
        ("optimiser", "pop_size", 10**9, "pop_size"),
        ("peak_force_gaits", "swing_s", 1e300, "swing_s"),
    ]:
        raw = default_problem_dict()
        raw[section][key] = value
        with pytest.raises(DesignError, match=re.escape(words)):
            problem_from_dict(raw)
    raw = default_problem_dict()
    raw["peak_force_gaits"]["samples"] = 20001
    raw["peak_force_gaits"]["straight"]["steps_m"] = [0.1] * 30
    with pytest.raises(DesignError, match="samples per design breaks the limit 200000"):
        problem_from_dict(raw)


# --------------------------------------------------------------- 5. limits as documented
def test_the_documented_maxima_are_accepted_and_the_help_matches(capsys):
    from leg_pin.analysis.study.sweeps import convergence_nodes
    from leg_pin.motion.quadrature import MAX_NODES, quadrature

    # study --nodes 16384: the convergence run compares with 8192 nodes instead of asking for 32768
    assert convergence_nodes(1024) == 2048 and convergence_nodes(MAX_NODES) == MAX_NODES // 2
    quadrature(GaitSpec(), convergence_nodes(MAX_NODES))
    # quadruped --peak-instants: the help says even, the code takes every even count up to it
    with pytest.raises(SystemExit):
        main(["quadruped", "--help"])
    assert "an even number" in capsys.readouterr().out
    assert main(["quadruped", "--peak-instants", "20001"]) == 2
    assert "20001 breaks the limit 2 <= N <= 20000, a multiple of 2" in _error(capsys)
    # --connect-timeout is an option of --scheduler only, and bounded
    assert main(["design", "--connect-timeout", "-5"]) == 2
    assert "0 < connect_timeout <= 300 s" in _error(capsys)
    assert main(["design", "--connect-timeout", "5"]) == 2
    assert "--connect-timeout applies to --scheduler" in _error(capsys)


# --------------------------------------------------------------- 6. paths
def test_one_rule_for_what_outputs_and_inputs_may_share(tmp_path, capsys):
    (tmp_path / "DIR").mkdir()
    assert main(["gait", "--csv", f"{tmp_path}/DIR/missing/"]) == 2
    assert "names a folder (it ends in '/')" in _error(capsys)
    assert not (tmp_path / "DIR" / "missing").exists()
    same = tmp_path / "X.png"  # a figure's extension: --figure refuses any other at parsing
    assert main(["simulate", "--csv", str(same), "--figure", f"{tmp_path}/./X.png"]) == 2
    assert "--csv" in (line := _error(capsys)) and "is the same file" in line
    (tmp_path / "loop").symlink_to(tmp_path / "loop")
    assert main(["design", "--out", str(tmp_path / "loop" / "x"), "--budget", "24"]) == 2
    assert "Too many levels of symbolic links" in _error(capsys)
    out = tmp_path / "urdf"
    out.mkdir()
    sidecar = out / "quadruped.loops.yaml"
    shutil.copy(DATA / "quadruped.yaml", sidecar)
    assert main(["generate-urdf", "--quadruped-params", str(sidecar), "--out", str(out)]) == 2
    assert "it would overwrite quadruped.loops.yaml, the input --quadruped-params" in _error(capsys)
    assert sidecar.read_text() == (DATA / "quadruped.yaml").read_text()


# --------------------------------------------------------------- 7. physically plausible parameters
def test_impossible_but_finite_parameters_are_refused_by_name(tmp_path, capsys):
    leg = yaml.safe_load((DATA / "hybrid_leg.yaml").read_text())
    leg["inertia"]["crank"]["com_m"] = 5.0
    bad_leg = tmp_path / "crank.yaml"
    bad_leg.write_text(yaml.safe_dump(leg))
    assert main(["gait", "--params", str(bad_leg)]) == 2
    assert "inertia.crank.com = 5.0 m: outside the crank" in _error(capsys)
    leg = yaml.safe_load((DATA / "hybrid_leg.yaml").read_text())
    leg["inertia"]["leg_frame"]["com_xyz_m"] = [0.15, 0.0, -3.0]
    bad_leg.write_text(yaml.safe_dump(leg))
    assert main(["energy", "--params", str(bad_leg)]) == 2
    assert (
        "inertia.leg_frame.com_xyz_m" in (line := _error(capsys))
        and "z = -3.0 m lies outside" in line
    )
    quadruped = yaml.safe_load((DATA / "quadruped.yaml").read_text())
    quadruped["hips"].update(x_m=0.01, y_m=0.01)
    hips = tmp_path / "hips.yaml"
    hips.write_text(yaml.safe_dump(quadruped))
    (tmp_path / "urdf").mkdir()
    for argv in (
        ["generate-urdf", "--out", str(tmp_path / "urdf")],
        ["view-quadruped", "--html", str(tmp_path / "q.html")],
    ):
        assert main([*argv, "--quadruped-params", str(hips)]) == 2
        assert "legs collide at the nominal stance" in _error(capsys)
    assert list((tmp_path / "urdf").iterdir()) == [] and not (tmp_path / "q.html").exists()


# --------------------------------------------------------------- 2. a folder of outputs is one unit
def _snapshot(folder: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()
    }


def _design(out: Path, *more: str) -> int:
    argv = [
        "design",
        "--budget",
        "72",
        "--seed",
        "4",
        "--workers",
        "1",
        "--no-virtual-prototype",
        "--quiet",
    ]
    return main([*argv, "--out", str(out), *more])


@pytest.mark.slow
def test_a_design_folder_is_replaced_as_one_unit(tmp_path, capsys, monkeypatch):
    import errno

    from leg_pin._util import atomic as _atomic
    from leg_pin._util.folder import folder_unit

    out = tmp_path / "D"
    for k in range(6):  # a previous run with a larger front, and a file of the user's
        (out / f"design_{k:02d}").mkdir(parents=True)
        (out / f"design_{k:02d}" / "params.yaml").write_text(f"old {k}\n")
    for name in ("report.md", "pareto.csv", "front.png", "notes.txt"):
        (out / name).write_text(f"old {name}\n")
    before = _snapshot(out)
    # the input may not lie in what the run replaces
    assert _design(out, "--params", str(out / "design_00" / "params.yaml")) == 2
    assert "lies in design_00, which this run replaces" in _error(capsys)
    # a full disk on the third file: nothing of the old folder replaced, nothing left behind
    calls = []
    real_fsync = _atomic.os.fsync

    def full_disk(fd: int) -> None:
        calls.append(fd)
        if len(calls) == 3:
            raise OSError(errno.ENOSPC, "No space left on device")
        real_fsync(fd)

    monkeypatch.setattr(_atomic.os, "fsync", full_disk)
    assert _design(out) == 2
    assert "No space left on device" in _error(capsys)
    assert _snapshot(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["D"]  # no staging folder, no lock file
    monkeypatch.setattr(_atomic.os, "fsync", real_fsync)
    # another run holds the folder: refused at once, before any work
    with folder_unit(out):
        start = time.perf_counter()
        assert _design(out) == 2
        assert time.perf_counter() - start < 1.0
    assert "the folder is in use by another leg-pin run" in _error(capsys)
    # a complete run: its own files only, the previous run's extra design folders gone, the user's
    # file kept
    assert _design(out) == 0
    capsys.readouterr()
    rows = (out / "pareto.csv").read_text().splitlines()[2:]  # after the units and the header
    designs = sorted(p.name for p in out.glob("design_*"))
    assert len(designs) == len(rows) == 1 and (out / "notes.txt").read_text() == "old notes.txt\n"
    assert (out / "report.md").read_text().startswith("#")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["D"]
