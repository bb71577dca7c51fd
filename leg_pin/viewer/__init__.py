"""Off-screen meshcat recordings of the leg's and the quadruped's motion as self-contained HTML.

* :mod:`.recording`: :class:`Recording`, :func:`record_motion`, :func:`record_foot_motion`;
* :mod:`.bodies`: a robot's visual geometry (:func:`visual_model_of`) as meshcat bodies with pose
  tracks;
* :mod:`.extras`: scene extras that render themselves (:class:`GroundPlane`, :class:`Polyline`,
  :class:`ForceArrow`, the :class:`SceneExtra` protocol);
* :mod:`.camera`: :class:`Camera`, :func:`default_camera` (fixed), ``follow_camera`` and
  ``smooth_path`` (a camera that follows the trunk);
* :mod:`.live`: :class:`LiveServer`, the recording's page and scene served live on 127.0.0.1;
* :mod:`.trot`: the quadruped's trot (``record_trot``) and a trot simulated in MuJoCo
  (``write_mujoco_trot_page``), the camera following the trunk;
* :mod:`.walk`: a MuJoCo walk's page (``write_walk_page``), captioned with what was commanded and
  what was met;
* :mod:`.picture`: :func:`render_model_png`, a model as MuJoCo draws it (the model files' picture).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .bodies import load_visual_model, visual_model_of
    from .camera import Camera, default_camera
    from .extras import ForceArrow, GroundPlane, Polyline, SceneExtra
    from .live import LiveServer
    from .picture import render_model_png
    from .recording import Recording, record_foot_motion, record_motion

#: Public name -> submodule that defines it.
_EXPORTS = {
    "Camera": "camera",
    "ForceArrow": "extras",
    "GroundPlane": "extras",
    "LiveServer": "live",
    "Polyline": "extras",
    "Recording": "recording",
    "SceneExtra": "extras",
    "default_camera": "camera",
    "load_visual_model": "bodies",
    "record_foot_motion": "recording",
    "record_motion": "recording",
    "render_model_png": "picture",
    "visual_model_of": "bodies",
}

__all__ = [
    "Camera",
    "ForceArrow",
    "GroundPlane",
    "LiveServer",
    "Polyline",
    "Recording",
    "SceneExtra",
    "default_camera",
    "load_visual_model",
    "record_foot_motion",
    "record_motion",
    "render_model_png",
    "visual_model_of",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
