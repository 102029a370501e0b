"""One check for a figure a command wrote: it decodes as an image of a figure's size with
more than one colour in it (a file's size alone says nothing of what it shows)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.image import imread


def assert_figure(path: str | Path, *, min_pixels: tuple[int, int] = (200, 300)) -> np.ndarray:
    """``path`` decodes (PNG), is at least ``min_pixels`` (rows, columns), and is not blank:
    some pixels differ from the background by more than 10 % of full scale.  Returns the
    pixels."""
    pixels = imread(str(path))
    rows, cols = pixels.shape[:2]
    assert rows >= min_pixels[0] and cols >= min_pixels[1], (path, pixels.shape)
    background = np.median(pixels.reshape(-1, pixels.shape[-1]) if pixels.ndim == 3 else pixels.ravel(), axis=0)
    assert np.max(np.abs(pixels - background)) > 0.1, f"{path} is blank"
    return pixels
