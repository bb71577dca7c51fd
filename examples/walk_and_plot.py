"""Walk the quadruped in MuJoCo under its balance controller; plot the trunk's speed and height.

A straight trot (step 0.3 m, lift 0.15 m, period 1 s) on ideal force-controlled cylinders, the
controller reading the robot's sensors through its state estimator: 2 s of start-up (standing,
then the speed ramp), then DURATION_S measured (default 1 s; the precise model simulates at about
a third to a half of real time). Prints the measured speed against the commanded one and
writes ``walk.png`` (trunk speed along X and trunk height against time).

Run: ``python examples/walk_and_plot.py [OUT [DURATION_S]]`` (OUT: output folder, default a new
temporary folder).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

from leg_pin.analysis.walk import walk_metrics
from leg_pin.motion import TrotSpec
from leg_pin.sim import WalkSpec, simulate_walk
from leg_pin.sim.walk import START_S

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="leg_pin_"))
duration_s = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
out.mkdir(parents=True, exist_ok=True)

spec = WalkSpec(TrotSpec("straight", step_m=0.3, lift_m=0.15, period_s=1.0), duration_s)
walk = simulate_walk(spec)  # ideal actuation; WalkSpec(..., actuation="hydraulic"): valves and oil
metrics = walk_metrics(walk)  # measured after the start-up, against the walk's targets
print(f"simulated {walk.t[-1]:.2f} s in {walk.wall_s:.1f} s; fell: {metrics.fell}")
print(f"mean speed {metrics.mean_speed_m_s:.3f} m/s (commanded {metrics.commanded_speed_m_s} m/s)")

fig, (speed, height) = plt.subplots(2, 1, sharex=True, figsize=(7, 5), layout="constrained")
for axes in (speed, height):
    axes.axvspan(0.0, START_S, color="0.9", label="start-up (not measured)")
speed.plot(walk.t, walk.trunk_velocity_m_s[:, 0], label="trunk")
speed.axhline(metrics.commanded_speed_m_s, color="k", linestyle="--", label="commanded")
speed.set_ylabel("trunk speed along X [m/s]")
speed.legend(loc="lower right")
height.plot(walk.t, walk.trunk_position_m[:, 2])
height.set_ylabel("trunk height [m]")
height.set_xlabel("time t [s]")
fig.savefig(out / "walk.png", dpi=120)
print(f"wrote {out / 'walk.png'}")
