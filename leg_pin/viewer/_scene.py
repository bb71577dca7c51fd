"""Building blocks of an in-process meshcat scene (private to :mod:`leg_pin.viewer`).

meshcat's Python classes (``meshcat.geometry``, ``meshcat.commands``) describe objects and
commands; their ``lower()`` gives the msgpack-ready dictionaries the meshcat JavaScript viewer
executes (``viewer.handle_command_bytearray``). Here those dictionaries are built without any
server, packed with msgpack and embedded, together with the JavaScript bundle that ships inside
the meshcat package, into one HTML page.

Conventions of the viewer (three.js, bundled with meshcat 0.3.2):

* The scene root is turned by -90 deg about X, so scene paths under ``/meshcat`` use the
  robotics convention (Z up) and 4x4 transforms are given in that world frame.
* A path ``P`` is a group: ``set_transform(P)`` moves it, ``set_object(P)`` puts the object in
  its child ``P/<object>``, and an animation clip on ``P`` animates the group.
* Matrices travel column-major (``matrix.T.flatten()``); quaternions as (x, y, z, w).
* The default camera sits at ``/Cameras/default/rotated/<object>``; its position is expressed in
  three.js axes (Y up), i.e. world (x, y, z) -> (x, z, -y). Its orbit target can only be set from
  JavaScript (``viewer.controls.target``), which the page does.
"""

from __future__ import annotations

import base64
import json
import math
import uuid
from dataclasses import dataclass
from pathlib import Path

import meshcat
import meshcat.geometry as mg
import msgpack
import numpy as np
import umsgpack

#: Namespace of the deterministic uuids given to scene elements (the same scene gives the same
#: page).
_UUID_NAMESPACE = uuid.UUID("6f1c2a52-5b0e-4d57-9a55-8f0f3b7f1e21")

#: Rotation taking three.js's cylinder axis (local y) onto the URDF / coal cylinder axis (local z).
ROT_Y_TO_Z = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def bundle_path() -> Path:
    """The meshcat viewer's JavaScript bundle shipped inside the meshcat Python package."""
    path = Path(meshcat.__file__).resolve().parent / "viewer" / "dist" / "main.min.js"
    if not path.is_file():
        raise FileNotFoundError(
            f"meshcat JavaScript bundle not found at {path} (broken meshcat installation?)"
        )
    return path


def stable_uuid(*parts: str) -> str:
    """A uuid determined by ``parts`` (meshcat's own uuid1 would embed time and host address)."""
    return str(uuid.uuid5(_UUID_NAMESPACE, "/".join(parts)))


def homogeneous(rotation: np.ndarray | None = None, translation=None, scale=None) -> np.ndarray:
    """4x4 transform ``T = [R S | t]`` (rotation, then per-axis scale in the local frame)."""
    out = np.eye(4)
    if rotation is not None:
        out[:3, :3] = rotation
    if scale is not None:
        out[:3, :3] = out[:3, :3] @ np.diag(scale)
    if translation is not None:
        out[:3, 3] = translation
    return out


def rgb_int(rgb) -> int:
    """0xRRGGBB of an RGB triple in [0, 1]."""
    r, g, b = (int(round(255 * min(1.0, max(0.0, float(c))))) for c in rgb[:3])
    return (r << 16) | (g << 8) | b


def column_major(matrix: np.ndarray) -> list[float]:
    """A 4x4 matrix as the column-major list three.js reads."""
    return [float(x) for x in np.asarray(matrix, dtype=float).T.flatten()]


def three_position(point_world) -> list[float]:
    """World (Z up) point -> three.js (Y up) coordinates of the camera rig."""
    x, y, z = (float(c) for c in point_world)
    return [x, z, -y]


class PlacedMesh(mg.Mesh):
    """A meshcat mesh with an intrinsic transform (geometry frame -> object), lowered column-major.

    (meshcat's ``Object.lower`` flattens ``intrinsic_transform()`` row-major, which is only right
    for symmetric matrices; this class writes the matrix three.js expects.)
    """

    def __init__(self, geometry: mg.Geometry, material: mg.Material, matrix: np.ndarray, uid: str):
        super().__init__(geometry, material)
        self.uuid = uid
        self.matrix = np.asarray(matrix, dtype=float)

    def lower(self) -> dict:
        data = super().lower()
        data["object"]["matrix"] = column_major(self.matrix)
        return data


def phong(name: str, rgba, shininess: float = 30.0) -> mg.MeshPhongMaterial:
    """Phong material of an RGBA colour (components in [0, 1]); opacity < 1 makes it transparent."""
    material = mg.MeshPhongMaterial(
        color=rgb_int(rgba), opacity=float(rgba[3]) if len(rgba) > 3 else 1.0
    )
    material.properties["shininess"] = shininess
    material.uuid = stable_uuid(name, "material")
    return material


def with_uuid(element, *parts: str):
    """Give a meshcat scene element a deterministic uuid and return it."""
    element.uuid = stable_uuid(*parts)
    return element


def tube(
    points: np.ndarray, radius: float, max_points: int, sides: int = 8
) -> tuple[np.ndarray, np.ndarray]:
    """Triangle mesh of a tube of ``radius`` along a polyline (open ends; normals left to three.js).

    The cross-section frame is parallel-transported along the line, so the tube does not twist.

    Args:
        points: Polyline vertices, (M, 3) [m].
        radius: Tube radius [m].
        max_points: Use at most this many of the points (evenly picked, both ends kept).
        sides: Vertices per cross-section.

    Returns:
        vertices (K * sides, 3) [m] and faces (2 * (K - 1) * sides, 3) (vertex indices).
    """
    p = np.asarray(points, dtype=float)
    if len(p) > max_points:
        p = p[np.unique(np.linspace(0, len(p) - 1, max_points).round().astype(int))]
    keep = np.ones(len(p), dtype=bool)
    keep[1:] = np.linalg.norm(np.diff(p, axis=0), axis=1) > 1e-9
    p = p[keep]
    if len(p) < 2:  # every point at the same place: a short stub
        p = np.vstack([p[0], p[0] + [0.0, 0.0, 1e-6]])
    tangents = np.empty_like(p)
    tangents[0], tangents[-1] = p[1] - p[0], p[-1] - p[-2]
    tangents[1:-1] = p[2:] - p[:-2]
    for k in range(len(p)):  # a cusp (the line doubling back) has a zero central difference
        if np.linalg.norm(tangents[k]) < 1e-12:
            tangents[k] = p[min(k + 1, len(p) - 1)] - p[k] if k + 1 < len(p) else p[k] - p[k - 1]
    tangents /= np.linalg.norm(tangents, axis=1, keepdims=True)
    seed = np.array([0.0, 0.0, 1.0]) if abs(tangents[0][2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    normal = np.cross(tangents[0], seed)
    normal /= np.linalg.norm(normal)
    angles = 2.0 * np.pi * np.arange(sides) / sides
    rings = np.empty((len(p), sides, 3))
    for k, (point, t) in enumerate(zip(p, tangents, strict=True)):
        normal = normal - np.dot(normal, t) * t
        norm = np.linalg.norm(normal)
        if norm < 1e-9:  # tangent turned onto the normal: restart the frame
            normal = np.cross(t, seed if abs(np.dot(t, seed)) < 0.9 else np.array([0.0, 1.0, 0.0]))
            norm = np.linalg.norm(normal)
        normal /= norm
        binormal = np.cross(t, normal)
        rings[k] = point + radius * (
            np.cos(angles)[:, None] * normal + np.sin(angles)[:, None] * binormal
        )
    ring = np.arange(sides)
    nxt = (ring + 1) % sides
    faces = []
    for k in range(len(p) - 1):
        a, b = k * sides + ring, (k + 1) * sides + ring
        c, d = k * sides + nxt, (k + 1) * sides + nxt
        faces.append(np.column_stack([a, b, c]))
        faces.append(np.column_stack([c, b, d]))
    return rings.reshape(-1, 3), np.vstack(faces)


def grid_segments(cx: float, cy: float, sx: float, sy: float, step: float, z: float) -> np.ndarray:
    """End points of the grid lines at multiples of ``step`` inside a rectangle at height ``z``.

    Args:
        cx: x of the rectangle's centre [m].
        cy: y of the rectangle's centre [m].
        sx: Size of the rectangle along x [m].
        sy: Size of the rectangle along y [m].
        step: Spacing of the lines [m], > 0.
        z: Height of the grid [m].

    Returns:
        The two end points of each of the L lines, (2 L, 3) [m].
    """
    x0, x1, y0, y1 = cx - 0.5 * sx, cx + 0.5 * sx, cy - 0.5 * sy, cy + 0.5 * sy
    xs = step * np.arange(math.ceil(x0 / step - 1e-9), math.floor(x1 / step + 1e-9) + 1)
    ys = step * np.arange(math.ceil(y0 / step - 1e-9), math.floor(y1 / step + 1e-9) + 1)
    ends = [((x, y0, z), (x, y1, z)) for x in xs] + [((x0, y, z), (x1, y, z)) for y in ys]
    return np.array([point for pair in ends for point in pair], dtype=float).reshape(-1, 3)


def set_object(path: str, obj) -> dict:
    """Lowered ``set_object`` command."""
    return {"type": "set_object", "object": obj.lower(), "path": path}


def set_transform(path: str, matrix: np.ndarray) -> dict:
    """Lowered ``set_transform`` command (world or parent frame, Z up)."""
    return {"type": "set_transform", "path": path, "matrix": column_major(matrix)}


def set_property(path: str, key: str, value) -> dict:
    """Lowered ``set_property`` command."""
    return {"type": "set_property", "path": path, "property": key, "value": value}


@dataclass
class Track:
    """One keyframe track of an animated node (three.js JSON form with flat ``times``/``values``).

    Attributes:
        prop: Animated property: ``position``, ``quaternion``, ``scale`` or ``visible``.
        kind: three.js value type: ``vector3``, ``quaternion`` or ``boolean``.
        times_s: Key instants, (N,) [s].
        values: Key values, (N, width) floats or (N,) booleans.
    """

    prop: str
    kind: str
    times_s: np.ndarray
    values: np.ndarray

    def lower(self) -> dict:
        values = (
            self.values.tolist()
            if self.kind == "boolean"
            else np.asarray(self.values, float).ravel().tolist()
        )
        return {
            "name": "." + self.prop,
            "type": self.kind,
            "times": np.asarray(self.times_s, dtype=float).tolist(),
            "values": values,
        }


def pose_tracks(
    times_s: np.ndarray, poses: np.ndarray, with_scale: np.ndarray | None = None
) -> list[Track]:
    """Position and quaternion tracks of (N, 4, 4) rigid poses (optional (N, 3) scale track)."""
    quats = quaternions_xyzw(poses[:, :3, :3])
    tracks = [
        Track("position", "vector3", times_s, poses[:, :3, 3]),
        Track("quaternion", "quaternion", times_s, quats),
    ]
    if with_scale is not None:
        tracks.append(Track("scale", "vector3", times_s, with_scale))
    return tracks


def quaternions_xyzw(rotations: np.ndarray) -> np.ndarray:
    """Unit quaternions (x, y, z, w) of (N, 3, 3) rotation matrices, signs kept continuous.

    Shepperd's method: each matrix uses the largest of (w, x, y, z) as pivot, so no division by a
    small number.
    """
    r = np.asarray(rotations, dtype=float)
    n = r.shape[0]
    q = np.empty((n, 4))  # (x, y, z, w)
    trace = r[:, 0, 0] + r[:, 1, 1] + r[:, 2, 2]
    pivots = np.stack([trace, r[:, 0, 0], r[:, 1, 1], r[:, 2, 2]], axis=1).argmax(axis=1)
    for k in range(n):
        m = r[k]
        p = pivots[k]
        if p == 0:
            s = 2.0 * math.sqrt(max(0.0, 1.0 + trace[k]))
            q[k] = (
                (m[2, 1] - m[1, 2]) / s,
                (m[0, 2] - m[2, 0]) / s,
                (m[1, 0] - m[0, 1]) / s,
                0.25 * s,
            )
        elif p == 1:
            s = 2.0 * math.sqrt(max(0.0, 1.0 + m[0, 0] - m[1, 1] - m[2, 2]))
            q[k] = (
                0.25 * s,
                (m[0, 1] + m[1, 0]) / s,
                (m[0, 2] + m[2, 0]) / s,
                (m[2, 1] - m[1, 2]) / s,
            )
        elif p == 2:
            s = 2.0 * math.sqrt(max(0.0, 1.0 - m[0, 0] + m[1, 1] - m[2, 2]))
            q[k] = (
                (m[0, 1] + m[1, 0]) / s,
                0.25 * s,
                (m[1, 2] + m[2, 1]) / s,
                (m[0, 2] - m[2, 0]) / s,
            )
        else:
            s = 2.0 * math.sqrt(max(0.0, 1.0 - m[0, 0] - m[1, 1] + m[2, 2]))
            q[k] = (
                (m[0, 2] + m[2, 0]) / s,
                (m[1, 2] + m[2, 1]) / s,
                0.25 * s,
                (m[1, 0] - m[0, 1]) / s,
            )
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    for k in range(1, n):  # same hemisphere as the previous key: interpolation takes the short way
        if np.dot(q[k], q[k - 1]) < 0.0:
            q[k] = -q[k]
    return q


def rotation_from_xyzw(q) -> np.ndarray:
    """Rotation matrix of a unit quaternion (x, y, z, w)."""
    x, y, z, w = (float(c) for c in q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def set_animation(clips: dict[str, list[Track]], loop: bool = True) -> dict:
    """Lowered ``set_animation`` command: one clip per animated path, times in seconds (fps = 1).

    Args:
        clips: Path -> its tracks.
        loop: Repeat forever (three.js LoopRepeat with infinite repetitions); otherwise play once.
    """
    return {
        "type": "set_animation",
        "animations": [
            {
                "path": path,
                "clip": {"fps": 1.0, "name": "default", "tracks": [t.lower() for t in tracks]},
            }
            for path, tracks in clips.items()
        ],
        "options": {"play": True, "repetitions": math.inf if loop else 1},
        "path": "",
    }


def _ext(obj: object) -> msgpack.ExtType:
    """A typed array of meshcat's, for msgpack.

    Meshcat's typed arrays are ``umsgpack.Ext`` objects, from ``meshcat.geometry.pack_numpy``.
    """
    if isinstance(obj, umsgpack.Ext):
        return msgpack.ExtType(obj.type, obj.data)
    raise TypeError(f"cannot encode {type(obj).__name__} in a meshcat command")


def pack(command: dict) -> bytes:
    """Encode a lowered command as msgpack bytes, the bytes meshcat's zmq client sends.

    By msgpack's C encoder: the same bytes as meshcat's pure-Python ``umsgpack.packb``, about 20x
    faster on a recording's animation tracks.
    """
    return msgpack.packb(command, use_bin_type=True, default=_ext)


def unpack(blob: bytes) -> dict:
    """Inverse of :func:`pack`, by ``umsgpack`` (meshcat's own decoder)."""
    return umsgpack.unpackb(blob)


#: Content-Security-Policy of the self-contained page: nothing is loaded from any URL.
_CSP_FILE = (
    "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; "
    "img-src data: blob:; worker-src blob:"
)
#: Content-Security-Policy of the live page: the bundle from its own server, the scene over the
#: websocket of a server on 127.0.0.1, nothing else.
_CSP_LIVE = (
    "default-src 'none'; script-src 'self' 'unsafe-inline'; style-src 'unsafe-inline'; "
    "img-src data: blob:; worker-src blob:; connect-src ws://127.0.0.1:*"
)

_PAGE = """<!DOCTYPE html>
<html>
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="{csp}">
<title>{title}</title>
<style>
body {{ margin: 0; }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
#leg-pin-caption {{ position: absolute; left: 8px; top: 6px; max-width: 60vw; pointer-events: none;
  font: 13px/1.35 sans-serif; color: #1b1f24; text-shadow: 0 0 3px #fff; white-space: pre-line; }}
</style>
</head>
<body>
<div id="meshcat-pane"></div>
<div id="leg-pin-caption">{caption}</div>
<script type="application/json" id="leg-pin-commands">{commands}</script>
<script type="application/json" id="leg-pin-view">{view}</script>
{bundle}
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
(function () {{
  function bytes(b64) {{
    var text = atob(b64), out = new Uint8Array(text.length);
    for (var i = 0; i < text.length; i++) out[i] = text.charCodeAt(i);
    return out;
  }}
  // The orbit target follows an animated node: the eye keeps its offset from the target (so the
  // user's orbit and zoom are kept) while the target moves with the node.
  function follow(path) {{
    var names = path.split("/").filter(function (s) {{ return s.length > 0; }});
    var node = viewer.scene_tree.find(names).object;
    var render = viewer.render.bind(viewer);
    var at = new MeshCat.THREE.Vector3(), offset = new MeshCat.THREE.Vector3();
    viewer.render = function () {{
      if (viewer.animator.actions.length > 0) {{
        node.updateWorldMatrix(true, false);
        at.setFromMatrixPosition(node.matrixWorld);
        offset.copy(viewer.camera.position).sub(viewer.controls.target);
        viewer.controls.target.copy(at);
        viewer.camera.position.copy(at).add(offset);
      }}
      render();
    }};
  }}
  var commands = JSON.parse(document.getElementById("leg-pin-commands").textContent);
  commands.forEach(function (c) {{ viewer.handle_command_bytearray(bytes(c)); }});
  var view = JSON.parse(document.getElementById("leg-pin-view").textContent);
  viewer.controls.target.set(view.target[0], view.target[1], view.target[2]);
  viewer.controls.update();
  viewer.gui.open();
  viewer.gui.__folders["Scene"].close();
  if (view.follow) follow(view.follow);
  if (view.live) viewer.connect();
  viewer.set_dirty();
}})();
</script>
</body>
</html>
"""


def _escape_html(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def page(
    commands: list[dict],
    target_three: list[float],
    title: str,
    caption: str,
    *,
    follow_path: str | None = None,
    live: bool = False,
) -> str:
    """The HTML page: meshcat bundle, packed commands, camera target, caption.

    Args:
        commands: Lowered meshcat commands, executed in order when the page loads.
        target_three: Orbit target of the camera in three.js axes (see :func:`three_position`).
        title: Page title.
        caption: Text shown over the top-left corner of the view.
        follow_path: Scene path of an animated node the orbit target follows (None: fixed).
        live: The page of a live server: the bundle from the server (``main.min.js`` beside the
            page), the rest of the scene from its websocket once ``commands`` have run; otherwise
            self-contained (bundle inlined, nothing loaded from any URL).
    """
    if live:
        bundle = '<script src="main.min.js"></script>'
    else:
        text = bundle_path().read_text(encoding="utf-8")
        if "</script" in text.lower():  # not in meshcat 0.3.2's bundle; keep the page well-formed
            raise ValueError("the meshcat bundle contains '</script' and cannot be inlined")
        bundle = f"<script>\n{text}\n</script>"
    blobs = [base64.b64encode(pack(c)).decode("ascii") for c in commands]
    return _PAGE.format(
        csp=_CSP_LIVE if live else _CSP_FILE,
        title=_escape_html(title),
        caption=_escape_html(caption),
        commands=json.dumps(blobs),
        view=json.dumps(page_view(target_three, follow_path, live)),
        bundle=bundle,
    )


def page_view(target_three: list[float], follow_path: str | None, live: bool) -> dict:
    """The page's view settings (the ``leg-pin-view`` JSON): orbit target, followed node, live."""
    return {"target": [float(x) for x in target_three], "follow": follow_path, "live": live}


def embedded_view(html: str) -> dict:
    """The view settings embedded in a page written by :func:`page` (for inspection and tests)."""
    return json.loads(_element_text(html, '<script type="application/json" id="leg-pin-view">'))


def embedded_caption(html: str) -> str:
    """The caption of a page written by :func:`page`, unescaped (for inspection and tests)."""
    text = _element_text(html, '<div id="leg-pin-caption">', "</div>")
    return text.replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&")


def _element_text(html: str, start_tag: str, end_tag: str = "</script>") -> str:
    start = html.index(start_tag) + len(start_tag)
    return html[start : html.index(end_tag, start)]


def embedded_commands(html: str) -> list[dict]:
    """The commands embedded in a page written by :func:`page` (for inspection and tests)."""
    text = _element_text(html, '<script type="application/json" id="leg-pin-commands">')
    return [unpack(base64.b64decode(b)) for b in json.loads(text)]
