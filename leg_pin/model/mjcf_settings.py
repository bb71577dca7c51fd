"""The numbers the generated MJCF simulates with.

Timestep, solver, loop and contact softness, servo gains.

:mod:`leg_pin.model.mjcf` writes them into ``hybrid_leg.xml`` and ``quadruped.xml`` (and re-exports
them); its module docstring says why each is what it is.
"""

from __future__ import annotations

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
