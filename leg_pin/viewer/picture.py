"""A model as MuJoCo draws it: the PNG beside the model files (their model card's picture).

:func:`render_model_png` loads the generated MJCF scene (``mjcf/scene_*.xml``), resets it to a
keyframe (``home``: the stance, every loop closed) and renders it off-screen with MuJoCo's own
renderer, the visual geoms only (geom group 2; the collision geoms of group 3 are hidden, as in
MuJoCo's viewer). Off-screen rendering needs an OpenGL context without a display: MuJoCo's EGL
back-end (``MUJOCO_GL=egl``, Debian's ``libegl-mesa0``), which this module selects unless
``MUJOCO_GL`` is set already. The pixels depend on the GPU or Mesa build, so the picture is not
one of the byte-reproducible generated files: ``generate-urdf`` does not write it.
"""

from __future__ import annotations

import io
import os
from pathlib import Path

import numpy as np

from .._util.atomic import write_atomic
from .._util.mujoco import import_mujoco
from ..errors import LegPinValueError, OutputPathError

#: Largest picture side [px] (MuJoCo's offscreen buffer in the generated files is 1280 x 960).
MAX_SIDE_PX = (1280, 960)
#: The camera of each robot: azimuth [deg], elevation [deg], distance [m], look-at point [m].
CAMERAS = {
    "leg": (135.0, -15.0, 1.9, (0.0, 0.0, -0.42)),
    "quadruped": (140.0, -18.0, 3.4, (0.0, 0.0, 0.5)),
}


def _pixels(robot: str, width: int, height: int, keyframe: str) -> np.ndarray:
    """The rendered RGB image, (height, width, 3) uint8."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    from ..loaders.mujoco import load_mujoco

    loaded = load_mujoco(robot, scene=True)
    mujoco = import_mujoco()
    m, d = loaded.model, loaded.data
    names = [m.key(k).name for k in range(m.nkey)]
    if keyframe not in names:
        raise LegPinValueError(
            f"keyframe {keyframe!r} is not one of the {robot}'s keyframes {names}"
        )
    mujoco.mj_resetDataKeyframe(m, d, m.key(keyframe).id)
    mujoco.mj_forward(m, d)
    azimuth, elevation, distance, lookat = CAMERAS[robot]
    camera = mujoco.MjvCamera()
    camera.azimuth, camera.elevation, camera.distance, camera.lookat[:] = (
        azimuth,
        elevation,
        distance,
        lookat,
    )
    try:
        with mujoco.Renderer(m, height, width) as renderer:
            renderer.update_scene(d, camera)
            return np.asarray(renderer.render())
    except Exception as exc:  # no OpenGL context: mujoco.FatalError, PyOpenGL's errors, ...
        raise OutputPathError(
            f"MuJoCo cannot render off-screen here ({' '.join(str(exc).split())[:200]}): "
            "it needs EGL "
            "(Debian's libegl-mesa0) and MUJOCO_GL=egl set before mujoco is first imported"
        ) from exc


def render_model_png(
    robot: str,
    path: str | Path,
    *,
    width_px: int = 640,
    height_px: int = 480,
    keyframe: str = "home",
) -> Path:
    """Render a robot's MJCF scene at a keyframe into a PNG file (written atomically).

    Args:
        robot: ``"leg"`` or ``"quadruped"``: the packaged model of that name, its committed scene
            file (the picture of the model files; a robot of your own parameters is not drawn here).
        path: The PNG file to write.
        width_px: Picture width [px], 16..1280.
        height_px: Picture height [px], 16..960.
        keyframe: The keyframe drawn (``home``, ``stance``, or the quadruped's ``trot_start``).

    Returns:
        The path written.

    Raises:
        LegPinValueError: Unknown robot or keyframe, or a size outside its range.
        OutputPathError: MuJoCo cannot render off-screen on this machine.
    """
    from PIL import Image  # matplotlib's own dependency

    for name, value, top in (
        ("width_px", width_px, MAX_SIDE_PX[0]),
        ("height_px", height_px, MAX_SIDE_PX[1]),
    ):
        if not isinstance(value, int) or isinstance(value, bool) or not 16 <= value <= top:
            raise LegPinValueError(
                f"{name} = {value!r}: expected a whole number of pixels in [16, {top}]"
            )
    if robot not in CAMERAS:
        raise LegPinValueError(f"robot {robot!r} is not one of {sorted(CAMERAS)}")
    image = Image.fromarray(_pixels(robot, width_px, height_px, keyframe))
    buffer = io.BytesIO()
    image.save(buffer, format="PNG", optimize=True)
    path = Path(path)
    write_atomic(path, buffer.getvalue())
    return path
