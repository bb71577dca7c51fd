"""Walk the quadruped up a ramp on its own sensors; plot its pitch against the ground's.

The fast MuJoCo model (1 ms step), a straight trot (step 0.3 m, lift 0.15 m, period 1 s) up a
10 degree ramp that begins 0.6 m ahead (``Terrain``: also cross slopes, kerbs, tiles), the
controller reading the robot's IMU, cylinder and touch sensors through its state estimator (the
default; ``state="perfect"`` reads MuJoCo's exact state). 2 s of start-up, then DURATION_S measured
(default 2 s). Prints the walk's verdict and writes ``ramp.png``: the trunk's pitch beside the
slope of the ground under its feet, and the trunk's height above the ground.

Run: ``python examples/walk_on_terrain.py [OUT [DURATION_S]]`` (OUT: output folder, default a new
temporary folder).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from leg_pin.analysis.walk import walk_metrics
from leg_pin.analysis.walk.metrics import local_attitude_rad
from leg_pin.motion import TrotSpec
from leg_pin.sim import WalkSpec, parse_terrain, simulate_walk
from leg_pin.sim.walk import START_S

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="leg_pin_"))
duration_s = float(sys.argv[2]) if len(sys.argv) > 2 else 2.0
out.mkdir(parents=True, exist_ok=True)

trot = TrotSpec("straight", step_m=0.3, lift_m=0.15, period_s=1.0)
ramp = parse_terrain("ramp:10@0.6")  # the same text as `leg-pin walk --terrain ramp:10@0.6`
walk = simulate_walk(WalkSpec(trot, duration_s, model="fast", terrain=ramp))
metrics = walk_metrics(walk)  # attitude relative to the local ground, off flat ground
print(f"simulated {walk.t[-1]:.2f} s in {walk.wall_s:.1f} s; targets missed: {metrics.missed}")

pitch = np.degrees(walk.trunk_rpy_rad[:, 1])
relative = np.degrees(local_attitude_rad(walk)[:, 1])  # the trunk's pitch less the ground's
x, y, z = walk.trunk_position_m.T
fig, (angle, height) = plt.subplots(2, 1, sharex=True, figsize=(7, 5), layout="constrained")
for axes in (angle, height):
    axes.axvspan(0.0, START_S, color="0.9", label="start-up (not measured)")
angle.plot(walk.t, -pitch, label="trunk, nose up")
angle.plot(walk.t, relative - pitch, linestyle="--", label="ground under the feet")
angle.set_ylabel("pitch up [deg]")
angle.legend(loc="upper left")
height.plot(walk.t, z - ramp.height_m(x, y))
height.set_ylabel("trunk above the ground [m]")
height.set_xlabel("time t [s]")
fig.savefig(out / "ramp.png", dpi=120)
print(f"wrote {out / 'ramp.png'}")
