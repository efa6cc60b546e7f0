"""Simulation stage: record a run as an animated GIF from a fixed camera (ER_TINY_RENDERER).

The tiny renderer needs no GPU or display and works in DIRECT mode with explicit view and
projection matrices. Frames are taken every 1/fps simulated seconds, so a recording shows the
run at real-time speed whatever the wall time; rendering never changes the physics.

Frames are streamed: each one is captioned, quantized and appended to a temporary GIF beside
the output as it is taken (Pillow's GIF header and frame encoders), so memory holds one frame
whatever the run's length; `save` finishes the file and puts it in place by the output rule of
mpc.fileio (atomic replace, or written through for a pipe or device). `check_limits` refuses,
before the run, a run that could take more than MAX_FRAMES frames; the scene schema bounds a
frame to 1920 x 1080.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import IO, Any

import numpy as np

from mpc.diagnostics import (
    RECORD_TOO_MANY_FRAMES,
    Diagnostic,
    DiagnosticError,
    Span,
)
from mpc.sim.world.scene import DEFAULT_CAMERA
from mpc.sim.world.world import World, pb

MAX_FRAMES = 3600  # a frame count the recording may reach: 6 min at 10 fps, 1 min at 60 fps
SUFFIXES = (".gif",)  # what --record can write
CAPTION_HEIGHT = 14  # px: the white band with the time and state


def check_limits(camera: Mapping[str, Any], max_time: float, where: str = "--record") -> None:
    """DiagnosticError (MPC861) when recording `max_time` s with `camera` (the scene's settings
    over DEFAULT_CAMERA) could take more than MAX_FRAMES frames. (The frame size is bounded by
    schemas/scene.schema.json: 1920 x 1080 at most.)"""
    fps = float({**DEFAULT_CAMERA, **dict(camera)}["fps"])
    frames = int(max_time * fps) + 1
    if frames > MAX_FRAMES:
        raise DiagnosticError(Diagnostic(
            RECORD_TOO_MANY_FRAMES, f"recording up to {max_time:g} s at {fps:g} fps takes up to "
            f"{frames:,} frames; recordings are limited to {MAX_FRAMES:,}", Span.of_file(where),
            f"lower --max-time to {MAX_FRAMES / fps:g} s or less, or camera.fps in the scene"))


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
        self.frames = 0  # taken so far
        self.caption = ""
        self._file: IO[bytes] | None = None
        self._tmp: Path | None = None
        self._previous: Any = None  # the last frame (RGB): each frame is cropped to what changed

    def due(self, tick: int) -> bool:
        """Whether a frame is taken at physics tick `tick`."""
        return tick % self.period == 0 and self.frames < MAX_FRAMES

    def capture(self, caption: str | None = None) -> None:
        """Render one frame, captioned with the simulated time and `caption` (default: the
        current state's name, which the runner keeps in `self.caption`), and append it."""
        from PIL import Image, ImageDraw

        _, _, rgba, _, _ = self.world.client.getCameraImage(
            self.width, self.height, viewMatrix=self.view, projectionMatrix=self.projection,
            renderer=pb.ER_TINY_RENDERER, shadow=0)
        pixels = np.reshape(np.asarray(rgba, dtype=np.uint8), (self.height, self.width, 4))
        image = Image.fromarray(pixels[:, :, :3], "RGB")
        label = self.caption if caption is None else caption
        text = f"{self.world.time:6.2f} s  {label}".rstrip()
        if text:
            draw = ImageDraw.Draw(image)
            draw.rectangle([0, 0, self.width, CAPTION_HEIGHT], fill=(255, 255, 255))
            draw.text((4, 2), text, fill=(0, 0, 0))
        self._append(image)
        self.frames += 1

    def _append(self, image: Any) -> None:
        """Write `image` as the next frame, cropped to where it differs from the previous one
        (as Pillow does when it saves a whole GIF): the rest of the previous frame stays."""
        from PIL import GifImagePlugin, Image, ImageChops

        duration = round(1000.0 / self.fps)
        box = (0, 0, self.width, self.height)
        if self._previous is not None:
            box = ImageChops.difference(image, self._previous).getbbox() or (0, 0, 1, 1)
        frame = image.crop(box).quantize(colors=128, method=Image.Quantize.MEDIANCUT, dither=0)
        if self._file is None:
            self._open()
            assert self._file is not None
            # the first frame is whole, so the header takes the screen size from it
            header, _ = GifImagePlugin.getheader(frame, info={"loop": 0, "duration": duration})
            self._file.write(b"".join(header))
        data = GifImagePlugin.getdata(frame, offset=box[:2], duration=duration,
                                      include_color_table=True)
        self._file.write(b"".join(data))
        self._previous = image

    def _open(self) -> None:
        """The temporary GIF: beside the output (so `save` renames it into place), or in the
        temporary directory for an output that is written through (a pipe or device)."""
        from mpc.fileio import write_error, writes_through

        here = None if writes_through(self.path) else Path(os.path.realpath(self.path)).parent
        try:  # a directory the checks let through but that takes no file (/sys, /proc): MPC404
            fd, tmp = tempfile.mkstemp(prefix=f".{self.path.name}.", suffix=".tmp", dir=here)
        except OSError as err:
            raise write_error(self.path, err) from err
        self._file, self._tmp = os.fdopen(fd, "wb"), Path(tmp)

    def save(self) -> Path:
        """Finish the GIF (one frame per 1/fps s, looping) and put it at its path by the output
        rule of mpc.fileio; returns its path."""
        from mpc.fileio import check_output, writes_through

        if self.frames == 0:
            self.capture()
        assert self._file is not None and self._tmp is not None
        try:
            self._file.write(b";")  # the GIF trailer
            self._file.flush()
            os.fsync(self._file.fileno())
            self._file.close()
            check_output(self.path)
            if writes_through(self.path):
                with open(self._tmp, "rb") as src, open(self.path, "wb") as dst:
                    shutil.copyfileobj(src, dst)
            else:
                self._tmp.chmod(0o644)
                os.replace(self._tmp, os.path.realpath(self.path))
        finally:
            self.discard()
        return self.path

    def discard(self) -> None:
        """Remove the temporary GIF (a run that ended in an error writes no recording)."""
        if self._file is not None and not self._file.closed:
            self._file.close()
        if self._tmp is not None:
            self._tmp.unlink(missing_ok=True)
        self._file, self._tmp = None, None
