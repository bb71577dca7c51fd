"""The cylinder as a design variable (bore, rod, supply pressure) and the hydraulic objectives
(the robot's peak supply flow, its mean hydraulic power) against direct computations, bad input."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
import yaml
from helpers import assert_close, one_line

from leg_pin.analysis.energy.hydraulics import supply_energy, supply_flow
from leg_pin.cli import main as cli_main
from leg_pin.design.evaluate import (
    PENALTY_FLOW_M3_S,
    PENALTY_FORCE_N,
    PENALTY_POWER_W,
    evaluate_design,
)
from leg_pin.design.nsga2 import optimise
from leg_pin.design.outputs import PARETO_CSV, REPORT_NAME, pareto_columns, write_outputs
from leg_pin.design.problem import (
    OBJECTIVE_NAMES,
    OBJECTIVES,
    default_problem_dict,
    load_problem,
    problem_from_dict,
)
from leg_pin.dynamics import get_model
from leg_pin.errors import DesignError
from leg_pin.hydraulics.spec import L_PER_MIN
from leg_pin.model.params import load_parameters
from leg_pin.model.schema import DESIGN_VARIABLES
from leg_pin.motion.gait import foot_trajectory
from leg_pin.motion.quadrature import quadrature
from leg_pin.motion.trot import TrotSpec

BORE, ROD, SUPPLY = (f"hydraulics.cylinder.{k}" for k in ("bore_m", "rod_m", "supply_pa"))
HYDRAULIC = ["peak_supply_flow_m3_s", "mean_hydraulic_power_w"]


def _raw(objectives=None, **bounds):
    """The packaged problem's mapping with ``objectives`` and the cylinder variables' bounds
    (``bore=[lo, hi]``, ``rod=``, ``supply=``) added."""
    raw = default_problem_dict()
    names = {"bore": BORE, "rod": ROD, "supply": SUPPLY}
    for key, value in bounds.items():
        raw["variables"][names[key]] = value
    if objectives is not None:
        raw["objectives"] = objectives
    return raw


@pytest.fixture(scope="module")
def hydraulic_problem():
    """The packaged problem with the cylinder varied and all four objectives, hydraulic first."""
    return problem_from_dict(
        _raw(
            [*HYDRAULIC, "peak_force_n", "eta"],
            bore=[0.028, 0.040],
            rod=[0.014, 0.022],
            supply=[15e6, 24e6],
        )
    )


@pytest.fixture(scope="module")
def paper_hydraulics(hydraulic_problem):
    """The paper's leg evaluated with the hydraulic objectives."""
    return evaluate_design(hydraulic_problem, hydraulic_problem.baseline_x())


def _trot_rates(problem, params, times_shift=0.0):
    """Per trot of the problem: (the trot, quadrature weights, cylinder rates at the nodes shifted
    by ``times_shift`` periods), computed directly at the leg's own height."""
    model = get_model("hand", params)
    out = []
    for direction, step, lift in problem.trots.cases:
        trot = TrotSpec(
            direction,
            step,
            lift,
            problem.trots.period_s,
            problem.trots.load_n,
            height_m=params.nominal_height,
        )
        t, w = quadrature(trot.gait(), problem.trots.samples)
        traj = foot_trajectory(trot.gait(), t + times_shift * trot.period_s)
        ldot = model.inverse_dynamics(traj.p, traj.v, traj.a, traj.f_ground).ldot
        out.append((trot, w, ldot))
    return out


# ------------------------------------------------------------------------------------ variables
def test_bore_rod_and_supply_are_design_variables_of_the_cylinder_section(params):
    for name, key in ((BORE, "bore_m"), (ROD, "rod_m"), (SUPPLY, "supply_pa")):
        field = DESIGN_VARIABLES[name]
        assert field.replace_key == f"hydraulics__cylinder__{key}"
        assert field.value_of(params) == getattr(params.hydraulics.cylinder, key)


def test_a_design_vector_sizes_its_legs_cylinder(hydraulic_problem, params):
    problem = hydraulic_problem
    x = problem.baseline_x()
    assert problem.parameters(x) == params and problem.hydraulic_names == (BORE, ROD, SUPPLY)
    x[problem.names.index(BORE)] = 0.036
    x[problem.names.index(ROD)] = 0.018
    x[problem.names.index(SUPPLY)] = 17.5e6
    cyl = problem.parameters(x).hydraulics.cylinder
    assert (cyl.bore_m, cyl.rod_m, cyl.supply_pa) == (0.036, 0.018, 17.5e6)
    assert cyl.return_pa == params.hydraulics.cylinder.return_pa  # the rest is the starting leg's
    assert problem.parameters(x).geometry == params.geometry


def test_the_hydraulic_margin_is_each_designs_own_cylinders(hydraulic_problem, paper_hydraulics):
    """With return pressure 0 the supply's forces scale with p_s: (1 - margin) p_s is the same."""
    problem = hydraulic_problem
    x = problem.baseline_x()
    x[problem.names.index(SUPPLY)] = 15e6
    low = evaluate_design(problem, x)
    m21, m15 = paper_hydraulics.metrics["min_hydraulic_margin"], low.metrics["min_hydraulic_margin"]
    assert_close((1.0 - m15) * 15e6, (1.0 - m21) * 21e6, rtol=1e-12, what="margin x supply")
    assert m15 < 0.0 and "hydraulic_margin" in low.violated  # 15 MPa cannot carry the 0.9 m step
    assert any("supply 15 MPa, bore 32 mm, rod 20 mm" in v for v in low.violations)


def test_a_non_cylinder_outside_the_checked_box_is_an_infeasible_design(hydraulic_problem):
    """Bounds with rod >= bore are refused at load; a vector beyond them (rod > bore) is still
    evaluated as infeasible, the chosen objectives' penalties in F."""
    problem = hydraulic_problem
    x = problem.baseline_x()
    x[problem.names.index(ROD)] = 0.035
    e = evaluate_design(problem, x)
    assert not e.feasible and (e.G == 1.0).all()
    assert list(e.F[:3]) == [PENALTY_FLOW_M3_S, PENALTY_POWER_W, PENALTY_FORCE_N]
    assert "rod_m = 0.035 breaks the limit 0 < rod_m < bore_m = 0.032 m" in e.violations[0]


# ----------------------------------------------------------------------------------- objectives
def test_peak_supply_flow_is_the_robots_peak_from_the_trots_rates(
    hydraulic_problem, paper_hydraulics, params
):
    """Each leg's flow from supply_flow on the rates computed directly at the quadrature nodes;
    the other diagonal pair's at the nodes half a period later, evaluated as such."""
    cyl = params.hydraulics.cylinder
    now = _trot_rates(hydraulic_problem, params)
    later = _trot_rates(hydraulic_problem, params, 0.5)
    peaks = []
    for (_, _, ldot), (_, _, ldot_later) in zip(now, later, strict=True):
        robot = 2.0 * supply_flow(ldot, cyl).sum(axis=1) + 2.0 * supply_flow(ldot_later, cyl).sum(
            axis=1
        )
        peaks.append(robot.max())
    m = paper_hydraulics.metrics
    for i, peak in enumerate(peaks):
        assert_close(m[f"peak_supply_flow_{i}_m3_s"], peak, rtol=1e-10, what=f"trot {i} peak")
    assert_close(m["peak_supply_flow_m3_s"], max(peaks), rtol=1e-10, what="peak supply flow")
    assert paper_hydraulics.F[0] == m["peak_supply_flow_m3_s"]
    # between the nodes the flow peaks a little higher: the nodes' peak is a lower bound (the
    # straight trot's on a 20000-instant grid: 46.83 L/min, 0.5 % above its 256 nodes')
    trot, _, _ = now[0]
    t = np.linspace(0.0, trot.period_s, 20_001)
    model = get_model("hand", params)
    flows = []
    for shift in (0.0, 0.5 * trot.period_s):
        traj = foot_trajectory(trot.gait(), t + shift)
        ldot = model.inverse_dynamics(traj.p, traj.v, traj.a, traj.f_ground).ldot
        flows.append(supply_flow(ldot, cyl).sum(axis=1))
    fine = 2.0 * (flows[0] + flows[1]).max()
    assert peaks[0] <= fine <= 1.01 * peaks[0]
    # the paper's leg: 46.6 L/min at the straight trot (measured), far above the lateral one
    assert_close(m["peak_supply_flow_m3_s"] / L_PER_MIN, 46.61, atol=0.01, what="L/min")
    assert m["peak_supply_flow_1_m3_s"] < 0.3 * m["peak_supply_flow_0_m3_s"]


def test_mean_hydraulic_power_is_the_supply_pressure_times_the_mean_flow(
    hydraulic_problem, paper_hydraulics, params
):
    """p_s x the robot's mean supply flow, by supply_energy at the nodes and, independently of the
    quadrature, by the mean of supply_flow over a fine uniform grid of the period."""
    cyl = params.hydraulics.cylinder
    model = get_model("hand", params)
    m = paper_hydraulics.metrics
    powers = []
    for i, (trot, w, ldot) in enumerate(_trot_rates(hydraulic_problem, params)):
        power = 4.0 * supply_energy(ldot, w, cyl).sum() / trot.period_s
        assert_close(m[f"mean_hydraulic_power_{i}_w"], power, rtol=1e-12, what=f"trot {i} power")
        t = (np.arange(20_000) + 0.5) * trot.period_s / 20_000
        traj = foot_trajectory(trot.gait(), t)
        rates = model.inverse_dynamics(traj.p, traj.v, traj.a, traj.f_ground).ldot
        dense = cyl.supply_pa * 4.0 * supply_flow(rates, cyl).sum(axis=1).mean()
        assert_close(power, dense, rtol=1e-5, what=f"trot {i} power on a fine grid")
        powers.append(power)
    assert_close(m["mean_hydraulic_power_w"], np.mean(powers), rtol=1e-15, what="mean power")
    assert paper_hydraulics.F[1] == m["mean_hydraulic_power_w"]
    assert_close(m["mean_hydraulic_power_w"], 5391.0, atol=1.0, what="the paper's leg [W]")


def test_objectives_follow_the_files_order_and_default_to_the_two_of_the_paper(
    paper, hydraulic_problem, paper_hydraulics
):
    assert load_problem().objectives == OBJECTIVE_NAMES == ("peak_force_n", "eta")
    raw = default_problem_dict()
    del raw["objectives"]  # a file written before the list existed
    assert problem_from_dict(raw, "design_problem.yaml") == load_problem()
    assert hydraulic_problem.objectives == (*HYDRAULIC, "peak_force_n", "eta")
    assert list(paper_hydraulics.F[2:]) == list(paper.F)  # the same leg's force and eta
    # the default problem measures no flow: its outputs keep their columns
    assert not any("supply" in k or "power" in k for k in paper.metrics)
    assert list(OBJECTIVES) == ["peak_force_n", "eta", *HYDRAULIC]


# ----------------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    ("raw", "message"),
    [
        (
            _raw(bore=[0.028, 0.040], rod=[0.014, 0.030]),
            f"variables: {ROD} upper bound 0.03 m must be < {BORE} lower bound 0.028 m",
        ),
        (
            _raw(rod=[0.014, 0.033]),  # the starting leg's bore is 32 mm
            "the hydraulics.cylinder bounds leave the physical cylinder at rod_m = 0.033: "
            "parameters: hydraulics.cylinder: rod_m = 0.033 breaks the limit 0 < rod_m < bore_m = "
            "0.032 m",
        ),
        (
            _raw(supply=[15e6, 26e6]),  # above the relief valves' 25 MPa
            "supply_pa = 26000000.0: parameters: hydraulics.cylinder: relief_pa = 25000000.0 "
            "breaks the limit relief_pa > supply_pa = 26000000.0 Pa",
        ),
        (_raw(["peak_force_n", "flow"]), "objectives[1] = 'flow': unknown objective; choose from"),
        (_raw(["eta", "eta"]), "objectives[1] = 'eta': listed twice"),
        (_raw(["eta"]), "objectives: expected a list of 2 to 4 objective names"),
        (
            {**_raw(), "cylinder": {"bore_m": 0.032}},
            "cylinder: a problem file no longer holds the cylinder: each design's is its "
            "parameter file's hydraulics.cylinder section (--params)",
        ),
    ],
    ids=[
        "rod-over-bore",
        "rod-over-base-bore",
        "supply-over-relief",
        "unknown",
        "twice",
        "one",
        "cylinder-block",
    ],  # fmt: skip
)
def test_bad_hydraulic_problems_are_refused_with_one_line(raw, message):
    with pytest.raises(DesignError) as caught:
        problem_from_dict(raw)
    assert message in one_line(caught.value)


@pytest.mark.parametrize(
    ("raw", "words"),
    [
        (_raw(["peak_force_n", "peak_flow"]), "unknown objective"),
        (_raw(bore=[0.020, 0.030], rod=[0.025, 0.035]), f"{ROD} upper bound 0.035 m must be <"),
        ({**_raw(), "cylinder": {"bore_m": 0.032}}, "hydraulics.cylinder section"),
    ],
    ids=["unknown-objective", "bore-below-rod", "cylinder-block"],
)
def test_cli_refuses_a_bad_hydraulic_problem_with_exit_2_and_one_line(tmp_path, capsys, raw, words):
    path = tmp_path / "problem.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    argv = ["--problem", str(path), "--out", str(tmp_path / "out"), "--quiet"]
    assert cli_main(["design", *argv, "--no-virtual-prototype"]) == 2
    err = capsys.readouterr().err
    lines = err.splitlines()
    assert "Traceback" not in err and len(lines) == 1, err
    assert lines[0].startswith("leg-pin design: error: ") and words in lines[0], lines[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["problem.yaml"]  # nothing written


# ------------------------------------------------------------------------------------- a run
def test_a_run_sizing_the_cylinder_writes_each_designs_hydraulics(written, tmp_path, capsys):
    """From a feasible leg (the small run's first Pareto design, ``--params``), vary the cylinder
    alone for the two hydraulic objectives: every Pareto design's parameter file holds its own
    bore, rod and supply (those of pareto.csv, exactly), and the outputs name the objectives."""
    out, summary = written
    start = summary["pareto"][0]["params_file"]
    raw = _raw(HYDRAULIC, bore=[0.030, 0.040], rod=[0.012, 0.020], supply=[16e6, 24e6])
    for name in list(raw["variables"]):
        if not name.startswith("hydraulics."):
            del raw["variables"][name]
    path = tmp_path / "cylinder.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    folder = tmp_path / "out"
    argv = ["--problem", str(path), "--params", start, "--out", str(folder), "--quiet"]
    assert cli_main(["design", *argv, "--budget", "24", "--workers", "1", "--json",
                     "--no-virtual-prototype"]) == 0  # fmt: skip
    result = json.loads(capsys.readouterr().out)
    assert result["objectives"] == HYDRAULIC and result["pareto"]
    with (folder / PARETO_CSV).open(newline="") as handle:
        _, header, *rows = list(csv.reader(handle))  # after the units line
    assert header[1:6] == [BORE, ROD, SUPPLY, *HYDRAULIC]
    base = load_parameters(start).hydraulics.cylinder
    varied = 0
    for row in rows:
        values = dict(zip(header, row, strict=True))
        leg = load_parameters(folder / values["params_file"])
        cyl = leg.hydraulics.cylinder
        assert (cyl.bore_m, cyl.rod_m, cyl.supply_pa) == tuple(
            float(values[n]) for n in (BORE, ROD, SUPPLY)
        )
        assert leg.geometry == load_parameters(start).geometry
        header_line = (folder / values["params_file"]).read_text().splitlines()[1]
        assert (
            header_line.startswith("# peak supply flow ") and "L/min, mean hydraulic" in header_line
        )
        varied += (cyl.bore_m, cyl.rod_m, cyl.supply_pa) != (
            base.bore_m,
            base.rod_m,
            base.supply_pa,
        )
    assert varied >= 1
    report = (folder / REPORT_NAME).read_text()
    assert "Objectives (minimised): the robot's peak quasi-static supply flow" in report
    assert "and the mean hydraulic power p_s Q of the robot" in report
    assert (
        "with each design's own cylinder (its parameters' hydraulics.cylinder; bore_m, " in report
    )
    assert "| peak supply flow [L/min] | mean hydraulic power [kW] |" in report
    assert "| least peak supply flow (" in report or "| least mean hydraulic power (" in report


def test_pareto_columns_name_the_chosen_objectives(hydraulic_problem):
    run = optimise(hydraulic_problem, 4, seed=0, progress=False)
    columns = pareto_columns(run)
    k = 1 + len(hydraulic_problem.names)
    assert columns[k : k + 4] == [*HYDRAULIC, "peak_force_n", "eta"]
    assert len(columns) == len(set(columns))


def test_write_outputs_of_a_hydraulic_run_without_pareto_designs(hydraulic_problem, tmp_path):
    """Four evaluations find no feasible design: the outputs still name the objectives."""
    run = optimise(hydraulic_problem, 4, seed=0, progress=False)
    summary = write_outputs(run, tmp_path / "out", crosscheck_models=())
    assert summary["objectives"] == [*HYDRAULIC, "peak_force_n", "eta"]
    assert list(summary["baseline"])[:4] == [*HYDRAULIC, "peak_force_n", "eta"]
    assert (tmp_path / "out" / "front.png").stat().st_size > 0
