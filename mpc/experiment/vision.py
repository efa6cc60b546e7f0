"""Experiment stage: the simulated depth camera of Sec. 5.2 and its point-cloud pipeline.

A camera looking down (ER_TINY_RENDERER: no GPU), depth with Gaussian noise, back-projected
to task-frame points; a pass-through filter (a box of the task frame), the robot's own pixels
removed (a model-based self filter: the robot knows its own body), connected pixels clustered,
and per cluster its bounding box, centroid and principal axis. The grasp campaign's `camera`
estimate and the box-emptying `vision` strategy both use it; neither sees an object's pose.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from mpc.sim.world.world import pb

__all__ = ["Cluster", "DepthCamera", "clusters", "label", "principal_axis"]


class DepthCamera:
    """A pinhole depth camera at `eye` looking at `target` (`up` is the image's up)."""

    def __init__(self, eye: Sequence[float], target: Sequence[float], *,
                 up: Sequence[float] = (0.0, 1.0, 0.0), fov: float = 40.0, size: int = 128,
                 near: float = 0.3, far: float = 1.5, noise: float = 0.002) -> None:
        self.size, self.near, self.far, self.noise = size, near, far, noise
        self.view = pb.computeViewMatrix(list(eye), list(target), list(up))
        self.proj = pb.computeProjectionMatrixFOV(fov, 1.0, near, far)
        self._inv = np.linalg.inv(np.asarray(self.proj).reshape(4, 4).T @
                                  np.asarray(self.view).reshape(4, 4).T)

    def shot(self, client: Any, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """One image: task-frame points (size x size x 3, with depth noise) and the body id
        each pixel shows (used only to remove the robot's own pixels)."""
        n, near, far = self.size, self.near, self.far
        _, _, _, depth, seg = client.getCameraImage(n, n, self.view, self.proj,
                                                    renderer=pb.ER_TINY_RENDERER)
        d = np.asarray(depth, dtype=float).reshape(n, n)
        lin = far * near / (far - (far - near) * d) + rng.normal(0.0, self.noise, d.shape)
        d = (far + near - 2 * near * far / lin) / (far - near)  # noisy depth, back to NDC z
        u, v = np.meshgrid((np.arange(n) + 0.5) / n * 2 - 1, 1 - (np.arange(n) + 0.5) / n * 2)
        ndc = np.stack([u, v, d, np.ones_like(d)], axis=-1).reshape(-1, 4)
        world = ndc @ self._inv.T
        pts = (world[:, :3] / world[:, 3:]).reshape(n, n, 3)
        return pts, np.asarray(seg).reshape(n, n)


@dataclass(frozen=True)
class Cluster:
    """One cluster's points (N x 3, task frame) and what the planner reads from them."""

    points: np.ndarray

    @property
    def centroid(self) -> np.ndarray:
        return self.points.mean(axis=0)

    def bounds(self, top_quantile: float = 0.95) -> tuple[np.ndarray, np.ndarray]:
        """The bounding box of the points; its top is a high quantile of the heights, not the
        maximum, so a few noisy points (2 mm noise: +-6 mm at 3 sigma) do not raise it."""
        lo, hi = self.points.min(axis=0), self.points.max(axis=0).copy()
        hi[2] = float(np.quantile(self.points[:, 2], top_quantile))
        return lo, hi


def label(mask: np.ndarray) -> list[np.ndarray]:
    """Connected components (4-neighbour) of a boolean image, as boolean masks."""
    seen = np.zeros_like(mask, dtype=bool)
    out = []
    h, w = mask.shape
    for i, j in zip(*np.nonzero(mask), strict=True):
        if seen[i, j]:
            continue
        comp = np.zeros_like(mask, dtype=bool)
        queue = deque([(i, j)])
        seen[i, j] = True
        while queue:
            a, b = queue.popleft()
            comp[a, b] = True
            for da, db in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                p, q = a + da, b + db
                if 0 <= p < h and 0 <= q < w and mask[p, q] and not seen[p, q]:
                    seen[p, q] = True
                    queue.append((p, q))
        out.append(comp)
    return out


def clusters(points: np.ndarray, mask: np.ndarray, min_pixels: int = 20) -> list[Cluster]:
    """The connected regions of `mask` with at least `min_pixels` pixels, as clusters."""
    return [Cluster(points[lab]) for lab in label(mask) if lab.sum() >= min_pixels]


def principal_axis(points: np.ndarray) -> tuple[float, float, float]:
    """PCA of the points' x, y: (angle of the major axis in degrees, in (-90, 90]; extent
    along it; extent across it), the extents as 2 standard deviations either way."""
    xy = np.asarray(points, float)[:, :2]
    centred = xy - xy.mean(axis=0)
    values, vectors = np.linalg.eigh(np.cov(centred.T) if len(xy) > 1 else np.eye(2))
    major = vectors[:, int(np.argmax(values))]
    angle = float(np.degrees(np.arctan2(major[1], major[0])))
    if angle <= -90.0:
        angle += 180.0
    elif angle > 90.0:
        angle -= 180.0
    stds = np.sqrt(np.maximum(values, 0.0))
    return angle, float(4 * stds.max()), float(4 * stds.min())
