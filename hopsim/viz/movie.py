"""Frames (RGB arrays of one size) to files: an endlessly looping GIF with one
palette for all frames (Pillow), and an H.264 MP4 by piping raw frames to
ffmpeg."""

from __future__ import annotations

import subprocess
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np
from PIL import Image


def palette(images: Sequence[np.ndarray]) -> Image.Image:
    """One 255-colour palette (median cut) for frames like ``images``."""
    return Image.fromarray(np.vstack(images)).quantize(255, method=Image.Quantize.MEDIANCUT)


def write_gif(frames: Iterable[np.ndarray], palette: Image.Image, path: Path, fps: int) -> None:
    """``frames`` mapped onto ``palette`` (no dithering: flat colours stay
    flat) as an endlessly looping GIF. Pillow's palette optimisation is off:
    it would cost a third of the writing for a tenth of the size."""
    images = [
        Image.fromarray(f).quantize(palette=palette, dither=Image.Dither.NONE) for f in frames
    ]
    images[0].save(
        path,
        save_all=True,
        append_images=images[1:],
        duration=int(1000 / fps),
        loop=0,
        optimize=False,
    )


def write_mp4(frames: Iterable[np.ndarray], path: Path, fps: int) -> None:
    """``frames`` piped to ffmpeg as raw RGB and encoded as H.264 (padded to
    even sizes, as yuv420p needs); raises if ffmpeg fails."""
    frames = iter(frames)
    first = next(frames)
    h, w, _ = first.shape
    cmd = ["ffmpeg", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24"]
    cmd += ["-s", f"{w}x{h}", "-r", str(fps), "-i", "-", "-c:v", "libx264"]
    cmd += ["-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", str(path)]
    with subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE) as proc:
        assert proc.stdin is not None and proc.stderr is not None
        for f in (first, *frames):
            proc.stdin.write(f.tobytes())
        proc.stdin.close()
        err = proc.stderr.read().decode(errors="replace")
    if proc.returncode:
        raise RuntimeError(f"ffmpeg exited with {proc.returncode}: {err.strip()}")
