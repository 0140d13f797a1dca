"""A run as a video: frames rendered offscreen (:mod:`vibro.ui.render`) while it runs, encoded
by the ffmpeg that the ``imageio-ffmpeg`` package ships (H.264 in an MP4, yuv420p, so that
browsers and slide software play it).

``speed`` is simulated seconds per second of video: 1 plays in real time; a vibration of 50 Hz
needs about 0.05 for each period to show in ~12 frames at 30 fps (at real time it aliases).
"""

from __future__ import annotations

import sys

import numpy as np

from vibro.errors import VibroError

SUFFIXES = (".mp4",)


class VideoRecorder:
    """Call it with the run's ``MjData`` every ``steps_per_frame`` steps (``Simulation.run``'s
    ``watch``); ``close()`` finishes the file."""

    def __init__(self, path: str, view, fps: float, speed: float, dt: float, duration_s: float,
                 label: str = "", metadata: str = ""):
        import imageio_ffmpeg

        self.path, self.view, self.label = path, view, label
        self.steps_per_frame = max(1, int(round(speed / (fps * dt))))
        self.speed = self.steps_per_frame * dt * fps           # as taken, after rounding to whole steps
        self.frames = int(round(duration_s / dt)) // self.steps_per_frame + 1
        width, height = view.renderer.width, view.renderer.height
        params = ["-metadata", f"comment={metadata}"] if metadata else None
        self._writer = imageio_ffmpeg.write_frames(path, (width, height), fps=fps, codec="libx264",
                                                   macro_block_size=2, quality=7, output_params=params)
        try:
            self._writer.send(None)   # starts ffmpeg
        except Exception as exc:
            raise VibroError(f"--video {path}: ffmpeg could not start ({exc})") from None
        self.written = 0
        self._bar = None
        if sys.stderr.isatty() and self.frames >= 100:
            from tqdm import tqdm

            self._bar = tqdm(total=self.frames, unit="frame", desc=f"video {path}", leave=False, position=1)

    def __call__(self, data) -> None:
        picture = self.view.frame(data)
        if self.label:
            picture = _labelled(picture, f"t = {data.time:7.3f} s  {self.label}")
        try:
            self._writer.send(np.ascontiguousarray(picture))
        except (OSError, RuntimeError) as exc:
            raise VibroError(f"--video {self.path}: encoding stopped after {self.written} frames ({exc})") from None
        self.written += 1
        if self._bar is not None:
            self._bar.update(1)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
        try:
            self._writer.close()
        except (OSError, RuntimeError) as exc:
            raise VibroError(f"--video {self.path}: ffmpeg could not finish the file ({exc})") from None
        self.view.close()


def _labelled(picture: np.ndarray, text: str) -> np.ndarray:
    """The frame with ``text`` in its top-left corner (white on a dark band)."""
    from PIL import Image, ImageDraw, ImageFont

    image = Image.fromarray(picture)
    draw = ImageDraw.Draw(image)
    size = max(12, picture.shape[0] // 30)
    try:
        font = ImageFont.load_default(size=size)
    except TypeError:   # Pillow < 10.1: one bitmap size
        font = ImageFont.load_default()
    left, top, right, bottom = draw.textbbox((8, 6), text, font=font)
    draw.rectangle((left - 4, top - 3, right + 4, bottom + 3), fill=(0, 0, 0))
    draw.text((8, 6), text, fill=(255, 255, 255), font=font)
    return np.asarray(image)


def read_frames(path: str) -> tuple[dict, list[np.ndarray]]:
    """The metadata ffmpeg reports and every frame of a video (for checks)."""
    import imageio_ffmpeg

    reader = imageio_ffmpeg.read_frames(path)
    meta = next(reader)
    width, height = meta["size"]
    frames = [np.frombuffer(raw, dtype=np.uint8).reshape(height, width, 3) for raw in reader]
    return meta, frames
