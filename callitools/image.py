"""From a character image to data points (thesis sections 3.1, 3.2 and 4.1).

Pipeline: load -> grayscale in [0, 1] -> binarize (Otsu) -> thin (scikit-image
``skeletonize``, the thesis used MATLAB's ``bwmorph(..., 'thin')``) -> data
points (Algorithm 1) and a thickness map (Euclidean distance transform).

Coordinates: a pixel ``img[r, c]`` becomes the data point ``[x, y] = [c, r]``
(x to the right, y downwards).

NOTE: minimal first version; hardening (file formats, refusals, limits) follows.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import ImageError


@dataclass(frozen=True, eq=False)
class CharacterImage:
    """A character image and what the pipeline derives from it.

    Attributes
    ----------
    gray : ndarray of float, shape (H, W)
        Intensity in [0, 1], 0 = ink, 1 = paper (after any inversion).
    ink : ndarray of bool, shape (H, W)
        True on ink pixels (binarized).
    skeleton : ndarray of bool, shape (H, W)
        One-pixel-wide thinned ink (section 3.1).
    thickness : ndarray of float, shape (H, W)
        Distance from each ink pixel to the nearest paper pixel, in pixels
        (the local ink radius, section 4.1); 0 on paper.
    """

    gray: NDArray[np.float64]
    ink: NDArray[np.bool_]
    skeleton: NDArray[np.bool_]
    thickness: NDArray[np.float64]

    @property
    def shape(self) -> tuple[int, int]:
        return self.ink.shape  # type: ignore[return-value]

    @property
    def points(self) -> NDArray[np.float64]:
        """Skeleton data points (Algorithm 1), shape (n, 2), ``[x, y]``."""
        return to_points(self.skeleton)

    def width_at(self, xy: NDArray[np.float64]) -> NDArray[np.float64]:
        """Full ink width (2 x radius) at points ``xy`` of shape (N, 2), nearest pixel."""
        xy = np.asarray(xy, dtype=float)
        h, w = self.shape
        c = np.clip(np.rint(xy[:, 0]).astype(int), 0, w - 1)
        r = np.clip(np.rint(xy[:, 1]).astype(int), 0, h - 1)
        return 2.0 * self.thickness[r, c]


def to_gray(source: Any) -> NDArray[np.float64]:
    """Load ``source`` (path, PIL image or array) as float grayscale in [0, 1], shape (H, W)."""
    if isinstance(source, (str, Path)):
        from PIL import Image

        try:
            with Image.open(source) as im:
                source = np.asarray(im.convert("L"), dtype=float) / 255.0
        except FileNotFoundError as exc:
            raise ImageError(f"no such file: {source}") from exc
        except OSError as exc:
            raise ImageError(f"cannot read {source} as an image: {exc}") from exc
    arr = np.asarray(source)
    if arr.ndim == 3:
        arr = arr[..., :3].mean(axis=2)
    if arr.ndim != 2:
        raise ImageError(f"expected a 2-D image, got an array of shape {arr.shape}")
    if arr.dtype == np.uint8:
        return arr.astype(float) / 255.0
    if arr.dtype == np.uint16:
        return arr.astype(float) / 65535.0
    return np.clip(arr.astype(float), 0.0, 1.0)


def binarize(gray: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Ink mask by Otsu's threshold (dark ink), shape (H, W)."""
    from skimage.filters import threshold_otsu

    if np.ptp(gray) == 0:
        raise ImageError("the image is a single flat colour: it holds no character")
    return gray < threshold_otsu(gray)


def thin(ink: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """One-pixel-wide skeleton of the ink (section 3.1), shape (H, W)."""
    from skimage.morphology import skeletonize

    return skeletonize(ink)


def to_points(mask: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Algorithm 1 (Image to Data Points): coordinates of set pixels, row by row.

    Returns
    -------
    points : ndarray, shape (n, 2)
        ``[x, y] = [column, row]`` of every True pixel, in row-major order.
    """
    r, c = np.nonzero(mask)
    return np.column_stack([c, r]).astype(float)


def thickness_map(ink: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Euclidean distance transform of the ink (section 4.1), shape (H, W)."""
    from scipy.ndimage import distance_transform_edt

    return distance_transform_edt(ink)


def load_character(source: Any) -> CharacterImage:
    """Load a character and derive ink, skeleton and thickness (sections 3.1, 3.2, 4.1)."""
    gray = to_gray(source)
    ink = binarize(gray)
    return CharacterImage(gray=gray, ink=ink, skeleton=thin(ink), thickness=thickness_map(ink))
