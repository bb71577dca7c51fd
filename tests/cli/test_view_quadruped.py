"""The view-quadruped command: the recorded trot is the trot's configurations, with every leg's
extras."""

from __future__ import annotations

import numpy as np
import pytest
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


def test_the_page_follows_the_moving_trunk_and_says_so(tmp_path):
    from leg_pin.viewer import _scene as scene
    from leg_pin.viewer.recording import FOLLOW_PATH

    for trunk in ("moving", "fixed"):
        page = tmp_path / f"{trunk}.html"
        argv = ["--html", str(page), "--periods", "2", "--fps", "10", "--trunk", trunk]
        assert view_main(argv) == 0
        html = page.read_text(encoding="utf-8")
        assert scene.embedded_view(html)["follow"] == FOLLOW_PATH
        (animation,) = [c for c in scene.embedded_commands(html) if c["type"] == "set_animation"]
        (follow,) = [a for a in animation["animations"] if a["path"] == FOLLOW_PATH]
        target = np.array(follow["clip"]["tracks"][0]["values"]).reshape(-1, 3)
        caption = scene.embedded_caption(html)
        if trunk == "moving":  # 2 periods of the default trot: 2 x 2 x 0.6 m
            assert target[-1, 0] - target[0, 0] == pytest.approx(2.4, abs=1e-9)
            assert "the camera follows the trunk" in caption and "stop-and-go" in caption
        else:  # the target stays over the held trunk
            assert np.ptp(target, axis=0).max() == 0.0
            assert "trunk held still" in caption and "camera follows" not in caption
