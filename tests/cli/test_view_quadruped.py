"""The view-quadruped command: the recorded trot is the trot's configurations, with every leg's
extras."""

from __future__ import annotations

import numpy as np
from helpers import assert_close

from leg_pin.cli import main as leg_pin_main
from leg_pin.model.quadruped_description import LEG_NAMES
from leg_pin.motion.trot import TrotSpec
from leg_pin.quadruped.trot import trot_configurations, trot_motion
from leg_pin.viewer.trot import record_trot


def view_main(argv):
    """``leg-pin view-quadruped ARGV``: the subcommand through the command line's one error
    wrapper."""
    return leg_pin_main(["view-quadruped", *argv])


def test_recording_of_the_trot(robot, tmp_path):
    rec = record_trot(robot, TrotSpec("straight", 0.3, 0.1), periods=1, fps=10.0)
    assert rec.frame_count == 11
    moving = set(rec.moving_bodies)
    for leg in LEG_NAMES:
        assert any(name.startswith(f"{leg}_") for name in moving), leg
    assert "trunk" in moving  # the free-flyer trunk moves
    motion = trot_motion(TrotSpec("straight", 0.3, 0.1), np.linspace(0.0, 1.0, 11))
    assert_close(
        rec.qs, trot_configurations(robot, motion), atol=0.0, what="recorded configurations"
    )
    page = tmp_path / "trot.html"
    assert view_main(["--html", str(page), "--periods", "1", "--fps", "10"]) == 0
    paths = {str(c.get("path")) for c in rec.scene_commands if isinstance(c, dict)}
    for leg in LEG_NAMES:
        assert f"/meshcat/extras/{leg}_foot_path" in paths and any(
            p.startswith(f"/meshcat/extras/{leg}_ground_force") for p in paths
        )
    assert "/meshcat/extras/ground" in paths
    assert 0 < page.stat().st_size < 3e6
    assert view_main(["--html", str(tmp_path / "no" / "x.html")]) == 2
