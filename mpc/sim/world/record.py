"""Simulation stage: record a run as an animated GIF from a fixed camera (ER_TINY_RENDERER).

The tiny renderer needs no GPU or display and works in DIRECT mode with explicit view and
projection matrices. Frames are taken every 1/fps simulated seconds, so a recording shows the
run at real-time speed whatever the wall time; rendering never changes the physics.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from mpc.sim.world.scene import DEFAULT_CAMERA
from mpc.sim.world.world import World, pb

MAX_FRAMES = 3000
SUFFIXES = (".gif",)  # what --record can write


class Recorder:
    """Grabs frames of `world` from the camera `camera` (scene.camera_of) and writes a GIF."""

    def __init__(self, world: World, path: str | Path, camera: Mapping[str, Any]) -> None:
        self.world = world
        self.path = Path(path)
        cam = {**DEFAULT_CAMERA, **dict(camera)}
        self.width, self.height = int(cam["width"]), int(cam["height"])
        self.fps = float(cam["fps"])
        self.period = max(1, round(1.0 / (self.fps * world.dt)))
        self.view = pb.computeViewMatrixFromYawPitchRoll(
            cameraTargetPosition=[float(v) for v in cam.get("target", [0.2, 0.55, 0.1])],
            distance=float(cam["distance"]), yaw=float(cam["yaw"]), pitch=float(cam["pitch"]),
            roll=0.0, upAxisIndex=2)
        self.projection = pb.computeProjectionMatrixFOV(
            fov=50.0, aspect=self.width / self.height, nearVal=0.05, farVal=5.0)
        self.frames: list[Any] = []
        self.captions: list[str] = []
        self.caption = ""

    def due(self, tick: int) -> bool:
        """Whether a frame is taken at physics tick `tick`."""
        return tick % self.period == 0 and len(self.frames) < MAX_FRAMES

    def capture(self, caption: str | None = None) -> None:
        """Render one frame, captioned with the simulated time and `caption` (default: the
        current state's name, which the runner keeps in `self.caption`)."""
        from PIL import Image

        _, _, rgba, _, _ = self.world.client.getCameraImage(
            self.width, self.height, viewMatrix=self.view, projectionMatrix=self.projection,
            renderer=pb.ER_TINY_RENDERER, shadow=0)
        pixels = np.reshape(np.asarray(rgba, dtype=np.uint8), (self.height, self.width, 4))
        self.frames.append(Image.fromarray(pixels[:, :, :3], "RGB"))
        label = self.caption if caption is None else caption
        self.captions.append(f"{self.world.time:6.2f} s  {label}".rstrip())

    def save(self) -> Path:
        """Write the GIF (one frame per 1/fps s, looping) by the output rule of mpc.fileio;
        returns its path."""
        import io

        from PIL import Image, ImageDraw

        from mpc.fileio import write_atomic

        if not self.frames:
            self.capture()
        frames = []
        for image, caption in zip(self.frames, self.captions, strict=True):
            if caption:
                draw = ImageDraw.Draw(image)
                draw.rectangle([0, 0, self.width, 14], fill=(255, 255, 255))
                draw.text((4, 2), caption, fill=(0, 0, 0))
            frames.append(image.quantize(colors=128, method=Image.Quantize.MEDIANCUT, dither=0))
        buf = io.BytesIO()
        frames[0].save(buf, format="GIF", save_all=True, append_images=frames[1:],
                       duration=round(1000.0 / self.fps), loop=0, optimize=False)
        write_atomic(self.path, buf.getvalue())
        return self.path
