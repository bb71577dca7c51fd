"""The numbers the generated MJCF simulates with.

Timestep, solver, loop and contact softness, servo gains.

:mod:`leg_pin.model.mjcf` writes them into ``hybrid_leg.xml`` and ``quadruped.xml`` (and re-exports
them); its module docstring says why each is what it is. The quadruped also comes in faster
variants (:data:`MODELS`): the same bodies, inertias, loops, actuators and sensors, with only the
step and what follows from it changed (:class:`SimulationSettings`; docs/fast-model.md).
"""

from __future__ import annotations

from dataclasses import dataclass

#: Actuator groups: the force actuators and the position servos (``actuatorgroupdisable`` bits). The
#: files disable the force group: a model opened in MuJoCo's viewer stands on its servos.
FORCE_GROUP, SERVO_GROUP = 1, 2
#: Geom groups of the ``visual`` and ``collision`` default classes (MuJoCo Menagerie's: the viewer
#: shows groups 0-2, so collision geoms are hidden unless asked for).
VISUAL_GROUP, COLLISION_GROUP = 2, 3
#: Simulation timestep [s] and integrator (semi-implicit Euler): the largest step at which the stiff
#: servos below stay stable. Tuning: docs/results.md#mjcf-timestep-and-integrator.
TIMESTEP_S = 5.0e-5
INTEGRATOR = "Euler"
#: The fast variants' steps [s]: ``fast`` and ``learning`` (MuJoCo Menagerie's 2 ms).
FAST_TIMESTEP_S = 1.0e-3
LEARNING_TIMESTEP_S = 2.0e-3
#: Constraint solver, its iteration limit and tolerance: the loop forces converge to the loops'
#: accuracy.
SOLVER, SOLVER_ITERATIONS, SOLVER_TOLERANCE = "Newton", 100, 1e-12
#: Loop-connect solref (time constant [s], damping ratio): 2 timesteps, critically damped.
LOOP_SOLREF = (2.0 * TIMESTEP_S, 1.0)
#: Loop-connect solimp (d0, d_width, width [m], midpoint, power): d = 0.9999 everywhere.
LOOP_SOLIMP = (0.9999, 0.9999, 0.001, 0.5, 2.0)
#: Position-servo stiffness [N/m] and damping [N s/m] of every cylinder. The stiffness is what
#: limits the virtual prototype's accuracy: under a force F a cylinder lags its target by F / kp (8
#: kN in stance: 8 um, ~0.1 mm at the foot); the loops' softness changes the forces by far less.
SERVO_KP_N_PER_M = 1.0e9
SERVO_KV_N_S_PER_M = 1.0e6
#: The foot's touch-sensor site reaches this far beyond its contact sphere [m].
TOUCH_MARGIN_M = 0.005
#: Foot-ground friction coefficient (rubber on concrete).
FOOT_FRICTION = 1.0
#: Friction cone and the frictional-to-normal impedance ratio of every contact: an elliptic cone
#: with impratio 100 (MuJoCo Menagerie's legged robots) makes friction nearly rigid, so a stance
#: foot does
#: not creep. Tuning: docs/results.md#mjcf-friction-cone-and-impratio.
FRICTION_CONE = "elliptic"
IMPRATIO = 100.0
#: Foot-ground contact solref (time constant [s], damping ratio): stiff enough that a standing foot
#: sinks ~0.5 mm. Tuning: docs/results.md#mjcf-foot-contact-solref.
CONTACT_SOLREF = (0.004, 1.0)
#: Step of the trot whose first instant is the quadruped's ``trot_start`` keyframe [m]: the default
#: trot's of the ``quadruped`` and ``energy`` commands (straight, the paper's Fig. 6b).
TROT_START_STEP_M = 0.6


#: Loop-connect time constant in steps: MuJoCo's smallest (it raises a shorter one to this).
LOOP_TIME_CONSTANT_STEPS = 2.0
#: Semi-implicit Euler keeps a servo on a mass m stable while kv dt / m and kp dt^2 / m stay small:
#: the fast variants keep the precise file's kv dt, 50 kg, and set kp dt^2 to the same 50 kg (the
#: precise file's is 2.5 kg) [kg]. Tuning: docs/fast-model.md.
SERVO_KV_DT_KG = SERVO_KV_N_S_PER_M * TIMESTEP_S


@dataclass(frozen=True)
class SimulationSettings:
    """What one MJCF variant simulates with; everything else is the same in every variant.

    Attributes:
        name: The variant's name (:data:`MODELS`' key).
        timestep_s: MuJoCo's step [s].
        integrator: MuJoCo's ``integrator``.
        jacobian: MuJoCo's ``jacobian`` (``"auto"``: sparse for this many degrees of freedom).
        servo_kp_n_per_m: Position-servo stiffness [N/m].
        servo_kv_n_s_per_m: Position-servo damping [N s/m].
        solver: MuJoCo's constraint ``solver``.
        iterations: Its iteration limit.
        tolerance: Its tolerance.
    """

    name: str
    timestep_s: float
    integrator: str
    jacobian: str
    servo_kp_n_per_m: float
    servo_kv_n_s_per_m: float
    solver: str = SOLVER
    iterations: int = SOLVER_ITERATIONS
    tolerance: float = SOLVER_TOLERANCE

    @property
    def loop_solref(self) -> tuple[float, float]:
        """Loop-connect solref: (time constant [s], damping ratio), 2 steps, critically damped."""
        return (LOOP_TIME_CONSTANT_STEPS * self.timestep_s, 1.0)


def _variant(name: str, timestep_s: float, servo_kp_dt2_kg: float) -> SimulationSettings:
    """A fast variant: Euler at ``timestep_s`` [s], dense Jacobian, servos of the same margins.

    Args:
        name: Its name.
        timestep_s: Its step [s].
        servo_kp_dt2_kg: The servos' kp dt^2 [kg].
    """
    return SimulationSettings(
        name,
        timestep_s,
        "Euler",
        "dense",
        servo_kp_n_per_m=servo_kp_dt2_kg / timestep_s**2,
        servo_kv_n_s_per_m=SERVO_KV_DT_KG / timestep_s,
    )


#: The variants: ``precise`` (the files every result was validated on), ``fast`` (walks faster than
#: real time) and ``learning`` (MuJoCo Menagerie's 2 ms step). Measurements: docs/fast-model.md.
PRECISE = SimulationSettings(
    "precise", TIMESTEP_S, INTEGRATOR, "auto", SERVO_KP_N_PER_M, SERVO_KV_N_S_PER_M
)
FAST = _variant("fast", FAST_TIMESTEP_S, SERVO_KV_DT_KG)
LEARNING = _variant("learning", LEARNING_TIMESTEP_S, SERVO_KV_DT_KG)
MODELS = {s.name: s for s in (PRECISE, FAST, LEARNING)}
