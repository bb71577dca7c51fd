"""``leg-pin params --init PATH``: the packaged parameter files, copied byte for byte, ready for
``--params`` / ``--quadruped-params``; an existing file is refused unless ``--force``."""

from __future__ import annotations

from importlib import resources

import pytest

from leg_pin.cli import main
from leg_pin.model.params import default_parameters, load_parameters
from leg_pin.model.quadruped_description import load_quadruped_parameters


def _packaged(name: str) -> bytes:
    return resources.files("leg_pin").joinpath("data", name).read_bytes()


def _one_error_line(err: str) -> str:
    assert "Traceback" not in err
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("leg-pin params: error: "), err
    return lines[0]


def test_the_leg_file_is_the_packaged_one_and_loads_as_the_defaults(tmp_path, capsys):
    path = tmp_path / "my_robot" / "deeper" / "leg.yaml"  # missing folders are created
    assert main(["params", "--init", str(path)]) == 0
    assert capsys.readouterr().out == f"wrote {path}\n"
    assert path.read_bytes() == _packaged("hybrid_leg.yaml")
    assert b"# paper:" in path.read_bytes()  # the comments come along
    assert load_parameters(path) == default_parameters()
    assert sorted(p.name for p in path.parent.iterdir()) == ["leg.yaml"]  # no temporary file


def test_the_quadruped_file_is_the_packaged_one_and_loads_as_the_defaults(tmp_path, capsys):
    path = tmp_path / "quadruped.yaml"
    assert main(["params", "--init", str(path), "--quadruped"]) == 0
    assert capsys.readouterr().out == f"wrote {path}\n"
    assert path.read_bytes() == _packaged("quadruped.yaml")
    assert load_quadruped_parameters(path) == load_quadruped_parameters()


def test_a_command_takes_the_written_files(tmp_path, capsys):
    leg, quadruped = tmp_path / "leg.yaml", tmp_path / "quadruped.yaml"
    assert main(["params", "--init", str(leg)]) == 0
    assert main(["params", "--init", str(quadruped), "--quadruped"]) == 0
    capsys.readouterr()
    assert main(["joint-states", "--params", str(leg), "--robot", "quadruped"]) == 0
    assert main(["workspace", "--params", str(leg), "--grid", "4"]) == 0
    assert "reachable samples" in capsys.readouterr().out
    out, mjcf = tmp_path / "urdf", tmp_path / "mjcf"
    out.mkdir()
    mjcf.mkdir()
    argv = ["--params", str(leg), "--quadruped-params", str(quadruped), "--out", str(out)]
    assert main(["generate-urdf", *argv, "--mjcf-out", str(mjcf)]) == 0
    assert (out / "quadruped.urdf").is_file()


@pytest.mark.parametrize("quadruped", [False, True], ids=["leg", "quadruped"])
def test_an_existing_file_is_refused_unless_force(tmp_path, capsys, quadruped):
    path = tmp_path / "mine.yaml"
    path.write_text("geometry: {}\n")
    extra = ["--quadruped"] if quadruped else []
    assert main(["params", "--init", str(path), *extra]) == 2
    line = _one_error_line(capsys.readouterr().err)
    assert str(path) in line and "--force" in line, line
    assert path.read_text() == "geometry: {}\n"  # left alone
    assert main(["params", "--init", str(path), *extra, "--force"]) == 0
    name = "quadruped.yaml" if quadruped else "hybrid_leg.yaml"
    assert path.read_bytes() == _packaged(name)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine.yaml"]


@pytest.mark.parametrize(
    ("make", "target", "words"),
    [
        (lambda tmp: (tmp / "a_folder").mkdir(), "a_folder", ["a_folder", "folder"]),
        (
            lambda tmp: (tmp / "a_file").write_text(""),
            "a_file/leg.yaml",
            ["a_file", "not a folder"],
        ),
    ],
    ids=["a-folder", "a-file-on-the-way"],
)
def test_an_unwritable_path_is_one_line_and_nothing_is_written(
    tmp_path, capsys, make, target, words
):
    make(tmp_path)
    before = sorted(p.name for p in tmp_path.iterdir())
    assert main(["params", "--init", str(tmp_path / target), "--force"]) == 2
    line = _one_error_line(capsys.readouterr().err)
    for word in words:
        assert word in line, line
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_init_is_required(capsys):
    assert main(["params"]) == 2
    assert "--init" in _one_error_line(capsys.readouterr().err)
