"""Every command that takes a robot (``--params``, ``--quadruped-params``) describes the robot
given, never the packaged one.

The user's robot is visibly different: a pantograph side l of 0.27 m (packaged 0.26 m: every link,
force and cylinder length changes) and a 2 m trunk with the hips 0.9 m from its middle (packaged 1.2
m and 0.5 m). Each command runs once, with the smallest options that still write its outputs, and
each output is checked against that robot: a page's scene data (the trunk box, the cross rods'
length 2 l, the hips' placement, a foot's track), a CSV's robot-dependent columns (cylinder lengths
against the inverse kinematics of the user's leg, feet under the user's hips), a report's numbers
(against the library run on the user's robot), and each time that the packaged robot would have
given something else.

The commands are enumerated from :data:`leg_pin.cli.commands.COMMANDS` and their parsers: a new
command that takes a robot fails :func:`test_every_command_that_takes_a_robot_is_checked_here` until
it has a check below.
"""

from __future__ import annotations

import argparse
import csv
import json
import re
from collections.abc import Callable
from dataclasses import dataclass
from importlib import import_module
from pathlib import Path

import numpy as np
import pytest
from helpers import PARAMS_TEXT, QUADRUPED_TEXT, assert_close

from leg_pin.cli import main
from leg_pin.cli.commands import COMMANDS
from leg_pin.model.kinematics import CYLINDERS, inverse_kinematics
from leg_pin.model.params import LegParameters, default_parameters, load_parameters
from leg_pin.model.quadruped_description import (
    LEG_NAMES,
    QuadrupedParameters,
    load_quadruped_parameters,
)
from leg_pin.viewer import _scene as scene

#: The user's leg: the packaged file with the pantograph side l = 0.27 m (packaged: 0.26 m).
USER_L_M = 0.27
#: The user's trunk box [m] and hip x [m] (packaged: 1.2 x 0.5 x 0.25 m, hips at +-0.5 m).
USER_TRUNK_M = (2.0, 0.5, 0.25)
USER_HIP_X_M = 0.9
#: The MuJoCo runs (the walk alone takes more than a few seconds: its 2 s start-up).
SLOW = {"walk", "simulate", "mujoco-quadruped"}


@dataclass(frozen=True)
class Robots:
    """The user's robot files and parameters, and the packaged robot's parameters for contrast."""

    leg_file: Path
    quadruped_file: Path
    leg: LegParameters
    quadruped: QuadrupedParameters
    packaged_leg: LegParameters
    packaged_quadruped: QuadrupedParameters


def _edited(text: str, pattern: str, replacement: str) -> str:
    new, count = re.subn(pattern, replacement, text, count=1, flags=re.M)
    assert count == 1, f"{pattern!r} not found in the packaged file"
    return new


@pytest.fixture(scope="module")
def robots(tmp_path_factory) -> Robots:
    folder = tmp_path_factory.mktemp("my_robot")
    leg_file, quadruped_file = folder / "my_leg.yaml", folder / "my_quadruped.yaml"
    leg_file.write_text(_edited(PARAMS_TEXT, r"^  l_m: 0\.260", f"  l_m: {USER_L_M}"))
    text = _edited(
        QUADRUPED_TEXT, r"size_m: \[1\.2, 0\.5, 0\.25\]", f"size_m: {list(USER_TRUNK_M)}"
    )
    quadruped_file.write_text(_edited(text, r"^  x_m: 0\.50", f"  x_m: {USER_HIP_X_M}"))
    leg = load_parameters(leg_file)
    return Robots(
        leg_file,
        quadruped_file,
        leg,
        load_quadruped_parameters(quadruped_file, leg=leg),
        default_parameters(),
        load_quadruped_parameters(),
    )


@dataclass
class Run:
    """One command run in-process with the user's robot: every robot option the command takes."""

    name: str
    robots: Robots
    folder: Path
    capsys: pytest.CaptureFixture[str]

    def __call__(self, *argv: str, codes: tuple[int, ...] = (0,)) -> str:
        """Run ``leg-pin NAME ARGV --params ... [--quadruped-params ...]``; its stdout (exit code in
        ``codes``)."""
        robot = ["--params", str(self.robots.leg_file)]
        if "--quadruped-params" in robot_options(self.name):
            robot += ["--quadruped-params", str(self.robots.quadruped_file)]
        self.capsys.readouterr()
        code = main([self.name, *argv, *robot])
        out, err = self.capsys.readouterr()
        assert code in codes, f"leg-pin {self.name} exited {code}: {err}"
        return out

    def path(self, name: str) -> Path:
        """A path in the run's folder."""
        return self.folder / name


def robot_options(name: str) -> set[str]:
    """The robot options (``--params``, ``--quadruped-params``) of a subcommand, read from its
    parser."""
    parser = argparse.ArgumentParser(prog=name)
    import_module(COMMANDS[name][0]).add_arguments(parser)
    text = parser.format_help()
    return {option for option in ("--params", "--quadruped-params") if f"{option} PATH" in text}


# ---------------------------------------------------------------------------- reading the outputs
def _columns(path: Path) -> dict[str, np.ndarray]:
    with path.open() as handle:
        rows = list(csv.reader(line for line in handle if not line.startswith("#")))
    values = np.array(rows[1:], dtype=float)
    return {name: values[:, k] for k, name in enumerate(rows[0])}


def _lengths(columns: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """(foot points, cylinder lengths) of a gait CSV, each (N, 3) [m]."""
    foot = np.column_stack([columns[f"p{axis}"] for axis in "xyz"])
    return foot, np.column_stack([columns[f"l_{c}"] for c in CYLINDERS])


def _assert_lengths_are_the_users(path: Path, robots: Robots, atol: float = 1e-9) -> None:
    """A gait CSV's cylinder lengths are the user's leg's at its foot points, not the packaged
    leg's."""
    foot, lengths = _lengths(_columns(path))
    assert_close(
        lengths,
        inverse_kinematics(foot, robots.leg).lengths,
        atol=atol,
        what=f"{path.name}: lengths [m]",
    )
    packaged = inverse_kinematics(foot, robots.packaged_leg, check=False).lengths
    assert np.abs(lengths - packaged).max() > 1e-3, f"{path.name}: the packaged leg's lengths"


def _page(path: Path) -> list[dict]:
    return scene.embedded_commands(path.read_text(encoding="utf-8"))


def _geometry(commands: list[dict], suffix: str) -> list[dict]:
    """The geometries of the objects whose meshcat path ends with ``suffix``."""
    return [
        c["object"]["geometries"][0]
        for c in commands
        if c["type"] == "set_object" and c["path"].endswith(suffix)
    ]


def _first_poses(commands: list[dict]) -> dict[str, np.ndarray]:
    """Meshcat path -> its first pose (4 x 4; the wire holds it column-major)."""
    poses: dict[str, np.ndarray] = {}
    for c in commands:
        if c["type"] == "set_transform" and c["path"] not in poses:
            poses[c["path"]] = np.array(c["matrix"], dtype=float).reshape(4, 4).T
    return poses


def _track(commands: list[dict], path: str) -> tuple[np.ndarray, np.ndarray]:
    """(times [s], positions (N, 3) [m]) of a moving body's track."""
    (animation,) = [c for c in commands if c["type"] == "set_animation"]
    (clip,) = [a["clip"] for a in animation["animations"] if a["path"] == path]
    (track,) = [t for t in clip["tracks"] if t["name"] == ".position"]
    return np.array(track["times"]), np.array(track["values"]).reshape(-1, 3)


def _assert_draws_the_users_leg(commands: list[dict], robots: Robots, legs: int) -> None:
    """Every cross rod FGJ is 2 l long: the user's l, not the packaged one."""
    rods = [g["height"] for g in _geometry(commands, "rod_fgj_0")]
    assert len(rods) == legs, rods
    assert rods == pytest.approx([2.0 * robots.leg.geometry.l] * legs, abs=1e-9)
    assert 2.0 * robots.packaged_leg.geometry.l not in rods


def _assert_draws_the_users_trunk(commands: list[dict], robots: Robots) -> None:
    """The trunk box is the user's, and every hip sits where the user's file puts it (trunk
    axes)."""
    (box,) = _geometry(commands, "/quadruped/trunk/trunk_0")
    assert (box["width"], box["height"], box["depth"]) == pytest.approx(
        robots.quadruped.trunk_size, abs=1e-12
    )
    assert robots.quadruped.trunk_size != robots.packaged_quadruped.trunk_size
    poses = _first_poses(commands)
    trunk = poses["/meshcat/quadruped/trunk"]
    for leg in LEG_NAMES:
        hip = poses[f"/meshcat/quadruped/{leg}_hip_mount"]
        in_trunk = trunk[:3, :3].T @ (hip[:3, 3] - trunk[:3, 3])
        assert_close(
            in_trunk,
            robots.quadruped.hip_position(leg),
            atol=1e-6,
            what=f"{leg} hip in the trunk [m]",
        )


def _assert_draws_the_users_quadruped(path: Path, robots: Robots) -> list[dict]:
    commands = _page(path)
    _assert_draws_the_users_trunk(commands, robots)
    _assert_draws_the_users_leg(commands, robots, legs=4)
    return commands


# ---------------------------------------------------------------------------- one check per command
def _gait(run: Run) -> None:
    run("--instants", "21", "--csv", str(run.path("gait.csv")))
    _assert_lengths_are_the_users(run.path("gait.csv"), run.robots)


def _simulate(run: Run) -> None:
    run("--instants", "21", "--csv", str(run.path("simulated.csv")))
    # the simulated foot points and lengths: the user's leg's kinematics (loops closed to round-off)
    _assert_lengths_are_the_users(run.path("simulated.csv"), run.robots, atol=1e-6)


def _crosscheck(run: Run) -> None:
    run("--instants", "21", "--out", str(run.path("crosscheck")))
    for model in ("hand", "pinocchio"):
        _assert_lengths_are_the_users(
            run.path("crosscheck") / f"validation_lateral_{model}.csv", run.robots
        )


def _energy(run: Run) -> None:
    from leg_pin.analysis.energy import trot_energy
    from leg_pin.motion.trot import TrotSpec

    printed = json.loads(run("--nodes", "8", "--json"))
    etas = [
        trot_energy(TrotSpec("straight", 0.6, 0.10, height_m=p.nominal_height), p, "hand", 8).eta
        for p in (run.robots.leg, run.robots.packaged_leg)
    ]
    assert printed["eta"] == pytest.approx(etas[0], rel=1e-12)
    assert abs(etas[0] / etas[1] - 1.0) > 1e-2


def _workspace(run: Run) -> None:
    from leg_pin.model.workspace import sample_workspace

    extent = json.loads(run("--grid", "6", "--json"))["extent_m"]
    mine, packaged = (
        sample_workspace(6, p).extent() for p in (run.robots.leg, run.robots.packaged_leg)
    )
    for axis in "xyz":
        assert extent[axis] == pytest.approx(list(mine[axis]), abs=1e-12), axis
    assert max(abs(mine["z"][k] - packaged["z"][k]) for k in (0, 1)) > 1e-2


def _joint_states(run: Run) -> None:
    from leg_pin.model.joint_states import joint_positions_from_cylinders

    lengths = (0.29, 0.29, 0.30)
    printed = json.loads(run("--lengths", ",".join(map(str, lengths)), "--json"))
    mine, packaged = (
        joint_positions_from_cylinders(lengths, p)
        for p in (run.robots.leg, run.robots.packaged_leg)
    )
    assert printed == pytest.approx({k: float(v) for k, v in mine.items()}, abs=1e-12)
    assert max(abs(float(mine[k]) - float(packaged[k])) for k in mine) > 1e-3


def _generate_urdf(run: Run) -> None:
    from leg_pin.loaders import load_pinocchio
    from leg_pin.loaders.mujoco import load_mujoco
    from leg_pin.viewer.bodies import visual_model_of

    urdf, mjcf = run.path("urdf"), run.path("mjcf")  # the MJCF files: mjcf/ beside --out
    urdf.mkdir()
    run("--out", str(urdf))
    robot = load_pinocchio("quadruped", urdf_path=urdf / "quadruped.urdf")
    trunk = [g for g in visual_model_of(robot).geometryObjects if g.name.startswith("trunk")]
    assert [tuple(2.0 * g.geometry.halfSide) for g in trunk] == [
        pytest.approx(USER_TRUNK_M, abs=1e-12)
    ]
    lf_hip = robot.model.frames[robot.model.getFrameId("lf_hip_mount")].placement.translation
    assert_close(lf_hip, [USER_HIP_X_M, 0.25, 0.0], atol=1e-12, what="lf hip in the URDF [m]")
    rods = [
        g
        for g in visual_model_of(
            load_pinocchio("leg", urdf_path=urdf / "hybrid_leg.urdf")
        ).geometryObjects
    ]
    (rod,) = [g for g in rods if g.name.startswith("rod_fgj")]
    assert 2.0 * rod.geometry.halfLength == pytest.approx(2.0 * USER_L_M, abs=1e-12)
    model = load_mujoco("quadruped", mjcf / "quadruped.xml").model
    assert model.geom("trunk_contact").size == pytest.approx(
        0.5 * np.asarray(USER_TRUNK_M), abs=1e-12
    )


def _view_motion(run: Run) -> None:
    from leg_pin.motion.gait import GaitSpec, foot_trajectory

    page = run.path("leg.html")
    run("--instants", "21", "--fps", "5", "--html", str(page))
    commands = _page(page)
    _assert_draws_the_users_leg(commands, run.robots, legs=1)
    # the configurations are the user's leg's: its foot follows the gait (the packaged leg's inverse
    # kinematics on these links would put it elsewhere)
    times, foot = _track(commands, "/meshcat/leg/foot")
    spec = GaitSpec(height_m=run.robots.leg.nominal_height)
    assert_close(foot, foot_trajectory(spec, times).p, atol=1e-9, what="recorded foot point I [m]")


def _view_quadruped(run: Run) -> None:
    from leg_pin.motion.trot import TrotSpec
    from leg_pin.quadruped.trot import trot_motion

    page = run.path("trot.html")
    run("--periods", "1", "--fps", "5", "--html", str(page))
    commands = _assert_draws_the_users_quadruped(page, run.robots)
    trot = TrotSpec("straight", 0.6, 0.10, height_m=run.robots.leg.nominal_height)
    for leg in LEG_NAMES:
        times, foot = _track(commands, f"/meshcat/quadruped/{leg}_foot")
        expected = trot_motion(trot, times, run.robots.quadruped).foot_world_m(leg)
        assert_close(foot, expected, atol=1e-9, what=f"{leg} foot in the world [m]")


def _quadruped(run: Run) -> None:
    from leg_pin.analysis.quadruped.trunk import compare_trunk_motion
    from leg_pin.loaders import load_pinocchio
    from leg_pin.motion.trot import TrotSpec
    from leg_pin.quadruped.dynamics import QuadrupedDynamics

    # --no-hyq: the HyQ section compares HyQ with the packaged hybrid leg whatever --params says
    # (baselines.hyq.compare_with_hybrid's default leg), so it is left out of this check
    out = run.path("quadruped")
    run("--out", str(out), "--no-sweep", "--no-hyq", "--nodes", "8", "--peak-instants", "2")
    report = (out / "quadruped_report.md").read_text()
    assert "trunk box 2 x 0.5 x 0.25 m, robot + payload weight m g = 2400 N" in report
    assert f"hips at (+-{USER_HIP_X_M:g}, +-0.25, 0) m" in report
    moving = json.loads((out / "quadruped_summary.json").read_text())["main"]["moving"]
    trot = TrotSpec("straight", 0.6, 0.10, height_m=run.robots.leg.nominal_height)
    etas = [
        compare_trunk_motion(
            trot, QuadrupedDynamics(load_pinocchio("quadruped", q)), 8, 2
        ).moving.eta
        for q in (run.robots.quadruped, run.robots.packaged_quadruped)
    ]
    assert moving["eta"] == pytest.approx(etas[0], rel=1e-12)
    assert abs(etas[0] / etas[1] - 1.0) > 1e-2


def _mujoco_quadruped(run: Run) -> None:
    from leg_pin.sim.stand import whole_robot_static_forces

    page = run.path("mujoco.html")
    # no settling: the standing test may miss its targets (exit 1); its report and the page are
    # written
    printed = run(
        "--settle", "0", "--hold", "0.005", "--periods", "0.02", "--html", str(page), codes=(0, 1)
    )
    (line,) = [s for s in printed.splitlines() if "vertical foot loads" in s]
    loads = {leg: float(v) for leg, v in re.findall(r"(\w\w) [-\d.]+ vs ([-\d.]+)", line)}
    mine, packaged = (
        whole_robot_static_forces(q)[1]
        for q in (run.robots.quadruped, run.robots.packaged_quadruped)
    )
    assert [loads[leg] for leg in LEG_NAMES] == pytest.approx(mine, abs=0.01)
    assert np.abs(mine - packaged).max() > 1.0
    _assert_draws_the_users_quadruped(page, run.robots)


def _walk(run: Run) -> None:
    from leg_pin.model.joint_states import stance_cylinder_lengths

    page, table = run.path("walk.html"), run.path("walk.csv")
    # the shortest walk: a measured 0.01 s cannot give every figure (exit 1); its outputs are
    # written
    run("--duration", "0.01", "--html", str(page), "--csv", str(table), codes=(0, 1))
    _assert_draws_the_users_quadruped(page, run.robots)
    columns = _columns(table)
    stance = stance_cylinder_lengths(run.robots.leg)
    for leg in LEG_NAMES:
        hip = run.robots.quadruped.hip_position(leg)
        feet = [columns[f"foot_{leg}_{axis}"][0] - columns[f"trunk_{axis}"][0] for axis in "xy"]
        assert_close(feet, hip[:2], atol=1e-3, what=f"{leg} foot under its hip at t = 0 [m]")
        for c in CYLINDERS:
            assert columns[f"length_{leg}_{c}"][0] == pytest.approx(
                stance[f"cylinder_{c}"], abs=1e-6
            ), (leg, c)


def _study(run: Run) -> None:
    from leg_pin.analysis.energy import trot_energy
    from leg_pin.motion.trot import TrotSpec

    out = run.path("study")
    run(
        "--out",
        str(out),
        "--no-sensitivity",
        "--no-convergence",
        "--peak-instants",
        "11",
        "--nodes",
        "8",
        "--quiet",
    )
    report = (out / "report.md").read_text()
    etas = [
        trot_energy(TrotSpec("straight", 0.6, 0.05, height_m=p.nominal_height), p, "hand", 8).eta
        for p in (run.robots.leg, run.robots.packaged_leg)
    ]
    assert f"eta = {etas[0]:.4f} at 50 mm" in report  # Fig. 6b's first point, the user's leg
    assert f"{etas[0]:.4f}" != f"{etas[1]:.4f}"


def _design(run: Run) -> None:
    from leg_pin.design.evaluate import evaluate_design
    from leg_pin.design.problem import load_problem

    out = run.path("design")
    summary = json.loads(run("--out", str(out), "--budget", "2", "--workers", "1", "--quiet",
                             "--no-virtual-prototype", "--json"))  # fmt: skip
    base = [load_problem(base=p) for p in (run.robots.leg, run.robots.packaged_leg)]
    mine, packaged = (evaluate_design(problem, problem.baseline_x()).metrics for problem in base)
    assert summary["baseline"]["peak_force_n"] == pytest.approx(mine["peak_force_n"], rel=1e-12)
    assert summary["baseline"]["eta"] == pytest.approx(mine["eta"], rel=1e-12)
    assert abs(mine["peak_force_n"] / packaged["peak_force_n"] - 1.0) > 1e-2


def _bench(run: Run) -> None:
    """bench prints timings, which describe no robot: it is run with the user's leg to see that it
    takes it, and nothing more can be checked. (Its crosscheck job and walk benchmark, left out
    here, time the packaged robot whatever --params says.)"""
    measured = json.loads(
        run("--instants", "2", "--repeats", "1", "--no-crosscheck", "--no-design", "--no-simulate",
            "--no-walk", "--json")
    )  # fmt: skip
    assert measured["samples"] == 2.0 and measured["hand_s"] > 0.0


#: Subcommand -> its check with the user's robot.
CHECKS: dict[str, Callable[[Run], None]] = {
    "bench": _bench,
    "crosscheck": _crosscheck,
    "design": _design,
    "energy": _energy,
    "gait": _gait,
    "generate-urdf": _generate_urdf,
    "joint-states": _joint_states,
    "mujoco-quadruped": _mujoco_quadruped,
    "quadruped": _quadruped,
    "simulate": _simulate,
    "study": _study,
    "view-motion": _view_motion,
    "view-quadruped": _view_quadruped,
    "walk": _walk,
    "workspace": _workspace,
}


def test_every_command_that_takes_a_robot_is_checked_here():
    takes_a_robot = {name for name in COMMANDS if robot_options(name)}
    assert set(CHECKS) == takes_a_robot
    assert {name for name in COMMANDS if "--quadruped-params" in robot_options(name)} == {
        "generate-urdf",
        "mujoco-quadruped",
        "quadruped",
        "view-quadruped",
        "walk",
    }


@pytest.mark.parametrize(
    "name", [pytest.param(n, marks=pytest.mark.slow) if n in SLOW else n for n in sorted(CHECKS)]
)
def test_the_output_describes_the_users_robot(name, robots, tmp_path, capsys):
    CHECKS[name](Run(name, robots, tmp_path, capsys))
