"""leg_pin's actuator model against EXUDYN's ``ObjectConnectorHydraulicActuatorSimple``.

One cylinder, its base on the ground, pushes a free 100 kg mass along its axis after a valve step
(spool 0 -> +-0.2 at t = 0, held for 0.2 s): :func:`leg_pin.hydraulics.rig.push_mass` against the
same mass point driven by EXUDYN's connector (issue 28, item 2).

EXUDYN's model (its item documentation; ``CObjectConnectorHydraulicsActuatorSimple.cpp``), stroke
s = L - L_o, chamber 0 the cap and 1 the annulus, ``useChamberVolumeChange=True``:

* V_0 = V_h0 + A_0 s, V_1 = V_h1 + A_1 (L_s - s);
* 1 / K_k = 1 / K_oil + (V_k - V_hk) / (V_k K_cyl) + V_hk / (V_k K_hose) (a term dropped when its
  modulus is 0);
* dp_0/dt = K_0 / V_0 (-A_0 ds/dt + A_v0 Q_n sqrts(p_s - p_0)) for A_v0 >= 0, with
  sqrts(p_0 - p_t) for A_v0 < 0; dp_1/dt = K_1 / V_1 (A_1 ds/dt + A_v1 Q_n sqrts(...)) alike;
  sqrts(x) = sign(x) sqrt(|x|), no laminar region, the openings A_v inputs (no spool dynamics);
* force on the rod's marker p_0 A_0 - p_1 A_1 - d_HA ds/dt along the actuator (no Coulomb term,
  no cavitation or relief limits).

The mapping that makes leg_pin's model the same ODE: L_o = stroke_min, L_s = stroke_max -
stroke_min, A_0 = A_cap, A_1 = A_ann, V_hk = dead volume + line volume, K_oil = beta_oil,
K_cyl = 0 (a rigid cylinder, as in leg_pin), K_hose = beta_line V_hk / V_line (so that the hose
term is leg_pin's (V_line / V) / beta_line), Q_n = K_v = rated_flow / sqrt(rated_drop / 2) (one
land's gain: EXUDYN's Q_n multiplies the root of one land's drop), A_v0 = u, A_v1 = -u,
d_HA = viscous friction; and in leg_pin no Coulomb friction, no leakage, a laminar drop of 1 Pa
(the land drops stay above 1 MPa, where the root is exact) and the spool at the command from
t = 0 (``spool_lag=False``).

Metric: for each of position, p_cap and p_ann, the largest deviation over the whole transient at
the common sample times t_k = k dt (every 10 us), divided by the range (max - min) of EXUDYN's
trace, is below 1 %. EXUDYN integrates with its explicit RK44 at the same step (converged: 1 us
changes its traces by < 1e-9 of their ranges); what is left is leg_pin's first-order scheme,
about 0.1 % of the pressure ranges.
"""

from __future__ import annotations

import numpy as np
import pytest

from leg_pin.hydraulics import CylinderSpec, ValveSpec
from leg_pin.hydraulics.rig import PushTrace, push_mass

exu = pytest.importorskip("exudyn")
ii = pytest.importorskip("exudyn.itemInterface")

STROKE = (0.255, 0.340)  # m
MASS = 100.0  # kg
DURATION, DT = 0.2, 1.0e-5  # s
#: The cylinder and valve of the comparison: the project's, with what EXUDYN lacks switched off.
CYLINDER = CylinderSpec(coulomb_friction_n=0.0, piston_leakage_m3_s_pa=0.0)
VALVE = ValveSpec(leakage_m3_s_pa=0.0, laminar_drop_pa=1.0)


def _exudyn_parameters(cylinder: CylinderSpec, valve: ValveSpec, command: float) -> dict:
    """The connector's parameters that give leg_pin's equations (the module docstring)."""
    hose = cylinder.dead_volume_cap_m3 + cylinder.line_volume_m3
    # one K_hose for both chambers: the line term matches when the dead volumes are equal
    assert cylinder.dead_volume_annulus_m3 == cylinder.dead_volume_cap_m3
    lo, hi = STROKE
    return dict(
        offsetLength=lo,
        strokeLength=hi - lo,
        chamberCrossSection0=cylinder.cap_area_m2,
        chamberCrossSection1=cylinder.annulus_area_m2,
        hoseVolume0=hose,
        hoseVolume1=hose,
        valveOpening0=command,
        valveOpening1=-command,
        actuatorDamping=cylinder.viscous_friction_n_s_m,
        oilBulkModulus=cylinder.oil_bulk_modulus_pa,
        cylinderBulkModulus=0.0,
        hoseBulkModulus=(
            cylinder.line_bulk_modulus_pa * hose / cylinder.line_volume_m3
            if cylinder.line_volume_m3 > 0.0
            else 0.0
        ),
        nominalFlow=valve.flow_gain,
        systemPressure=cylinder.supply_pa,
        tankPressure=cylinder.return_pa,
        useChamberVolumeChange=True,
    )


def _exudyn_push(command: float, start_m: float, pressures_pa: tuple[float, float]) -> np.ndarray:
    """EXUDYN's transient: rows (t, position, p_cap, p_ann) at t_k = k DT, shape (4, n + 1)."""
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.AddObject(ii.ObjectGround())
    base = mbs.AddMarker(ii.MarkerBodyPosition(bodyNumber=ground, localPosition=[0.0, 0.0, 0.0]))
    node = mbs.AddNode(ii.NodePoint(referenceCoordinates=[start_m, 0.0, 0.0]))
    body = mbs.AddObject(ii.ObjectMassPoint(mass=MASS, nodeNumber=node))
    rod = mbs.AddMarker(ii.MarkerBodyPosition(bodyNumber=body, localPosition=[0.0, 0.0, 0.0]))
    oil = mbs.AddNode(
        ii.NodeGenericODE1(
            referenceCoordinates=[0.0, 0.0],
            initialCoordinates=list(pressures_pa),
            numberOfODE1Coordinates=2,
        )
    )
    mbs.AddObject(
        ii.ObjectConnectorHydraulicActuatorSimple(
            markerNumbers=[base, rod],
            nodeNumbers=[oil],
            **_exudyn_parameters(CYLINDER, VALVE, command),
        )
    )
    coordinates = exu.OutputVariableType.Coordinates
    position = exu.OutputVariableType.Position
    s_p = mbs.AddSensor(
        ii.SensorNode(nodeNumber=oil, storeInternal=True, outputVariableType=coordinates)
    )
    s_x = mbs.AddSensor(
        ii.SensorNode(nodeNumber=node, storeInternal=True, outputVariableType=position)
    )
    mbs.Assemble()
    settings = exu.SimulationSettings()
    settings.timeIntegration.numberOfSteps = round(DURATION / DT)
    settings.timeIntegration.endTime = DURATION
    settings.timeIntegration.verboseMode = 0
    settings.solution.file.write = False
    settings.solution.sensors.writePeriod = DT
    mbs.SolveDynamic(settings, solverType=exu.DynamicSolverType.RK44)
    p, x = mbs.GetSensorStoredData(s_p), mbs.GetSensorStoredData(s_x)
    return np.stack((x[:, 0], x[:, 1], p[:, 1], p[:, 2]))


def _deviations(ours: PushTrace, theirs: np.ndarray) -> dict[str, float]:
    """Largest deviation of each trace over the transient per the range of EXUDYN's."""
    out = {}
    for name, row in (("position", 1), ("p_cap", 2), ("p_ann", 3)):
        mine = getattr(ours, "position_m" if name == "position" else f"{name}_pa")
        out[name] = float(np.abs(mine - theirs[row]).max() / np.ptp(theirs[row]))
    return out


@pytest.mark.parametrize(
    ("command", "start_m"),
    [(0.2, 0.265), (-0.2, 0.330)],
    ids=["extend", "retract"],
)
def test_a_valve_step_pushing_a_mass_agrees_with_exudyn(command, start_m):
    ours = push_mass(
        CYLINDER,
        VALVE,
        mass_kg=MASS,
        spool_command=command,
        duration_s=DURATION,
        dt_s=DT,
        start_length_m=start_m,
        stroke_m=STROKE,
    )
    theirs = _exudyn_push(command, start_m, (ours.p_cap_pa[0], ours.p_ann_pa[0]))
    assert theirs.shape == (4, ours.time_s.size)
    assert np.allclose(theirs[0], ours.time_s, rtol=0.0, atol=1e-9)
    # the comparison stays where both models hold: no cavitation or relief (EXUDYN has neither),
    # the open lands' drops far above the laminar region (EXUDYN has none)
    assert ours.cavitation_events == 0 and ours.relief_events == 0
    supply, tank = CYLINDER.supply_pa, CYLINDER.return_pa
    if command > 0.0:
        drops = np.concatenate((supply - theirs[2], theirs[3] - tank))
    else:
        drops = np.concatenate((theirs[2] - tank, supply - theirs[3]))
    assert drops.min() > 1.0e6  # Pa
    assert theirs[2].min() > CYLINDER.cavitation_pa and theirs[3].max() < CYLINDER.relief_pa
    # a real transient: the mass travels, the pressures swing by megapascals
    assert np.ptp(theirs[1]) > 5.0e-3 and min(np.ptp(theirs[2]), np.ptp(theirs[3])) > 1.0e6
    deviations = _deviations(ours, theirs)
    # the issue asks for 1 %; measured 0.085 % at most, the rest leg_pin's first-order scheme
    assert max(deviations.values()) < 0.0025, deviations
