"""Parts of a design problem: a design variable, an objective, the gait set and trots, the limits.

Immutable and picklable (they travel to every worker); :mod:`leg_pin.design.problem`
reads them from the problem file and holds them in a :class:`~leg_pin.design.problem.DesignProblem`.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..hydraulics.spec import L_PER_MIN
from ..model.params import LegParameters
from ..model.schema import DESIGN_VARIABLES


@dataclass(frozen=True)
class Variable:
    """One design variable.

    Attributes:
        name: Its key in the problem file, e.g. ``"geometry.l3_m"``, ``"nominal_height_m"`` or
            ``"hydraulics.cylinder.bore_m"``.
        lower: Lower bound, in the file's unit (m, deg for ``_deg`` keys, Pa for ``_pa`` keys).
        upper: Upper bound, same unit, > lower.
    """

    name: str
    lower: float
    upper: float

    @property
    def key(self) -> str:
        """The parameter-file key (``"l3_m"``, ``"nominal_height_m"``, ``"bore_m"``)."""
        return DESIGN_VARIABLES[self.name].field.key

    @property
    def unit(self) -> str:
        """The file's unit of the bounds and of a design vector's entry (``"m"``, ``"deg"``...)."""
        return DESIGN_VARIABLES[self.name].field.unit

    @property
    def replace_key(self) -> str:
        """The :meth:`LegParameters.replace` keyword of this variable."""
        return DESIGN_VARIABLES[self.name].replace_key

    @property
    def degrees(self) -> bool:
        """True if the file's unit is degrees (the parameters hold radians)."""
        return DESIGN_VARIABLES[self.name].field.degrees

    def value_of(self, params: LegParameters) -> float:
        """This variable's value in ``params``, in the file's unit."""
        return DESIGN_VARIABLES[self.name].value_of(params)

    def held(self, value: float) -> float:
        """A value in the file's unit as :class:`LegParameters` holds it (SI, radians)."""
        return DESIGN_VARIABLES[self.name].field.from_file(value)

    @property
    def hydraulic(self) -> bool:
        """True for a variable of the parameter file's ``hydraulics`` section (the cylinder)."""
        return self.name.startswith("hydraulics.")


@dataclass(frozen=True)
class Objective:
    """One objective a problem file may choose (minimised), and how the outputs show it.

    Attributes:
        name: Its name in the problem file's ``objectives:`` list, the Pareto CSV column and the
            JSON key; its unit is its suffix (SI).
        label: Short name (``"least <label>"`` labels a chosen design).
        description: What it is, as the report's setup sentence says it (the trots are named after).
        trots: Whether it is taken over the energy trots (the report then lists them).
        penalty: Its value when it cannot be evaluated (finite, beyond any physical value).
        header: Format of the value (SI) in a design's parameter-file header.
        cli: Format of the value (SI, fixed width) in the command's table.
        axis: Axis label of the front figure.
        axis_divisor: The figure plots value / axis_divisor.
    """

    name: str
    label: str
    description: str
    trots: bool
    penalty: float
    header: str
    cli: str
    axis: str
    axis_divisor: float = 1.0

    def header_text(self, value: float) -> str:
        """The value as a design's parameter-file header gives it."""
        return self.header.format(value, value / L_PER_MIN, value / 1e3)

    def cli_text(self, value: float) -> str:
        """The value as the command's table gives it (fixed width)."""
        return self.cli.format(value, value / L_PER_MIN, value / 1e3)


#: Every objective a problem file may choose, in the order they are offered.
OBJECTIVES: dict[str, Objective] = {
    o.name: o
    for o in (
        Objective(
            "peak_force_n",
            "peak force",
            "the peak |cylinder force| over the Fig. 5 gait set",
            False,
            1.0e6,
            "peak force {0:.1f} N",
            "{0:10,.0f} N",
            "peak cylinder force over the Fig. 5 gait set [kN]",
            1e3,
        ),
        Objective(
            "eta",
            "eta",
            "the mean energy index eta (|tau ldot|) of the nominal trots",
            True,
            1.0e3,
            "eta {0:.5f}",
            "eta {0:.4f}",
            "eta, mean of the nominal trots [-]",
        ),
        Objective(
            "peak_supply_flow_m3_s",
            "peak supply flow",
            "the robot's peak quasi-static supply flow (four legs, the diagonal pairs half a "
            "period apart; m^3/s, shown in L/min) over the nominal trots",
            True,
            1.0,
            "peak supply flow {1:.3f} L/min",
            "flow {1:7.2f} L/min",
            "robot's peak supply flow over the nominal trots [L/min]",
            L_PER_MIN,
        ),
        Objective(
            "mean_hydraulic_power_w",
            "mean hydraulic power",
            "the mean hydraulic power p_s Q of the robot (four legs, quasi-static flow at the "
            "constant supply pressure) over the nominal trots",
            True,
            1.0e9,
            "mean hydraulic power {0:.1f} W",
            "power {2:7.3f} kW",
            "robot's mean hydraulic power over the nominal trots [kW]",
            1e3,
        ),
    )
}


@dataclass(frozen=True)
class PeakForceGaits:
    """The Fig. 5 gait set of the peak-force objective.

    Attributes:
        swing_s: Swing duration T0 [s].
        stance_s: Stance duration Ts [s].
        load_n: Stance load [N].
        samples: Instants per cycle, both ends included (touchdown on the grid).
        straight_lift_m: Lift of the straight steps [m].
        straight_steps_m: Straight step lengths [m].
        lateral_lift_m: Lift of the lateral steps [m].
        lateral_steps_m: Lateral step lengths [m].
    """

    swing_s: float
    stance_s: float
    load_n: float
    samples: int
    straight_lift_m: float
    straight_steps_m: tuple[float, ...]
    lateral_lift_m: float
    lateral_steps_m: tuple[float, ...]

    def cases(self) -> list[tuple[str, float, float]]:
        """(direction, step [m], lift [m]) of every gait, straight first."""
        return [("straight", s, self.straight_lift_m) for s in self.straight_steps_m] + [
            ("lateral", s, self.lateral_lift_m) for s in self.lateral_steps_m
        ]


@dataclass(frozen=True)
class EnergyTrots:
    """The trots of the energy objective (their mean eta).

    Attributes:
        period_s: Trot period [s].
        load_n: Stance load per leg [N].
        samples: Quadrature nodes per period (a positive multiple of 8).
        cases: (direction, step [m], lift [m]) of each trot.
    """

    period_s: float
    load_n: float
    samples: int
    cases: tuple[tuple[str, float, float], ...]


@dataclass(frozen=True)
class Constraints:
    """Limits every feasible design meets.

    Attributes:
        stroke_margin_m: Smallest distance of every gait sample's cylinder length from a stroke end
            [m].
        min_transmission_angle_deg: Smallest angle between crank arm and cylinder over each whole
            stroke [deg].
        workspace_x_extent_m: Smallest workspace extent along X [m].
        workspace_z_extent_m: Smallest workspace extent along Z (height) [m].
        workspace_grid: Stroke-cube samples per cylinder used for the extent.
        min_hydraulic_margin: Smallest force margin 1 - |tau| / supply force [-].
    """

    stroke_margin_m: float
    min_transmission_angle_deg: float
    workspace_x_extent_m: float
    workspace_z_extent_m: float
    workspace_grid: int
    min_hydraulic_margin: float
