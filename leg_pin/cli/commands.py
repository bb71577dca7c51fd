"""The ``leg-pin`` subcommands: one line each, name -> (module, one-line summary).

A subcommand module defines ``add_arguments(parser)`` (its options, from
:mod:`leg_pin.cli._options` where they are shared) and ``run(args) -> int`` (0 done, 1 a failed
check or a disagreement; bad input raises a :class:`~leg_pin.errors.LegPinError`, which the
command line turns into exit 2 and one line on stderr). Only the module of the subcommand being
run is imported, so ``leg-pin --help`` stays fast. Adding a subcommand is adding a line here.
"""

from __future__ import annotations

#: Subcommand name -> (module defining add_arguments and run, one-line summary for
#: ``leg-pin --help``).
COMMANDS: dict[str, tuple[str, str]] = {
    "crosscheck": (
        "leg_pin.cli.crosscheck",
        "the main job: hand model vs Pinocchio along the paper's gaits",
    ),
    "gait": (
        "leg_pin.cli.gait",
        "one leg's gait cycle through a dynamics model: forces as CSV or a summary",
    ),
    "energy": ("leg_pin.cli.energy", "energy index eta = PE / (m g L1) of one trot (eq. 107-108)"),
    "study": ("leg_pin.cli.study", "the paper's Fig. 5-7 analyses, claims verdict and sensitivity"),
    "quadruped": (
        "leg_pin.cli.quadruped",
        "the quadruped's trot: whole-robot forces, eta, base wrench, HyQ",
    ),
    "workspace": (
        "leg_pin.cli.workspace",
        "sample the foot workspace (Fig. 3) and print its extent",
    ),
    "view-motion": (
        "leg_pin.cli.view_motion",
        "record one leg's gait into a self-contained HTML page",
    ),
    "view-quadruped": (
        "leg_pin.cli.view_quadruped",
        "record the quadruped's trot into a self-contained HTML page",
    ),
    "generate-urdf": (
        "leg_pin.cli.generate_urdf",
        "write (or --check) the URDFs and loop sidecars",
    ),
    "params": (
        "leg_pin.cli.params",
        "write the packaged parameter file (--init PATH) to edit and pass to --params",
    ),
    "joint-states": (
        "leg_pin.cli.joint_states",
        "every joint position from the cylinder lengths "
        "(what a closed-loop robot_state_publisher needs)",
    ),
    "simulate": (
        "leg_pin.cli.simulate",
        "the MuJoCo virtual prototype: a gait with servoed cylinders vs the hand model "
        "(the ADAMS check)",
    ),
    "mujoco-quadruped": (
        "leg_pin.cli.mujoco_quadruped",
        "the quadruped standing in MuJoCo, then a servoed trot",
    ),
    "bench": ("leg_pin.cli.bench", "benchmarks measured side by side in one run"),
    "design": (
        "leg_pin.cli.design",
        "multi-objective design of the leg (NSGA-II), local pool or Dask cluster",
    ),
    "walk": (
        "leg_pin.cli.walk",
        "the quadruped trots in MuJoCo under a balance controller (force control, QP)",
    ),
}
