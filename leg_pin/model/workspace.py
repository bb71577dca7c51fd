"""Workspace of the foot (paper section 1.3, Fig. 3): sampling, extent and figure."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._util.atomic import save_figure
from .._util.figures import legend_outside
from ..errors import WorkspaceError
from .kinematics import forward_kinematics, reachable, within_limits
from .params import LegParameters, resolve_parameters

#: Most samples per cylinder stroke of :func:`sample_workspace` (MAX_GRID^3 = 1e6 poses, about 1 s
#: and 0.8 GB): bounds its time and memory.
MAX_GRID = 100


@dataclass(frozen=True)
class Workspace:
    """Sampled workspace.

    Attributes:
        foot: Reachable foot points in the hip frame, (M, 3) [m].
        lengths: Their cylinder lengths (l2, l4, l8), (M, 3) [m].
        grid_size: Samples per cylinder-length axis of the grid that produced them.
        fraction_reachable: Share of the stroke cube whose pose respects every limit.
    """

    foot: np.ndarray
    lengths: np.ndarray
    grid_size: int
    fraction_reachable: float

    def extent(self) -> dict[str, tuple[float, float]]:
        """(min, max) of the foot coordinates along X, Y and Z [m].

        Returns:
            Axis name -> (min, max) [m].

        Raises:
            WorkspaceError: No sample is reachable (the extent of nothing is undefined).
        """
        if len(self.foot) == 0:
            raise WorkspaceError(
                f"no reachable foot point on the {self.grid_size}^3 stroke grid: "
                "every pose breaks a joint limit (use a finer grid)"
            )
        lo, hi = self.foot.min(axis=0), self.foot.max(axis=0)
        return {axis: (float(lo[i]), float(hi[i])) for i, axis in enumerate("xyz")}


def sample_workspace(grid_size: int = 40, params: LegParameters | None = None) -> Workspace:
    """Sample the stroke cube [stroke_min, stroke_max]^3 on a regular grid.

    Keep the reachable poses.

    A pose is kept if it respects every limit (theta, phi, both assembly modes).

    Args:
        grid_size: Samples per cylinder (grid_size^3 in all), an integer in [2, MAX_GRID].
        params: Leg parameters (default: the packaged ones).

    Returns:
        The reachable samples (possibly none on a coarse grid: see :meth:`Workspace.extent`).

    Raises:
        WorkspaceError: ``grid_size`` is not an integer in [2, :data:`MAX_GRID`].
    """
    if (
        isinstance(grid_size, bool)
        or not isinstance(grid_size, int)
        or not 2 <= grid_size <= MAX_GRID
    ):
        raise WorkspaceError(f"grid_size must be an integer in [2, {MAX_GRID}], got {grid_size!r}")
    params = resolve_parameters(params)
    lim = params.limits
    axis = np.linspace(lim.stroke_min, lim.stroke_max, grid_size)
    lengths = np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), axis=-1).reshape(-1, 3)
    pose = forward_kinematics(lengths, params, check=False)
    ok = within_limits(pose, params)
    return Workspace(pose.foot[ok], lengths[ok], grid_size, float(ok.mean()))


def plane_slice(
    x_m: np.ndarray, z_m: np.ndarray, y_m: float = 0.0, params: LegParameters | None = None
) -> np.ndarray:
    """Reachability on a grid of the plane y = y_m: boolean (len(x_m), len(z_m))."""
    x, z = np.meshgrid(np.asarray(x_m, float), np.asarray(z_m, float), indexing="ij")
    points = np.stack([x.ravel(), np.full(x.size, float(y_m)), z.ravel()], axis=-1)
    return reachable(points, params).reshape(x.shape)


def plot_workspace(workspace: Workspace, path: Path, params: LegParameters | None = None) -> None:
    """Write the Fig. 3 analogue: a 3-D scatter of the workspace and its phi = 0 slice.

    Args:
        workspace: The sampled workspace (foot points in the hip frame).
        path: Destination ``.png``, ``.pdf`` or ``.svg`` (by its extension); its folder must exist.
        params: Leg parameters of the slice and the nominal stance point (default: the packaged
            ones).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    params = resolve_parameters(params)
    fig = plt.figure(figsize=(12, 5.5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    pts = workspace.foot
    step = max(1, len(pts) // 6000)
    ax.scatter(
        pts[::step, 0], pts[::step, 1], pts[::step, 2], s=1, c=pts[::step, 2], cmap="viridis"
    )
    ax.set_xlabel("foot position X [m]")
    ax.set_ylabel("foot position Y [m]")
    ax.set_zlabel("foot position Z [m]")
    ax.set_title(
        f"Foot workspace in the hip frame ({len(pts)} of {workspace.grid_size**3} stroke-grid "
        "samples; colour: Z)"
    )
    ax2 = fig.add_subplot(1, 2, 2)
    x = np.linspace(-0.85, 0.85, 341)
    z = np.linspace(-1.1, -0.1, 201)
    inside = plane_slice(x, z, 0.0, params)
    ax2.contourf(x, z, inside.T.astype(float), levels=[0.5, 1.5], colors=["tab:blue"], alpha=0.6)
    ax2.plot([0.0], [-params.nominal_height], "k+", markersize=12, label="nominal stance point")
    ax2.set_aspect("equal")
    ax2.set_xlabel("foot position X (hip frame) [m]")
    ax2.set_ylabel("foot position Z (hip frame) [m]")
    ax2.set_title("Slice Y = 0 (phi = 0): reachable region (shaded)")
    legend_outside(ax2, "below")
    ax2.grid(True, alpha=0.3)
    fig.subplots_adjust(left=0.02, right=0.98, top=0.9, bottom=0.16, wspace=0.15)
    save_figure(fig, path)
    plt.close(fig)
