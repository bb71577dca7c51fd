"""The model files' pictures: MuJoCo renders the scene off-screen at ``home``; bad sizes refused."""

import subprocess
import sys

import pytest
from helpers import REPO

from leg_pin.errors import LegPinValueError
from leg_pin.viewer.picture import render_model_png

_RENDER = """
import sys
import numpy as np
from PIL import Image
from leg_pin.viewer.picture import render_model_png
path = render_model_png(sys.argv[1], sys.argv[2], width_px=96, height_px=64)
pixels = np.asarray(Image.open(path))
print(pixels.shape, len(np.unique(pixels.reshape(-1, 3), axis=0)))
"""


@pytest.mark.parametrize("robot", ["leg", "quadruped"])
def test_a_model_renders_off_screen(robot, tmp_path):
    # A child interpreter: MuJoCo picks its OpenGL back-end (EGL here) when first imported.
    path = tmp_path / f"{robot}.png"
    run = subprocess.run(
        [sys.executable, "-c", _RENDER, robot, str(path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    shape, colours = run.stdout.split(")")
    assert shape.strip() == "(64, 96, 3" and int(colours) > 50, (
        run.stdout
    )  # a drawn scene, not a blank frame
    assert not list(tmp_path.glob(".*.tmp"))


def test_the_model_cards_pictures_are_committed():
    from PIL import Image

    for name in ("hybrid_leg.png", "quadruped.png"):
        with Image.open(REPO / "mjcf" / name) as image:
            assert image.size == (640, 480)
    assert "hybrid_leg.png" in (REPO / "mjcf" / "README.md").read_text()


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"width_px": 8}, "width_px = 8"),
        ({"height_px": 2000}, "height_px = 2000"),
        ({"width_px": 64.5}, "width_px = 64.5"),
        ({"robot": "hexapod"}, "robot 'hexapod'"),
    ],
)
def test_bad_picture_requests_are_refused(kwargs, words, tmp_path):
    args = {"robot": "leg", "path": tmp_path / "x.png", **kwargs}
    with pytest.raises(LegPinValueError, match=words):
        render_model_png(args.pop("robot"), args.pop("path"), **args)
    assert not (tmp_path / "x.png").exists()
