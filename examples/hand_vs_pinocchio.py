"""The hand-derived Lagrangian model against Pinocchio's constrained dynamics on one gait.

The paper's validation gait (a lateral step) through both models of the registry; prints the
largest cylinder-force difference and writes ``hand_vs_pinocchio.png``: each cylinder's force from
both models, and their difference in nN (round-off: the forces reach 8 kN).

Run: ``python examples/hand_vs_pinocchio.py [OUT]`` (OUT: output folder, default a new temporary
folder).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

from leg_pin import GaitSpec
from leg_pin.analysis.validation import compare_on_gait
from leg_pin.dynamics import CYLINDERS

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="leg_pin_"))
out.mkdir(parents=True, exist_ok=True)

both = compare_on_gait(GaitSpec(), samples=401, other="pinocchio", reference="hand")
t, difference = both.trajectory.t, both.force_difference_n  # (N,) [s], (N, 3) [N]
print(f"largest |tau_pinocchio - tau_hand|: {abs(difference).max():.2e} N")

fig, (forces, diff) = plt.subplots(2, 1, sharex=True, figsize=(7, 5), layout="constrained")
for k, name in enumerate(CYLINDERS):
    forces.plot(t, both.reference.tau[:, k] / 1e3, label=f"{name}, hand model")
    forces.plot(t, both.other.tau[:, k] / 1e3, "--", color="k", linewidth=0.8)
    diff.plot(t, difference[:, k] * 1e9, label=name)
forces.plot([], [], "--", color="k", linewidth=0.8, label="Pinocchio")
forces.set_ylabel("cylinder force tau [kN]")
forces.legend(loc="center left", bbox_to_anchor=(1.0, 0.5))
diff.set_ylabel("tau_pinocchio - tau_hand [nN]")
diff.set_xlabel("time t [s]")
diff.legend(loc="center left", bbox_to_anchor=(1.0, 0.5))
fig.savefig(out / "hand_vs_pinocchio.png", dpi=120)
print(f"wrote {out / 'hand_vs_pinocchio.png'}")
