"""The generate-urdf command: the committed files match the generator, and --check detects drift."""

import pytest
from helpers import REPO

from leg_pin.cli import main as leg_pin_main
from leg_pin.model.urdf import generated_files, stale_files


def generate_main(argv):
    """``leg-pin generate-urdf ARGV``: the subcommand through the command line's one error
    wrapper."""
    return leg_pin_main(["generate-urdf", *argv])


def test_committed_files_match_the_generator(capsys):
    assert stale_files(REPO / "urdf") == []
    assert generate_main(["--check", "--out", str(REPO / "urdf")]) == 0


def test_check_mode_detects_drift(tmp_path, params, capsys):
    assert generate_main(["--out", str(tmp_path)]) == 0
    assert generate_main(["--check", "--out", str(tmp_path)]) == 0
    urdf = tmp_path / "hybrid_leg.urdf"
    urdf.write_text(urdf.read_text().replace('value="4"', 'value="4.5"'))
    assert generate_main(["--check", "--out", str(tmp_path)]) == 1
    assert "hybrid_leg.urdf" in capsys.readouterr().err
    # a changed parameter changes the generated URDF
    assert (
        generated_files(params.replace(geometry__l7=0.12))["hybrid_leg.urdf"]
        != generated_files(params)["hybrid_leg.urdf"]
    )
    (tmp_path / "plain").write_text("a file\n")  # a missing --out is created, a file is refused
    assert generate_main(["--out", str(tmp_path / "plain")]) == 2
    assert "cannot write --out" in (err := capsys.readouterr().err) and "is not a folder" in err
    assert not list(tmp_path.glob(".*.tmp"))


def test_a_model_mujoco_refuses_is_one_line_and_nothing_is_written(tmp_path, capsys):
    text = (REPO / "leg_pin" / "data" / "hybrid_leg.yaml").read_text()
    params = tmp_path / "tiny_foot.yaml"
    params.write_text(text.replace("mass_kg: 0.8\n", "mass_kg: 1.0e-20\n", 1))
    out = tmp_path / "urdf"
    out.mkdir()
    assert generate_main(["--params", str(params), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "MuJoCo cannot compile" in err and "mass" in err, err
    assert list(out.iterdir()) == [] and not (tmp_path / "mjcf").exists()


@pytest.mark.parametrize(
    ("tool", "module", "attribute"),
    [
        ("Pinocchio", "leg_pin.loaders.pinocchio", "load_pinocchio"),
        ("yourdfpy", "yourdfpy.URDF", "load"),
    ],
)
def test_a_model_another_tool_refuses_is_one_line_naming_it(
    tool, module, attribute, tmp_path, capsys, monkeypatch
):
    """Pinocchio and yourdfpy load every generated model before anything is written."""
    import importlib

    def refuse(*args, **kwargs):
        raise ValueError("inertia of body crank_aof is not positive definite\n(second line)")

    if module == "yourdfpy.URDF":
        import yourdfpy

        monkeypatch.setattr(yourdfpy.URDF, attribute, staticmethod(refuse))
    else:
        monkeypatch.setattr(importlib.import_module(module), attribute, refuse)
    out = tmp_path / "urdf"
    out.mkdir()
    assert generate_main(["--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert (
        f"{tool} cannot load the generated leg: inertia of body crank_aof is not positive definite"
        in err
    )
    assert list(out.iterdir()) == [] and not (tmp_path / "mjcf").exists()
