"""The ``leg-pin`` command line: one command, one error wrapper, --params on every subcommand, the
scripts' public contract (byte-identical gait CSVs, --json keys, exit codes) and the installed
wheel."""

from __future__ import annotations

import csv
import hashlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from helpers import assert_close

import leg_pin.cli.gait
from leg_pin.cli import build_parser, main
from leg_pin.cli.commands import COMMANDS
from leg_pin.model.params import DEFAULT_PARAMETERS_FILE
from leg_pin.motion.trajectory_csv import UNITS_LINE

REPO = Path(__file__).resolve().parents[2]
PACKAGED_PARAMS = REPO / "leg_pin" / "data" / DEFAULT_PARAMETERS_FILE
TEN_SUBCOMMANDS = {
    "generate-urdf",
    "workspace",
    "gait",
    "crosscheck",
    "view-motion",
    "energy",
    "study",
    "quadruped",
    "view-quadruped",
    "bench",
}

#: Subcommands that take no robot (no ``--params``): ``params`` writes the file the others read.
NO_ROBOT = {"params"}

#: sha256 of the CSVs scripts/gait.py writes after their units line (the scripts' public
#: contract). The hand model's were re-recorded when its batch path became the flat formulas of
#: dynamics.hand._formulas (<= 1.7e-15 relative per column against the former CSVs, in the
#: lengths, rates and forces); the Pinocchio one when the pantograph block's inverse changed its
#: last bits (<= 1.3e-15 relative per column against the pre-refactor CSV).
GAIT_CSV_SHA256 = {
    "validation": ([], "dcbef1337d372ee5bf35e8ee2563500822b8e2d3aa1ca3c802edfc0598fb79dd"),
    "straight": (
        ["--direction", "straight", "--step", "0.6", "--lift", "0.15"],
        "90298e2968ea80a8709f7863a46798c9a3d594ddf5fab2aa010f1c376e3452c8",
    ),
}
#: The Pinocchio gait's CSV, per column the sum of |value| over its rows. Pinocchio's last bits
#: differ between CPUs (Eigen's SIMD paths; on an AVX-512 machine the tau columns differ by 7e-13
#: relative), so this case compares its numbers to 1e-9, not its bytes.
GAIT_CSV_ABS_SUMS = {
    "pinocchio": (
        ["--model", "pinocchio"],
        [
            2001.0,
            0.0,
            66.7166,
            1500.8,
            0.0,
            200.0,
            400.0,
            0.0,
            800.4,
            3199.95788958,
            0.0,
            0.0,
            1201200.0,
            568.997255243,
            569.587506143,
            595.288273188,
            24.5462328609,
            24.4392175952,
            37.4269579458,
            8280090.05051,
            8305707.40997,
            270583.261914,
        ],
    ),
}
#: The keys scripts/energy.py --json printed before the refactor.
ENERGY_JSON_KEYS = {
    "cylinder", "direction", "distance_m", "energy_J", "energy_abs_J", "energy_signed_J", "eta",
    "eta_abs", "eta_hydraulic", "eta_signed", "ground_work_per_leg_J", "height_m",
    "hydraulic_energy_J", "leg_energy_abs_J", "leg_energy_signed_J", "legs", "lift_m", "load_n",
    "min_force_margin", "model", "peak_pressure_MPa", "period_s", "samples", "signed", "stance_s",
    "step_m", "supply", "supply_can_deliver", "swing_s", "weight_n",
}  # fmt: skip
#: The keys scripts/bench.py --json --no-crosscheck printed before the refactor (crosscheck_s comes
#: on top).
BENCH_JSON_KEYS = {
    "hand_cpu_s", "hand_over_pinocchio_speedup", "hand_s", "hand_samples_per_s", "pinocchio_cpu_s",
    "pinocchio_over_rnea", "pinocchio_over_rnea_cpu", "pinocchio_s", "pinocchio_samples_per_s",
    "pinocchio_us_per_sample", "rnea_cpu_us", "rnea_us", "samples",
}  # fmt: skip


def _columns(path: Path) -> dict[str, np.ndarray]:
    with path.open() as handle:
        rows = list(csv.reader(line for line in handle if not line.startswith("#")))
    header, values = rows[0], np.array(rows[1:], dtype=float)
    return {name: values[:, k] for k, name in enumerate(header)}


def _leg_file(tmp_path: Path, name: str, edit) -> Path:
    raw = yaml.safe_load(PACKAGED_PARAMS.read_text())
    edit(raw)
    path = tmp_path / name
    path.write_text(yaml.safe_dump(raw))
    return path


def _one_error_line(err: str, prefix: str) -> str:
    assert "Traceback" not in err
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith(prefix), err
    return lines[0]


# ---------------------------------------------------------------------------- one command
def test_help_lists_every_subcommand_with_a_summary():
    run = subprocess.run(
        [sys.executable, "-m", "leg_pin", "--help"],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=60,
    )
    assert run.returncode == 0, run.stderr
    assert set(COMMANDS) >= TEN_SUBCOMMANDS
    flat = " ".join(run.stdout.split())
    for name, (_, summary) in COMMANDS.items():
        assert f"{name} {' '.join(summary.split())}" in flat, name
    assert "exit codes: 0 done, 1 failed check" in flat


def test_every_subcommand_has_help_and_takes_params(capsys):
    for name in COMMANDS:
        with pytest.raises(SystemExit) as done:
            main([name, "--help"])
        assert done.value.code == 0
        assert ("--params PATH" in capsys.readouterr().out) == (name not in NO_ROBOT), name


def test_trot_options_have_one_set_of_defaults():
    """energy, quadruped and view-quadruped: the same trot unless told otherwise."""
    seen = set()
    for name, extra in (
        ("energy", []),
        ("quadruped", []),
        ("view-quadruped", ["--html", "x.html"]),
    ):
        args = build_parser(name).parse_args([name, *extra])
        seen.add((args.direction, args.step, args.lift, args.period, args.load, args.height))
    assert seen == {("straight", 0.6, 0.10, 1.0, 1200.0, None)}  # height None: the parameter file's


# ---------------------------------------------------------------------------- the scripts' contract
@pytest.mark.parametrize("case", sorted(GAIT_CSV_SHA256) + sorted(GAIT_CSV_ABS_SUMS))
def test_gait_script_csv_is_byte_identical_to_the_pre_refactor_one(tmp_path, case):
    argv, expected = GAIT_CSV_SHA256.get(case) or GAIT_CSV_ABS_SUMS[case]
    out = tmp_path / "gait.csv"
    run = subprocess.run(
        [sys.executable, str(REPO / "scripts" / "gait.py"), *argv, "--csv", str(out)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    # the units line came later: the file after it is the pre-refactor one, byte for byte
    units, rest = out.read_bytes().split(b"\n", 1)
    assert units.decode() == UNITS_LINE
    if case in GAIT_CSV_SHA256:
        assert hashlib.sha256(rest).hexdigest() == expected
    else:
        sums = np.abs(np.loadtxt(out, delimiter=",", skiprows=2)).sum(axis=0)
        for column, (got, want) in enumerate(
            zip(sums, expected, strict=True)
        ):  # each to 1e-9 of itself
            assert_close(
                got,
                want,
                rtol=1e-9,
                atol=1e-12,
                what=f"{case} gait CSV column {column}: sum of |value|",
            )


#: Command -> a former spelling of a count option (removed before any release) and a value its
#: option accepts.
FORMER_SPELLINGS = [
    ("gait", "--samples", "11"),
    ("simulate", "--samples", "11"),
    ("crosscheck", "--samples", "11"),
    ("view-motion", "--samples", "11"),
    ("bench", "--samples", "11"),
    ("energy", "--samples", "64"),
    ("study", "--energy-samples", "64"),
    ("study", "--peak-samples", "11"),
    ("quadruped", "--energy-samples", "64"),
    ("quadruped", "--peak-samples", "12"),
]


@pytest.mark.parametrize(("command", "old", "value"), FORMER_SPELLINGS)
def test_a_former_spelling_is_a_usage_error_and_not_in_the_help(
    command, old, value, capsys, monkeypatch
):
    assert main([command, old, value]) == 2
    line = _one_error_line(capsys.readouterr().err, f"leg-pin {command}: error: ")
    assert line == f"leg-pin {command}: error: unrecognized arguments: {old} {value}"
    monkeypatch.setenv("COLUMNS", "200")  # help lines unwrapped (argparse breaks at hyphens)
    with pytest.raises(SystemExit):
        build_parser(command).parse_args([command, "--help"])
    help_text = capsys.readouterr().out
    assert old not in help_text and "deprecated" not in help_text


def test_energy_json_keeps_its_keys(capsys):
    assert (
        main(
            [
                "energy",
                "--direction",
                "lateral",
                "--step",
                "0.1",
                "--lift",
                "0.05",
                "--nodes",
                "64",
                "--json",
            ]
        )
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert set(out) == ENERGY_JSON_KEYS
    assert_close(
        out["eta"], out["energy_J"] / (out["weight_n"] * out["step_m"]), rtol=1e-14, what="eta"
    )


def test_bench_json_keeps_its_keys_and_uses_the_error_wrapper(capsys):
    assert (
        main(
            [
                "bench",
                "--instants",
                "21",
                "--repeats",
                "1",
                "--no-crosscheck",
                "--no-design",
                "--no-simulate",
                "--no-walk",
                "--json",
            ]
        )
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert set(out) == BENCH_JSON_KEYS and out["samples"] == 21
    assert main(["bench", "--instants", "1", "--no-crosscheck"]) == 2
    line = _one_error_line(capsys.readouterr().err, "leg-pin bench: error: ")
    assert "argument --instants: 1 breaks the limit 2 <= N <= 20001" in line


# ---------------------------------------------------------------------------- one error wrapper
def test_usage_errors_exit_2_with_one_line(capsys):
    assert main(["gait", "--no-such-option"]) == 2
    assert "unrecognized arguments: --no-such-option" in _one_error_line(
        capsys.readouterr().err, "leg-pin gait: error:"
    )
    assert main(["gait", "--step", "long"]) == 2
    assert "--step: invalid float value: 'long'" in _one_error_line(
        capsys.readouterr().err, "leg-pin gait: error:"
    )
    assert main(["no-such-command"]) == 2
    assert "invalid choice: 'no-such-command'" in _one_error_line(
        capsys.readouterr().err, "leg-pin: error:"
    )
    assert main([]) == 2
    assert "give a subcommand" in _one_error_line(capsys.readouterr().err, "leg-pin: error:")


def test_bad_values_exit_2_with_one_collapsed_line(tmp_path, capsys):
    out = tmp_path / "gait.csv"
    assert main(["gait", "--direction", "lateral", "--step", "0.8", "--csv", str(out)]) == 2
    line = _one_error_line(capsys.readouterr().err, "leg-pin gait: error: ")
    assert "leaves the workspace" in line and "  " not in line
    assert not out.exists()


def test_interrupt_exits_130_with_one_line(monkeypatch, capsys):
    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(leg_pin.cli.gait, "run", interrupted)
    assert main(["gait"]) == 130
    assert capsys.readouterr().err == "leg-pin gait: interrupted\n"


def test_an_unexpected_exception_keeps_its_traceback(monkeypatch):
    def bug(args):
        raise ZeroDivisionError("a bug, not a user error")

    monkeypatch.setattr(leg_pin.cli.gait, "run", bug)
    with pytest.raises(ZeroDivisionError, match="a bug"):
        main(["gait"])


# ---------------------------------------------------------------------------- --params
def test_a_changed_leg_gives_other_forces_and_both_models_still_agree(tmp_path, capsys):
    """A heavier foot and a shorter lateral crank l7 (a user's own leg): the kinematic columns stay,
    the forces change, and the hand model and Pinocchio (built in memory from the file) agree on
    it."""

    def edit(raw):
        raw["geometry"]["l7_m"] = 0.13
        raw["inertia"]["foot"]["mass_kg"] = 2.0

    mine = _leg_file(tmp_path, "my_leg.yaml", edit)
    paths = {k: tmp_path / f"{k}.csv" for k in ("packaged", "hand", "pinocchio")}
    assert main(["gait", "--instants", "201", "--csv", str(paths["packaged"])]) == 0
    for model in ("hand", "pinocchio"):
        argv = [
            "gait",
            "--params",
            str(mine),
            "--model",
            model,
            "--instants",
            "201",
            "--csv",
            str(paths[model]),
        ]
        assert main(argv) == 0
    packaged, hand, pin_ = (_columns(paths[k]) for k in ("packaged", "hand", "pinocchio"))
    for name in ("t", "px", "py", "pz", "vx", "ay", "fz_ground"):
        assert_close(
            hand[name],
            packaged[name],
            atol=0.0,
            what=f"{name}: the gait does not depend on the leg",
        )
    tau = [f"tau_{c}" for c in ("upper", "lower", "swing")]
    change = max(np.abs(hand[c] - packaged[c]).max() for c in tau)
    assert change > 10.0, f"forces changed by only {change:g} N"
    assert (
        np.abs(hand["l_swing"] - packaged["l_swing"]).max() > 1e-3
    )  # l7 moves the swing cylinder's stroke
    for c in [*tau, "l_upper", "l_swing", "ldot_swing"]:
        assert_close(
            pin_[c], hand[c], rtol=1e-9, what=f"{c}: Pinocchio vs hand model on the user's leg"
        )


@pytest.mark.parametrize(
    ("edit", "words"),
    [
        (lambda raw: raw["geometry"].update(l11_m=0.1), ["geometry", "unknown key", "l11_m"]),
        (lambda raw: raw["inertia"]["crank"].update(mass_kg=-1.0), ["crank", "mass", "-1"]),
    ],
    ids=["unknown-key", "negative-mass"],
)
@pytest.mark.parametrize("name", sorted(set(COMMANDS) - NO_ROBOT))
def test_a_bad_parameter_file_exits_2_naming_the_key(tmp_path, capsys, name, edit, words):
    bad = _leg_file(tmp_path, "bad_leg.yaml", edit)
    extra = {
        "view-motion": ["--html", str(tmp_path / "x.html")],
        "view-quadruped": ["--html", str(tmp_path / "x.html")],
    }
    extra.update(
        {
            k: ["--out", str(tmp_path / "out")]
            for k in ("crosscheck", "study", "quadruped", "generate-urdf")
        }
    )
    extra["design"] = ["--out", str(tmp_path / "out"), "--quiet", "--no-virtual-prototype"]
    assert main([name, "--params", str(bad), *extra.get(name, [])]) == 2
    line = _one_error_line(capsys.readouterr().err, f"leg-pin {name}: error: ")
    for word in words:
        assert word in line, line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad_leg.yaml"]  # nothing written


def test_generate_urdf_writes_the_users_leg(tmp_path, capsys):
    mine = _leg_file(tmp_path, "my_leg.yaml", lambda raw: raw["geometry"].update(l7_m=0.13))
    out = tmp_path / "urdf"
    out.mkdir()
    assert main(["generate-urdf", "--params", str(mine), "--out", str(out)]) == 0
    assert main(["generate-urdf", "--params", str(mine), "--out", str(out), "--check"]) == 0
    assert main(["generate-urdf", "--out", str(out), "--check"]) == 1  # the packaged leg differs
    assert "hybrid_leg.urdf" in capsys.readouterr().err


# ---------------------------------------------------------------------------- installed as a wheel
_DEPENDENCY_PATHS = """\
import os, site, sys
for d in {dirs!r}:
    if os.path.isdir(d) and d not in sys.path:
        sys.path.append(d)
        for name in sorted(os.listdir(d)):
            if name.endswith(".pth") and "leg_pin" not in name:
                site.addpackage(d, name, None)
"""


def _see_the_running_dependencies(python: Path) -> None:
    """Let a fresh venv import the running interpreter's installed packages, but not its leg_pin.

    Works whether the tests run inside a virtual environment or not: the running interpreter's own
    package folders (``sys.path``'s site-/dist-packages) are appended after the venv's, with their
    ``.pth`` files (pinocchio's wheel adds its prefix by one) except leg_pin's editable-install one,
    so the checkout is never on the venv's path and its wheel comes first.
    """
    dirs = [p for p in sys.path if Path(p).name in ("site-packages", "dist-packages")]
    purelib = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        capture_output=True,
        text=True,
        check=True,
        timeout=60,
    ).stdout.strip()
    (Path(purelib) / "_running_dependencies.py").write_text(_DEPENDENCY_PATHS.format(dirs=dirs))
    (Path(purelib) / "_running_dependencies.pth").write_text("import _running_dependencies\n")


@pytest.mark.slow
def test_the_installed_wheel_works_from_any_directory(tmp_path):
    wheels = tmp_path / "wheels"
    build = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "-q",
            "-w",
            str(wheels),
            str(REPO),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert build.returncode == 0, build.stderr
    (wheel,) = wheels.glob("leg_pin-*.whl")
    venv = tmp_path / "venv"
    # no pip of its own (ensurepip costs seconds): the running pip installs into it (--python)
    made = subprocess.run(
        [sys.executable, "-m", "venv", "--without-pip", str(venv)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert made.returncode == 0, made.stderr
    bindir = venv / ("Scripts" if os.name == "nt" else "bin")
    python = bindir / "python"
    _see_the_running_dependencies(python)
    install = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "--python",
            str(python),
            "install",
            "--no-deps",
            "--no-index",
            "-q",
            str(wheel),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert install.returncode == 0, install.stderr
    work = tmp_path / "elsewhere"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    where = subprocess.run(
        [str(python), "-c", "import leg_pin, pinocchio; print(leg_pin.__file__)"],
        capture_output=True,
        text=True,
        cwd=work,
        env=env,
        timeout=60,
    )
    assert where.returncode == 0, where.stderr
    assert Path(where.stdout.strip()).is_relative_to(venv), (
        where.stdout
    )  # the wheel's copy, not the checkout
    leg_pin_exe = bindir / "leg-pin"

    def run(*argv: str) -> subprocess.CompletedProcess:
        return subprocess.run(
            [str(leg_pin_exe), *argv],
            capture_output=True,
            text=True,
            cwd=work,
            env=env,
            timeout=300,
        )

    cross = run("crosscheck", "--out", "X", "--instants", "201")
    assert cross.returncode == 0, cross.stderr
    assert "models agree" in cross.stdout and (work / "X" / "fig4_cylinder_forces.png").is_file()
    copy = work / "urdf_copy"
    shutil.copytree(REPO / "urdf", copy)
    shutil.copytree(REPO / "mjcf", work / "mjcf")  # --mjcf-out defaults to mjcf/ beside --out
    check = run("generate-urdf", "--check", "--out", str(copy))
    assert check.returncode == 0, check.stderr
    urdf = copy / "hybrid_leg.urdf"
    urdf.write_text(urdf.read_text().replace('value="4"', 'value="4.5"', 1))
    drifted = run("generate-urdf", "--check", "--out", str(copy))
    assert drifted.returncode == 1 and "hybrid_leg.urdf" in drifted.stderr
