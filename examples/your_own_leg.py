"""Study a leg of your own: copy the parameter file, change one dimension, check and measure it.

Writes the packaged parameter file into the output folder (``leg-pin params --init``, here called
from Python), shortens the frame segment OC (``l6_m``) from 305 to 300 mm, cross-checks the
hand-derived model against Pinocchio on that leg along a straight gait, compares a trot's peak
cylinder force and energy index with the paper's leg, and draws the new leg's foot workspace.
Writes ``my_leg.yaml`` (pass it to any command as ``--params``) and ``workspace.png``.

Run: ``python examples/your_own_leg.py [OUT]`` (OUT: output folder, default a new temporary
folder).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from leg_pin import GaitSpec, default_parameters, load_parameters
from leg_pin.analysis import trot_energy
from leg_pin.analysis.validation import run_case
from leg_pin.cli import main
from leg_pin.model.workspace import plot_workspace, sample_workspace
from leg_pin.motion.trot import TrotSpec

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="leg_pin_"))
path = out / "my_leg.yaml"
if main(["params", "--init", str(path), "--force"]) != 0:  # leg-pin params --init PATH --force
    sys.exit(2)  # the error is printed: one line naming the path
text = path.read_text(encoding="utf-8")
if "  l6_m: 0.305 " not in text:
    sys.exit(f"{path}: no 'l6_m: 0.305' line to edit")
path.write_text(text.replace("  l6_m: 0.305 ", "  l6_m: 0.300 "), encoding="utf-8")
params = load_parameters(path)  # every value checked: a bad one is one ParameterError
print(f"l6 = {params.geometry.l6} m, nominal height {params.nominal_height} m")

# The main job on this leg: both models built from the file, compared along one gait.
gait = GaitSpec(direction="straight", step_m=0.5, lift_m=0.15, height_m=params.nominal_height)
case = run_case("straight", gait, samples=401, params=params)
for check in case.checks:
    print(f"  {check.quantity:48s} max rel. difference {check.max_rel:.1e}  ok {check.passed}")

# The paper's Fig. 6b trot on this leg and on the paper's: peak cylinder force and energy index
# eta = PE / (m g L1) (a cylinder's mount moves its force, hardly its crank's power).
trot = TrotSpec("straight", step_m=0.6, lift_m=0.10, height_m=params.nominal_height)
for name, leg in (("this leg", params), ("the paper's", default_parameters())):
    energy = trot_energy(trot, leg)
    peak = abs(energy.cycle.tau).max()
    print(f"{name:12s} peak cylinder force {peak:8.1f} N, energy index eta {energy.eta:.5f}")

workspace = sample_workspace(20, params)  # a 20^3 grid over the three cylinder strokes
plot_workspace(workspace, out / "workspace.png", params)
print(f"wrote {out / 'workspace.png'}")
