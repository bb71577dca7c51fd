"""The leg's design problem: variables with bounds, the objectives and their gaits, the constraints.

The packaged file ``leg_pin/data/design_problem.yaml`` holds the default problem, each entry
with its meaning; :func:`load_problem` reads it (or another file of the same form) with the
strict YAML loader (:mod:`leg_pin._util.yaml`: no aliases, no duplicate keys) and validates every
value. A design is a vector ``x`` of the variables in the file's order (SI units, angles in
degrees as in the file); :meth:`DesignProblem.parameters` turns it into the
:class:`~leg_pin.model.params.LegParameters` of that leg. The parameters a variable may name,
with their units, are the parameter file's schema's design fields
(:data:`leg_pin.model.schema.DESIGN_VARIABLES`: the geometry but ``l_m``, ``nominal_height_m``, and
the cylinder's ``hydraulics.cylinder.bore_m``, ``rod_m`` and ``supply_pa``). The cylinder of every
design is its own parameters' ``hydraulics.cylinder`` (the starting leg's, with the variables
changed): the problem file holds none. The objectives are chosen by name from :data:`OBJECTIVES`
(``objectives:``; default :data:`OBJECTIVE_NAMES`).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from .._util.text import short_repr, shorten
from .._util.yaml import load_strict_yaml, parse_strict_yaml
from ..errors import DesignError, ParameterError
from ..hydraulics.spec import CylinderSpec
from ..model.params import LegParameters, default_parameters, resolve_parameters
from ..model.schema import DESIGN_VARIABLES
from ..model.workspace import MAX_GRID
from ..motion.bounds import MAX_DURATION_S, MAX_LENGTH_M, MAX_LOAD_N, MIN_DURATION_S
from ..motion.gait import MAX_INSTANTS
from ..motion.quadrature import MAX_NODES
from ._problem_parts import (
    OBJECTIVES,
    Constraints,
    EnergyTrots,
    Objective,
    PeakForceGaits,
    Variable,
)

DEFAULT_PROBLEM_FILE = "design_problem.yaml"
_TOP_KEYS = {"variables", "peak_force_gaits", "energy_trots", "constraints", "optimiser"}
#: Keys a problem file may leave out (``cylinder``: only to be refused with its own message).
_OPTIONAL_KEYS = frozenset({"objectives", "cylinder"})
_DIRECTIONS = ("straight", "lateral")
#: Most gaits per direction of the peak-force set, and most trots of the energy objective.
MAX_GAITS = 32
MAX_TROTS = 16
#: Largest population of the optimiser (a generation is one batch of this many designs).
MAX_POP_SIZE = 1000
#: Most gait instants and quadrature nodes one design is evaluated at, over every gait and trot
#: (the packaged problem: 8 x 101 + 2 x 256 = 1320); with the counts above, this bounds the
#: memory and time of each evaluation (about 1 s per design at this limit, a few hundred MB).
MAX_SAMPLES_PER_DESIGN = 200_000


#: Constraint names, in the order of the constraint vector G (G <= 0 is feasible).
CONSTRAINT_NAMES = (
    "gait_stroke_margin",
    "gait_joint_limits",
    "dead_point_transmission_angle",
    "workspace_x_extent",
    "workspace_z_extent",
    "hydraulic_margin",
)
#: The default objectives (a problem file without ``objectives:``), in the order of the objective
#: vector F (minimised); a file chooses 2 to 4 distinct ones of :data:`OBJECTIVES`.
OBJECTIVE_NAMES = ("peak_force_n", "eta")


@dataclass(frozen=True)
class DesignProblem:
    """The whole design problem (immutable and picklable: it travels to every worker).

    Attributes:
        variables: The design variables, in the order of a design vector.
        peak_gaits: Gait set of the peak-force objective.
        trots: Trots of the energy objective.
        constraints: Constraint limits.
        pop_size: NSGA-II population size.
        base: Parameters every design starts from (the paper's leg by default), its cylinder
            included (``base.hydraulics.cylinder``).
        source: Where the problem came from (for messages).
        objectives: Names of the objectives, in the order of the objective vector F.
    """

    variables: tuple[Variable, ...]
    peak_gaits: PeakForceGaits
    trots: EnergyTrots
    constraints: Constraints
    pop_size: int
    base: LegParameters
    source: str = DEFAULT_PROBLEM_FILE
    objectives: tuple[str, ...] = OBJECTIVE_NAMES

    @property
    def cylinder(self) -> CylinderSpec:
        """The starting leg's cylinder and supply (each design's own is its parameters')."""
        return self.base.hydraulics.cylinder

    @property
    def hydraulic_names(self) -> tuple[str, ...]:
        """Names of the variables that size the cylinder (``hydraulics.cylinder.*``)."""
        return tuple(v.name for v in self.variables if v.hydraulic)

    @property
    def objective_specs(self) -> tuple[Objective, ...]:
        """The chosen objectives' descriptions, in F's order."""
        return tuple(OBJECTIVES[name] for name in self.objectives)

    @property
    def starts_from_paper(self) -> bool:
        """Whether the designs start from the paper's leg (``base`` is the packaged one)."""
        return self.base == default_parameters()

    @property
    def starting_design(self) -> str:
        """What the designs start from, as the reports name it.

        "the paper's design" when they start from the paper's leg, else "the starting design (your
        --params leg)".
        """
        return (
            "the paper's design"
            if self.starts_from_paper
            else "the starting design (your --params leg)"
        )

    @property
    def names(self) -> tuple[str, ...]:
        """Variable names, in design-vector order."""
        return tuple(v.name for v in self.variables)

    @property
    def lower(self) -> np.ndarray:
        """Lower bounds, (n_var,)."""
        return np.array([v.lower for v in self.variables])

    @property
    def upper(self) -> np.ndarray:
        """Upper bounds, (n_var,)."""
        return np.array([v.upper for v in self.variables])

    def baseline_x(self) -> np.ndarray:
        """The base parameters (the paper's design) as a design vector."""
        return np.array([v.value_of(self.base) for v in self.variables])

    def parameters(self, x: Sequence[float] | np.ndarray) -> LegParameters:
        """The leg of design ``x``.

        Args:
            x: Design vector (n_var,), in the file's units (m, deg, Pa).

        Raises:
            DesignError: Wrong length or a non-finite entry.
            ParameterError: The resulting leg is not physical (see
                :func:`leg_pin.model.params.validate`).
        """
        x = np.asarray(x, dtype=float)
        if x.shape != (len(self.variables),):
            raise DesignError(
                f"design vector must have shape ({len(self.variables)},), got {x.shape}"
            )
        if not np.isfinite(x).all():
            i = int(np.flatnonzero(~np.isfinite(x))[0])
            raise DesignError(
                f"design variable {self.variables[i].name} = {x[i]!r}: must be finite"
            )
        changes = {v.replace_key: v.held(value) for v, value in zip(self.variables, x, strict=True)}
        return self.base.replace(**changes)


# --------------------------------------------------------------------------------------------
# Loading and validation


def _mapping(where: str, raw: Any, keys: set[str], optional: frozenset[str] = frozenset()) -> dict:
    if not isinstance(raw, dict):
        raise DesignError(f"{where}: expected a mapping, got {type(raw).__name__}")
    missing = sorted(keys - set(raw))
    unknown = sorted(set(raw) - keys - optional)
    if missing:
        raise DesignError(f"{where}: missing key(s) {shorten(', '.join(map(str, missing)))}")
    if unknown:
        raise DesignError(f"{where}: unknown key(s) {shorten(', '.join(map(str, unknown)))}")
    return raw


def _number(where: str, value: Any, limit: str = "", ok=lambda v: True) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise DesignError(f"{where} = {short_repr(value)}: expected a number")
    try:
        value = float(value)
    except OverflowError:  # an integer beyond any float
        raise DesignError(f"{where} = {short_repr(value)}: must be finite") from None
    if not math.isfinite(value):
        raise DesignError(f"{where} = {short_repr(value)}: must be finite")
    if not ok(value):
        raise DesignError(f"{where} = {short_repr(value)} breaks the limit {limit}")
    return value


def _integer(where: str, value: Any, limit: str, ok) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not ok(value):
        raise DesignError(f"{where} = {short_repr(value)}: must be an integer {limit}")
    return value


_LENGTH = (f"0 <= m <= {MAX_LENGTH_M:g} m", lambda v: 0 <= v <= MAX_LENGTH_M)
_STEP = (f"0 < m <= {MAX_LENGTH_M:g} m", lambda v: 0 < v <= MAX_LENGTH_M)


def _steps(where: str, value: Any) -> tuple[float, ...]:
    if not isinstance(value, list) or not 1 <= len(value) <= MAX_GAITS:
        raise DesignError(
            f"{where}: expected a list of 1 to {MAX_GAITS} step lengths [m], "
            f"got {short_repr(value)}"
        )
    return tuple(_number(f"{where}[{i}]", v, *_STEP) for i, v in enumerate(value))


def _variables(where: str, raw: Any, base: LegParameters) -> tuple[Variable, ...]:
    if not isinstance(raw, dict) or not raw:
        raise DesignError(f"{where}: expected a non-empty mapping name -> [lower, upper]")
    out = []
    for name, bounds in raw.items():
        if name not in DESIGN_VARIABLES:
            allowed = ", ".join(DESIGN_VARIABLES)
            raise DesignError(
                f"{where}: unknown design variable {short_repr(name)}; allowed: {allowed}"
            )
        if not isinstance(bounds, list) or len(bounds) != 2:
            raise DesignError(f"{where}.{name} = {short_repr(bounds)}: expected [lower, upper]")
        lower = _number(f"{where}.{name}[0] (lower bound)", bounds[0])
        upper = _number(f"{where}.{name}[1] (upper bound)", bounds[1])
        if not lower < upper:
            raise DesignError(
                f"{where}.{name}: bounds cross: lower = {lower!r} must be < upper = {upper!r}"
            )
        variable = Variable(str(name), lower, upper)
        if not variable.hydraulic:  # the cylinder's variables are checked together, below
            try:
                for bound in (lower, upper):
                    base.replace(**{variable.replace_key: variable.held(bound)})
            except ParameterError as exc:
                raise DesignError(
                    f"{where}.{name}: bounds [{lower!r}, {upper!r}] leave the physical leg: {exc}"
                ) from exc
        out.append(variable)
    _check_cylinder_box(where, [v for v in out if v.hydraulic], base)
    return tuple(out)


def _check_cylinder_box(where: str, variables: list[Variable], base: LegParameters) -> None:
    """Refuse bounds of the cylinder's variables inside which some design is no cylinder.

    Every limit of :class:`~leg_pin.hydraulics.spec.CylinderSpec` that bore, rod and supply
    pressure enter (rod < bore, supply below the relief pressure, a pulling force) is monotonic in
    each of them, so the box is valid if its corners are (at most 2^3 = 8).

    Raises:
        DesignError: The rod's upper bound is not below the bore's lower bound (both named), or a
            corner of the box breaks a limit of the cylinder (the corner and the limit named).
    """
    by_key = {v.key: v for v in variables}
    bore, rod = by_key.get("bore_m"), by_key.get("rod_m")
    if bore is not None and rod is not None and not rod.upper < bore.lower:
        raise DesignError(
            f"{where}: {rod.name} upper bound {rod.upper!r} m must be < {bore.name} lower bound "
            f"{bore.lower!r} m (the designs with rod >= bore would be no cylinder)"
        )
    for corner in itertools.product(*((v.lower, v.upper) for v in variables)):
        try:
            base.replace(
                **{v.replace_key: v.held(x) for v, x in zip(variables, corner, strict=True)}
            )
        except ParameterError as exc:
            at = ", ".join(f"{v.key} = {x!r}" for v, x in zip(variables, corner, strict=True))
            raise DesignError(
                f"{where}: the hydraulics.cylinder bounds leave the physical cylinder at {at}: "
                f"{exc}"
            ) from exc


def _objectives(where: str, raw: Any) -> tuple[str, ...]:
    """``objectives:``: 2 to 4 distinct names of :data:`OBJECTIVES`, in F's order."""
    if not isinstance(raw, list) or not 2 <= len(raw) <= len(OBJECTIVES):
        raise DesignError(
            f"{where}: expected a list of 2 to {len(OBJECTIVES)} objective names, "
            f"got {short_repr(raw)}"
        )
    for i, name in enumerate(raw):
        if not isinstance(name, str) or name not in OBJECTIVES:
            raise DesignError(
                f"{where}[{i}] = {short_repr(name)}: unknown objective; "
                f"choose from {', '.join(OBJECTIVES)}"
            )
        if name in raw[:i]:
            raise DesignError(f"{where}[{i}] = {name!r}: listed twice")
    return tuple(raw)


_DURATION = (
    f"{MIN_DURATION_S:g} <= s <= {MAX_DURATION_S:g} s",
    lambda v: MIN_DURATION_S <= v <= MAX_DURATION_S,
)
_LOAD = (f"0 < N <= {MAX_LOAD_N:g} N", lambda v: 0 < v <= MAX_LOAD_N)


def _peak_gaits(where: str, raw: Any) -> PeakForceGaits:
    """``peak_force_gaits:`` (durations [s], load [N], lifts and steps [m])."""
    g = _mapping(where, raw, {"swing_s", "stance_s", "load_n", "samples", "straight", "lateral"})
    swing = _number(f"{where}.swing_s", g["swing_s"], *_DURATION)
    stance = _number(f"{where}.stance_s", g["stance_s"], *_DURATION)
    samples = _integer(
        f"{where}.samples",
        g["samples"],
        f"in [3, {MAX_INSTANTS}]",
        lambda n: 3 <= n <= MAX_INSTANTS,
    )
    k = (samples - 1) * swing / (swing + stance)
    if abs(k - round(k)) > 1e-9:
        raise DesignError(
            f"{where}.samples = {samples}: touchdown t = {swing:g} s is not on the grid "
            "(need (samples - 1) x "
            "swing_s / (swing_s + stance_s) to be an integer)"
        )
    sweeps = {}
    for direction in _DIRECTIONS:
        entry = _mapping(f"{where}.{direction}", g[direction], {"lift_m", "steps_m"})
        sweeps[direction] = (
            _number(f"{where}.{direction}.lift_m", entry["lift_m"], *_LENGTH),
            _steps(f"{where}.{direction}.steps_m", entry["steps_m"]),
        )
    return PeakForceGaits(
        swing_s=swing,
        stance_s=stance,
        load_n=_number(f"{where}.load_n", g["load_n"], *_LOAD),
        samples=samples,
        straight_lift_m=sweeps["straight"][0],
        straight_steps_m=sweeps["straight"][1],
        lateral_lift_m=sweeps["lateral"][0],
        lateral_steps_m=sweeps["lateral"][1],
    )


def _energy_trots(where: str, raw: Any) -> EnergyTrots:
    """``energy_trots:`` (period [s], load [N], quadrature nodes, trots' steps and lifts [m])."""
    t = _mapping(where, raw, {"period_s", "load_n", "samples", "cases"})
    if not isinstance(t["cases"], list) or not 1 <= len(t["cases"]) <= MAX_TROTS:
        raise DesignError(f"{where}.cases: expected a list of 1 to {MAX_TROTS} trots")
    cases = []
    for i, case in enumerate(t["cases"]):
        c = _mapping(f"{where}.cases[{i}]", case, {"direction", "step_m", "lift_m"})
        if c["direction"] not in _DIRECTIONS:
            raise DesignError(
                f"{where}.cases[{i}].direction = {short_repr(c['direction'])}: "
                f"must be one of {_DIRECTIONS}"
            )
        step = _number(f"{where}.cases[{i}].step_m", c["step_m"], *_STEP)
        cases.append(
            (c["direction"], step, _number(f"{where}.cases[{i}].lift_m", c["lift_m"], *_LENGTH))
        )
    period = (
        f"{2 * MIN_DURATION_S:g} <= s <= {2 * MAX_DURATION_S:g} s",
        lambda v: 2 * MIN_DURATION_S <= v <= 2 * MAX_DURATION_S,
    )
    nodes = (
        f"in [8, {MAX_NODES}] and a multiple of 8",
        lambda n: 8 <= n <= MAX_NODES and n % 8 == 0,
    )
    return EnergyTrots(
        period_s=_number(f"{where}.period_s", t["period_s"], *period),
        load_n=_number(f"{where}.load_n", t["load_n"], *_LOAD),
        samples=_integer(f"{where}.samples", t["samples"], *nodes),
        cases=tuple(cases),
    )


def _constraints(where: str, raw: Any) -> Constraints:
    """``constraints:`` (margins [m], angle [deg], extents [m], grid, hydraulic margin [-])."""
    c = _mapping(where, raw, set(Constraints.__dataclass_fields__))
    at_least_0 = (">= 0 m", lambda v: v >= 0)
    return Constraints(
        stroke_margin_m=_number(f"{where}.stroke_margin_m", c["stroke_margin_m"], *at_least_0),
        min_transmission_angle_deg=_number(
            f"{where}.min_transmission_angle_deg",
            c["min_transmission_angle_deg"],
            "0 < angle < 90 deg",
            lambda v: 0 < v < 90,
        ),
        workspace_x_extent_m=_number(
            f"{where}.workspace_x_extent_m", c["workspace_x_extent_m"], *at_least_0
        ),
        workspace_z_extent_m=_number(
            f"{where}.workspace_z_extent_m", c["workspace_z_extent_m"], *at_least_0
        ),
        workspace_grid=_integer(
            f"{where}.workspace_grid",
            c["workspace_grid"],
            f"in [2, {MAX_GRID}]",
            lambda n: 2 <= n <= MAX_GRID,
        ),
        min_hydraulic_margin=_number(
            f"{where}.min_hydraulic_margin", c["min_hydraulic_margin"], "< 1", lambda v: v < 1
        ),
    )


def problem_from_dict(
    raw: Any, source: str = "design problem", base: LegParameters | None = None
) -> DesignProblem:
    """Build and validate a :class:`DesignProblem` from the problem file's structure.

    Args:
        raw: Mapping as read from the YAML file.
        source: Name used in error messages (e.g. the file path).
        base: Parameters every design starts from (default: the packaged ones).

    Returns:
        The validated problem.

    Raises:
        DesignError: Missing or unknown key, a non-numeric or out-of-range value, crossing bounds,
            cylinder bounds with some design no cylinder (rod >= bore), an unknown objective, or a
            ``cylinder:`` block (the cylinder is the parameter file's).
    """
    base = resolve_parameters(base)
    _mapping(source, raw, _TOP_KEYS, _OPTIONAL_KEYS)
    if "cylinder" in raw:
        raise DesignError(
            f"{source}: cylinder: a problem file no longer holds the cylinder: each design's is "
            "its parameter file's hydraulics.cylinder section (--params); delete this block, or "
            "vary hydraulics.cylinder.bore_m, rod_m or supply_pa as design variables"
        )
    objectives = (
        _objectives(f"{source}: objectives", raw["objectives"])
        if "objectives" in raw
        else OBJECTIVE_NAMES
    )
    variables = _variables(f"{source}: variables", raw["variables"], base)
    peak = _peak_gaits(f"{source}: peak_force_gaits", raw["peak_force_gaits"])
    trots = _energy_trots(f"{source}: energy_trots", raw["energy_trots"])
    constraints = _constraints(f"{source}: constraints", raw["constraints"])
    opt = _mapping(f"{source}: optimiser", raw["optimiser"], {"pop_size"})
    pop_size = _integer(
        f"{source}: optimiser.pop_size",
        opt["pop_size"],
        f"in [4, {MAX_POP_SIZE}]",
        lambda n: 4 <= n <= MAX_POP_SIZE,
    )
    gaits = len(peak.straight_steps_m) + len(peak.lateral_steps_m)
    per_design = gaits * peak.samples + len(trots.cases) * trots.samples
    if per_design > MAX_SAMPLES_PER_DESIGN:
        raise DesignError(
            f"{source}: {gaits} gaits x {peak.samples} samples + "
            f"{len(trots.cases)} trots x {trots.samples} samples "
            f"= {per_design} samples per design breaks the limit {MAX_SAMPLES_PER_DESIGN}"
        )
    return DesignProblem(variables, peak, trots, constraints, pop_size, base, source, objectives)


def load_problem(
    path: str | Path | None = None, base: LegParameters | None = None
) -> DesignProblem:
    """Load and validate a design problem.

    Args:
        path: YAML file; ``None`` loads the packaged ``design_problem.yaml``.
        base: Parameters every design starts from (default: the packaged ones).

    Raises:
        DesignError: Invalid content (naming the key, the value and the limit).
        ParameterFileError: The file is missing, unreadable or not valid YAML.
    """
    from ..errors import ParameterFileError

    if path is None:
        text = (
            resources.files("leg_pin").joinpath("data").joinpath(DEFAULT_PROBLEM_FILE).read_text()
        )
        return problem_from_dict(
            parse_strict_yaml(text, DEFAULT_PROBLEM_FILE, ParameterFileError),
            DEFAULT_PROBLEM_FILE,
            base,
        )
    raw = load_strict_yaml(path, "design problem file", ParameterFileError)
    return problem_from_dict(raw, str(path), base)


def default_problem_dict() -> dict:
    """The packaged problem file as a mapping (to vary in code, then :func:`problem_from_dict`)."""
    from ..errors import ParameterFileError

    text = resources.files("leg_pin").joinpath("data").joinpath(DEFAULT_PROBLEM_FILE).read_text()
    return parse_strict_yaml(text, DEFAULT_PROBLEM_FILE, ParameterFileError)
