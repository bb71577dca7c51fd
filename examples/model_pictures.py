"""Pictures of the leg and of the quadruped, rendered off-screen by MuJoCo from the model files.

Each robot's MJCF scene (``mjcf/scene_*.xml``) at its ``home`` keyframe (the stance, every loop
closed), drawn by ``leg_pin.viewer.render_model_png`` with MuJoCo's EGL back-end (no display
needed). Writes ``hybrid_leg.png`` and ``quadruped.png`` (640 x 480 px): the pictures of the
README and of ``mjcf/README.md``, which are regenerated, after ``leg-pin generate-urdf`` changed the
model files, by giving ``mjcf`` as the output folder (the tests check that the committed ones are
current).

Run: ``python examples/model_pictures.py [OUT]`` (OUT: output folder, default a new temporary
folder).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from leg_pin.viewer import render_model_png

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="leg_pin_"))
out.mkdir(parents=True, exist_ok=True)
for robot, name in (("leg", "hybrid_leg.png"), ("quadruped", "quadruped.png")):
    path = render_model_png(robot, out / name, width_px=640, height_px=480, keyframe="home")
    print(f"wrote {path}")
