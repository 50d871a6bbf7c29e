"""From a character image to data points (thesis sections 3.1, 3.2 and 4.1).

The pipeline, one function per step, all called by :func:`load_character`:

1. :func:`to_gray` -- read a path, a PIL image or an array as gray levels in
   [0, 1] (0 = black). Transparent paper is composited on white; 16-bit, float
   and bool images are scaled. Files are checked *before* they are decoded.
2. :func:`ink_polarity` -- ink darker than paper (``"dark"``, the default
   expectation) or white on black (``"light"``), decided from the colour of the
   page's border (``ink="auto"``), or given by the caller.
3. :func:`binarize` -- Otsu's threshold (or a given one): the ink mask.
4. :func:`clean` -- remove specks (small ink components) and fill pinholes
   (small holes in the ink, e.g. from anti-aliasing or a scan), both relative to
   the page size (:class:`ImageParams`). :func:`check_ink` refuses what is left
   when it cannot be a character (nothing, all ink, noise).
5. :func:`thin` -- the one-pixel skeleton (section 3.1). The thesis used
   MATLAB's ``bwmorph(..., 'thin')``; we use scikit-image's ``skeletonize`` on a
   padded copy, so characters touching the border thin like any other.
6. :func:`to_points` -- Algorithm 1 (Image to Data Points), section 3.2.
7. :func:`thickness_map` -- Euclidean distance transform of the ink: the local
   ink radius that section 4.1 draws as circles.

Coordinates: a pixel ``img[r, c]`` becomes the data point ``[x, y] = [c, r]``
(x to the right, y downwards, the image convention; the thesis's plots show y
upwards).

What is refused (:class:`~callitools.errors.ImageError`, a ``ValueError``,
with what to do): a missing, unreadable, non-image or truncated file; an image
larger than ``ImageParams.max_pixels`` (16 Mpx, e.g. 4096 x 4096, checked from
the file header before decoding, so a 60000 x 60000 PNG costs nothing); a side
shorter than ``ImageParams.min_side`` (16 px); arrays of the wrong shape or
dtype, with NaN, or floats outside [0, 1]; a blank page; a page (almost) all
ink; noise that leaves no character.

Big scans: ``load_character(..., max_size=512)`` reduces the image (area
average) so its longer side is at most 512 px *before* any processing; every
coordinate (points, strokes, widths) is then in pixels of the reduced image,
and ``CharacterImage.scale`` (reduced px per original px) converts back.
Without ``max_size`` nothing is resized.
"""
from __future__ import annotations

import struct
import warnings
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import ImageError

InkPolarity = Literal["auto", "dark", "light"]


@dataclass(frozen=True)
class ImageParams:
    """Limits and cleaning thresholds of the image stage.

    Thesis section 3.1 and Algorithm 1 (the thesis gives no numbers).

    Attributes
    ----------
    max_pixels : int
        Largest image processed, in pixels (16 Mpx = 4096 x 4096). Checked from
        the file header before decoding, and on arrays.
    min_side : int
        Smallest side (px) that can hold a stroke.
    min_contrast : float
        A page whose gray levels span less than this (in [0, 1]) is blank.
    speck_fraction, speck_of_largest, min_speck_px : float, float, int
        Ink components of at most ``max(min_speck_px, min(speck_fraction * H * W,
        speck_of_largest * A))`` pixels, ``A`` the largest component's area, are
        specks and removed (20 px on a 256 x 256 page; a small character on a
        big page keeps its small strokes).
    hole_fraction, hole_of_ink, min_hole_px : float, float, int
        Holes in the ink of at most ``max(min_hole_px, min(hole_fraction * H * W,
        hole_of_ink * I))`` pixels, ``I`` the ink area, are pinholes and filled
        (6 px on a 256 x 256 page); the counters of ㅇ or 口 are far larger.
    max_ink_fraction : float
        More ink than this fraction of the page is not a character on paper.
    max_components : int
        More separate ink pieces than this (after removing specks) is noise.
    max_skeleton_ends : int
        More skeleton end points than this is noise (the 150 strokebench dev
        characters have at most 44 at 128-512 px).
    border_px : int
        Width of the page border that decides the paper colour (``ink="auto"``).
    pad : int
        Extra margin (px) added around the page before thinning and the
        distance transform (on top of what ink at the border needs).
    """

    max_pixels: int = 4096 * 4096
    min_side: int = 16
    min_contrast: float = 0.1
    speck_fraction: float = 3e-4
    speck_of_largest: float = 0.02
    min_speck_px: int = 4
    hole_fraction: float = 1e-4
    hole_of_ink: float = 0.002
    min_hole_px: int = 2
    max_ink_fraction: float = 0.6
    max_components: int = 64
    max_skeleton_ends: int = 200
    border_px: int = 2
    pad: int = 2


DEFAULT_PARAMS = ImageParams()


@dataclass(frozen=True, eq=False)
class CharacterImage:
    """A character image and what the pipeline derives from it.

    Attributes
    ----------
    gray : ndarray of float, shape (H, W)
        Intensity in [0, 1], 0 = ink, 1 = paper (after any inversion).
    ink : ndarray of bool, shape (H, W)
        True on ink pixels (binarized and cleaned).
    skeleton : ndarray of bool, shape (H, W)
        One-pixel-wide thinned ink (section 3.1).
    thickness : ndarray of float, shape (H, W)
        Distance from each ink pixel to the nearest paper pixel, in pixels
        (the local ink radius, section 4.1); 0 on paper.
    threshold : float
        The gray level that separated ink (below) from paper; NaN if unknown.
    inverted : bool
        True if the source was white ink on a dark page (then ``gray`` is the
        inverted source).
    scale : float
        Pixels of these arrays per pixel of the source (1.0 unless ``max_size``
        reduced the image): source coordinates are ``xy / scale``.
    """

    gray: NDArray[np.float64]
    ink: NDArray[np.bool_]
    skeleton: NDArray[np.bool_]
    thickness: NDArray[np.float64]
    threshold: float = float("nan")
    inverted: bool = False
    scale: float = 1.0

    @property
    def shape(self) -> tuple[int, int]:
        """``(H, W)`` in pixels."""
        return self.ink.shape  # type: ignore[return-value]

    @property
    def points(self) -> NDArray[np.float64]:
        """Skeleton data points (Algorithm 1), shape (n, 2), ``[x, y]``."""
        return to_points(self.skeleton)

    @property
    def ink_points(self) -> NDArray[np.float64]:
        """Data points of the *unthinned* ink, shape (m, 2), ``[x, y]`` (Fig. 3.1)."""
        return to_points(self.ink)

    def width_at(self, xy: ArrayLike, *, radius: int = 1) -> NDArray[np.float64]:
        """Full ink width (2 x the thickness map) at points ``xy``.

        Parameters
        ----------
        xy : array_like, shape (N, 2) or (2,)
            ``[x, y]`` in pixels; rounded to the nearest pixel, clipped to the image.
        radius : int
            Take the largest thickness within ``radius`` pixels (a square window),
            so a smooth trajectory (GMR) that runs a pixel beside the skeleton
            still gets the stroke's width, not the smaller one near its edge.
            ``radius=0`` reads the nearest pixel only.

        Returns
        -------
        ndarray, shape (N,)
            Width in pixels (0 where there is no ink nearby).
        """
        pts = np.atleast_2d(np.asarray(xy, dtype=float))
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise ImageError(f"width_at needs points of shape (N, 2) as [x, y], got shape {np.shape(xy)}")
        if not np.all(np.isfinite(pts)):
            raise ImageError("width_at got NaN or infinite coordinates: pass finite [x, y] pixel positions")
        h, w = self.shape
        c = np.clip(np.rint(pts[:, 0]).astype(int), 0, w - 1)
        r = np.clip(np.rint(pts[:, 1]).astype(int), 0, h - 1)
        best = self.thickness[r, c]
        for dr in range(-radius, radius + 1):
            for dc in range(-radius, radius + 1):
                rr, cc = np.clip(r + dr, 0, h - 1), np.clip(c + dc, 0, w - 1)
                best = np.maximum(best, self.thickness[rr, cc])
        return 2.0 * best

    @classmethod
    def from_ink(cls, ink: ArrayLike, params: ImageParams = DEFAULT_PARAMS) -> CharacterImage:
        """Build from a boolean ink mask (True = ink), as is: no cleaning, no checks."""
        mask = np.asarray(ink, dtype=bool)
        if mask.ndim != 2:
            raise ImageError(f"an ink mask must be 2-D (H, W), got shape {mask.shape}")
        gray = np.where(mask, 0.0, 1.0)
        return cls(gray=gray, ink=mask, skeleton=thin(mask, params=params),
                   thickness=thickness_map(mask, params=params), threshold=0.5)


# ---------------------------------------------------------------- reading
def _check_size(width: int, height: int, params: ImageParams, what: str = "the image") -> None:
    if width * height > params.max_pixels:
        side = int(np.sqrt(params.max_pixels))
        raise ImageError(
            f"{what} is {width} x {height} px ({width * height / 1e6:.1f} Mpx), larger than the limit of "
            f"{params.max_pixels / 1e6:.1f} Mpx (e.g. {side} x {side}): reduce it first (a character needs a few "
            "hundred pixels a side), or raise ImageParams.max_pixels if you really mean it"
        )
    if min(width, height) < params.min_side:
        raise ImageError(
            f"{what} is {width} x {height} px: too small to hold a stroke; a character needs at least "
            f"{params.min_side} px a side (256 px works well)"
        )


_DECODE_ERRORS = (OSError, SyntaxError, ValueError, EOFError, IndexError, TypeError, struct.error, zlib.error)


def _open_path(path: Path, params: ImageParams) -> NDArray[np.float64]:
    from PIL import Image, UnidentifiedImageError

    if not path.exists():
        raise ImageError(f"no such file: {path} (check the path and the current folder)")
    if path.is_dir():
        raise ImageError(f"{path} is a folder, not an image file: pass the path of a PNG or JPEG")
    if not path.is_file():
        raise ImageError(f"{path} is not a regular file (a pipe or a device?): pass the path of a PNG or JPEG")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            with Image.open(path) as im:  # lazy: reads the header only
                _check_size(im.width, im.height, params, what=str(path))
                return _pil_to_array(_upright(im), name=str(path))
    except UnidentifiedImageError as exc:
        raise ImageError(f"{path} is not an image file Pillow can read: pass a PNG, JPEG, BMP, TIFF or GIF") from exc
    except Image.DecompressionBombError as exc:
        side = int(np.sqrt(params.max_pixels))
        raise ImageError(
            f"{path} claims an enormous size, a possible decompression bomb ({exc}); callitools processes at most "
            f"{params.max_pixels / 1e6:.1f} Mpx (e.g. {side} x {side}): reduce the image first"
        ) from exc
    except PermissionError as exc:
        raise ImageError(f"cannot read {path}: permission denied") from exc
    except ImageError:
        raise
    except _DECODE_ERRORS as exc:
        raise ImageError(
            f"{path} is damaged or truncated and cannot be decoded ({type(exc).__name__}: {exc}): "
            "save or download it again"
        ) from exc


def _upright(im: Any) -> Any:
    """Apply a photo's EXIF orientation tag (phones store portrait shots sideways)."""
    from PIL import ImageOps

    try:
        orientation = im.getexif().get(0x0112, 1)
    except _DECODE_ERRORS:
        return im
    return ImageOps.exif_transpose(im) if orientation not in (None, 1) else im


def _pil_to_array(im: Any, name: str = "the image") -> NDArray[np.float64]:
    """Decode a PIL image to gray levels in [0, 1], shape (H, W); alpha composited on white."""
    try:
        im.seek(0)  # first frame of an animation or a multi-page TIFF
    except (AttributeError, EOFError):
        pass
    im.load()
    mode = im.mode
    if mode == "1":
        return np.asarray(im, dtype=float)
    if mode.startswith("I;16"):
        return np.asarray(im, dtype=float) / 65535.0
    if mode == "I":
        arr = np.asarray(im, dtype=float)
        return arr / (255.0 if arr.max(initial=0) <= 255 else 65535.0)
    if mode == "F":
        return _array_to_gray(np.asarray(im, dtype=np.float64), name)
    if mode == "L":
        return np.asarray(im, dtype=float) / 255.0
    has_alpha = mode in ("LA", "La", "PA", "RGBA", "RGBa") or (mode == "P" and "transparency" in im.info)
    im = im.convert("RGBA" if has_alpha else "RGB")
    return _array_to_gray(np.asarray(im), name)


def _luminance(rgb: NDArray[np.float64]) -> NDArray[np.float64]:
    """ITU-R 601 luma, the weights of PIL's ``convert("L")``."""
    return rgb[..., 0] * 0.299 + rgb[..., 1] * 0.587 + rgb[..., 2] * 0.114


def _scaled(arr: NDArray[Any], name: str) -> NDArray[np.float64]:
    """Any numeric array as float in [0, 1] by its dtype's range."""
    if arr.dtype == np.bool_:
        return arr.astype(float)
    if arr.dtype == np.uint8:
        return arr.astype(float) / 255.0
    if arr.dtype == np.uint16:
        return arr.astype(float) / 65535.0
    if np.issubdtype(arr.dtype, np.integer):
        lo, hi = int(arr.min(initial=0)), int(arr.max(initial=0))
        if lo < 0 or hi > 65535:
            raise ImageError(
                f"{name} holds integers from {lo} to {hi}: integer images must be 0..255 or 0..65535 "
                "(convert to uint8, or to float in [0, 1])"
            )
        return arr.astype(float) / (255.0 if hi <= 255 else 65535.0)
    if np.issubdtype(arr.dtype, np.floating):
        out = arr.astype(np.float64)
        if not np.all(np.isfinite(out)):
            raise ImageError(f"{name} contains NaN or infinite values: replace them (e.g. np.nan_to_num) first")
        lo, hi = float(out.min(initial=0.0)), float(out.max(initial=0.0))
        if lo < -1e-6 or hi > 1 + 1e-6:
            raise ImageError(
                f"{name} is a float image with values from {lo:g} to {hi:g}: float images must lie in [0, 1] "
                "(divide 8-bit values by 255)"
            )
        return np.clip(out, 0.0, 1.0)
    raise ImageError(f"{name} has dtype {arr.dtype}: pass a numeric image (uint8, uint16, float in [0, 1] or bool)")


def _array_to_gray(arr: NDArray[Any], name: str = "the array",
                   params: ImageParams | None = None) -> NDArray[np.float64]:
    """An (H, W), (H, W, 1|2|3|4) array as gray levels in [0, 1], alpha composited on white."""
    if arr.ndim == 3 and arr.shape[0] in (1, 2, 3, 4) and arr.shape[-1] > 4:
        raise ImageError(
            f"{name} has shape {arr.shape}, which looks channels-first: pass (H, W) or (H, W, channels), "
            "e.g. np.moveaxis(arr, 0, -1)"
        )
    if arr.ndim == 3 and arr.shape[-1] == 1:
        arr = arr[..., 0]
    if arr.ndim not in (2, 3) or (arr.ndim == 3 and arr.shape[-1] not in (2, 3, 4)):
        raise ImageError(
            f"{name} has shape {arr.shape}: expected a 2-D gray image (H, W) or colour (H, W, 3) / (H, W, 4)"
        )
    if params is not None:  # before any copy: refuse a huge array without touching it
        _check_size(arr.shape[1], arr.shape[0], params, what=f"{name} of shape {arr.shape}")
    values = _scaled(arr, name)
    if values.ndim == 2:
        return values
    color = values[..., :1] if values.shape[-1] == 2 else values[..., :3]
    gray = color[..., 0] if color.shape[-1] == 1 else _luminance(color)
    if values.shape[-1] in (2, 4):
        alpha = values[..., -1]
        composite = alpha * gray + (1.0 - alpha)  # transparent paper on white
        if np.ptp(composite) < DEFAULT_PARAMS.min_contrast <= np.ptp(alpha):
            return 1.0 - alpha  # light ink on transparent paper: the alpha channel is the character
        return composite
    return gray


def to_gray(source: Any, params: ImageParams = DEFAULT_PARAMS) -> NDArray[np.float64]:
    """Read ``source`` as gray levels in [0, 1] (0 = black), shape (H, W).

    Thesis Algorithm 1, input (the character image).

    Parameters
    ----------
    source : str, pathlib.Path, PIL.Image.Image or array_like
        A file (checked and size-limited from its header before decoding), a
        PIL image (any mode; the first frame), or an array of shape (H, W),
        (H, W, 1), (H, W, 2) gray + alpha, (H, W, 3) RGB or (H, W, 4) RGBA with
        dtype uint8, uint16, other integers in 0..65535, float in [0, 1] or bool.
        Transparent paper is composited on white.

    Returns
    -------
    ndarray of float, shape (H, W)
        Not inverted: white ink on black stays light (see :func:`ink_polarity`).
    """
    if isinstance(source, (str, Path)):
        gray = _open_path(Path(source), params)
    elif hasattr(source, "mode") and hasattr(source, "size") and hasattr(source, "getbands"):  # a PIL image
        _check_size(source.size[0], source.size[1], params, what="the PIL image")
        try:
            gray = _pil_to_array(source, name="the PIL image")
        except ImageError:
            raise
        except _DECODE_ERRORS as exc:
            raise ImageError(f"the PIL image cannot be decoded ({type(exc).__name__}: {exc})") from exc
    else:
        if isinstance(source, np.ndarray):
            arr = source
        else:
            try:
                arr = np.asarray(source)
            except (ValueError, TypeError) as exc:
                raise ImageError(f"cannot read {type(source).__name__} as an image: pass a path, a PIL image "
                                 "or a 2-D array") from exc
        gray = _array_to_gray(arr, params=params)
    _check_size(gray.shape[1], gray.shape[0], params)
    return gray


def ink_polarity(gray: ArrayLike, params: ImageParams = DEFAULT_PARAMS) -> Literal["dark", "light"]:
    """Whether the ink is darker (``"dark"``) or lighter (``"light"``) than the paper.

    Thesis Algorithm 1 (which pixels are "below the threshold").

    The paper is the colour of the page's border (a frame ``params.border_px``
    wide): a border mostly darker than Otsu's threshold means white ink on a dark
    page. If the border is mixed (a character running off the page), the
    majority colour of the whole page is the paper.
    """
    g = np.asarray(gray, dtype=float)
    if np.ptp(g) < params.min_contrast:
        return "dark"
    t = _otsu(g)
    b = max(1, min(params.border_px, min(g.shape) // 4))
    frame = np.concatenate([g[:b].ravel(), g[-b:].ravel(), g[b:-b, :b].ravel(), g[b:-b, -b:].ravel()])
    dark_border = float(np.mean(frame < t))
    if dark_border > 0.6:
        return "light"
    if dark_border < 0.4:
        return "dark"
    return "light" if float(np.mean(g < t)) > 0.5 else "dark"


# ---------------------------------------------------------------- binarize, clean, thin
def _otsu(gray: NDArray[np.float64]) -> float:
    from skimage.filters import threshold_otsu

    return float(threshold_otsu(gray))


def binarize(gray: ArrayLike, threshold: float | None = None) -> NDArray[np.bool_]:
    """Ink mask, True where ``gray < threshold`` (dark ink), shape (H, W).

    Parameters
    ----------
    gray : array_like, shape (H, W)
        Gray levels in [0, 1], ink dark.
    threshold : float in (0, 1), optional
        Default: Otsu's threshold (between-class variance maximum). The thesis
        (Algorithm 1, line 5) leaves the threshold open.
    """
    g = np.asarray(gray, dtype=float)
    if g.ndim != 2:
        raise ImageError(f"binarize needs a 2-D gray image, got shape {g.shape}")
    if threshold is None:
        if g.size == 0 or np.ptp(g) == 0:
            raise ImageError("the image is a single flat colour: it holds no character")
        threshold = _otsu(g)
    elif not 0.0 < float(threshold) < 1.0:
        raise ImageError(f"threshold must lie strictly between 0 and 1 (gray levels), got {threshold}")
    return g < float(threshold)


def _component_sizes(mask: NDArray[np.bool_]) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """8-connected labels of the ink and the size of each label (index 0: paper)."""
    from scipy.ndimage import label

    labels, _ = label(mask, structure=np.ones((3, 3), dtype=bool))
    return labels, np.bincount(labels.ravel())


def speck_size(mask: NDArray[np.bool_], params: ImageParams = DEFAULT_PARAMS,
               sizes: NDArray[np.intp] | None = None) -> int:
    """Largest ink component (px) that :func:`clean` removes as a speck (:class:`ImageParams`).

    Runs before the thinning of thesis section 3.1 (not in the thesis itself).
    """
    if sizes is None:
        sizes = _component_sizes(mask)[1]
    largest = int(sizes[1:].max(initial=0))
    page = params.speck_fraction * mask.shape[0] * mask.shape[1]
    return int(max(params.min_speck_px, min(page, params.speck_of_largest * largest)))


def hole_size(mask: NDArray[np.bool_], params: ImageParams = DEFAULT_PARAMS) -> int:
    """Largest hole in the ink (px) that :func:`clean` fills as a pinhole (:class:`ImageParams`).

    Runs before the thinning of thesis section 3.1 (not in the thesis itself).
    """
    page = params.hole_fraction * mask.shape[0] * mask.shape[1]
    return int(max(params.min_hole_px, min(page, params.hole_of_ink * int(mask.sum()))))


def remove_specks(ink: ArrayLike, max_size: int) -> NDArray[np.bool_]:
    """Drop 8-connected ink components of at most ``max_size`` pixels.

    Runs before the thinning of thesis section 3.1 (not in the thesis itself); ``ink`` shape (H, W) bool.
    """
    mask = np.asarray(ink, dtype=bool)
    labels, sizes = _component_sizes(mask)
    if len(sizes) == 1:
        return mask.copy()
    keep = sizes > max_size
    keep[0] = False
    return keep[labels]


def fill_holes(ink: ArrayLike, max_size: int) -> NDArray[np.bool_]:
    """Fill holes in the ink of at most ``max_size`` pixels (pinholes).

    Runs before the thinning of thesis section 3.1 (not in the thesis itself); ``ink`` shape (H, W) bool.

    Ink is 8-connected (as thinning sees it), so paper is 4-connected: a hole is
    paper that no 4-connected path of paper joins to the page around the
    character. That includes a pinhole inside a stroke (anti-aliasing, a scan)
    and the one-pixel notch where two rasterized strokes meet at an angle
    (paper touching the outside only diagonally): thinning would draw a small
    loop around each.
    """
    from scipy.ndimage import label

    mask = np.asarray(ink, dtype=bool)
    paper = np.pad(~mask, 1, constant_values=True)  # the outside joins the paper around the page
    labels, n = label(paper)
    if n <= 1:
        return mask.copy()
    sizes = np.bincount(labels.ravel())
    small = sizes <= max_size
    small[0] = False
    small[labels[0, 0]] = False  # the paper around the character is never a hole
    return mask | small[labels][1:-1, 1:-1]


def clean(ink: ArrayLike, params: ImageParams = DEFAULT_PARAMS) -> NDArray[np.bool_]:
    """Remove specks and fill pinholes, relative to the page and the ink (:class:`ImageParams`).

    Runs before the thinning of thesis section 3.1 (not in the thesis itself); ``ink`` shape (H, W) bool.
    """
    mask = np.asarray(ink, dtype=bool)
    mask = remove_specks(mask, speck_size(mask, params))
    return fill_holes(mask, hole_size(mask, params))


def check_ink(ink: NDArray[np.bool_], params: ImageParams = DEFAULT_PARAMS, *,
              polarity: str = "dark") -> None:
    """Refuse an ink mask that cannot be a character (:class:`ImageError` saying why).

    Thesis section 3.1; ``ink`` shape (H, W) bool.
    """

    n_ink = int(ink.sum())
    if n_ink == 0:
        raise ImageError(
            f"the page is empty: no ink left after removing specks "
            f"(ink taken as {polarity} on {'light' if polarity == 'dark' else 'dark'} paper); "
            "pass an image with a character, or set ink='dark'/'light' if the colours were guessed wrong"
        )
    _, sizes = _component_sizes(ink)
    largest, needed = int(sizes[1:].max()), int(max(4 * params.min_speck_px, params.speck_fraction * ink.size / 10))
    if largest < needed:
        raise ImageError(
            f"the largest piece of ink has only {largest} px, too small to be a stroke on a page of "
            f"{ink.shape[1]} x {ink.shape[0]} px (need at least {needed} px): is this an empty page with dirt on it?"
        )
    fraction = n_ink / ink.size
    if fraction > params.max_ink_fraction:
        raise ImageError(
            f"the page is almost all ink ({100 * fraction:.0f}% of the pixels, more than "
            f"{100 * params.max_ink_fraction:.0f}%, ink taken as {polarity}): this is not a character on paper; "
            "crop less tightly, or pass "
            + ("ink='dark' for dark ink on light paper" if polarity == "light" else
               "ink='light' for white ink on a dark page")
        )
    n = len(sizes) - 1
    if n > params.max_components:
        raise ImageError(
            f"the ink falls into {n} separate pieces (more than {params.max_components}) after removing specks: "
            "this looks like noise or texture, not a character; clean or threshold the image first"
        )


def skeleton_ends(skeleton: ArrayLike) -> NDArray[np.bool_]:
    """End points of a skeleton: pixels with exactly one 8-neighbour, shape (H, W).

    Thesis section 3.1 (the skeleton); ``skeleton`` shape (H, W) bool.
    """
    from scipy.ndimage import convolve

    s = np.asarray(skeleton, dtype=bool)
    neighbours = convolve(s.astype(np.int32), np.ones((3, 3), np.int32), mode="constant") - 1
    return s & (neighbours == 1)


def check_skeleton(skeleton: NDArray[np.bool_], params: ImageParams = DEFAULT_PARAMS) -> None:
    """Refuse a skeleton with more ends than any character has (noise or texture).

    Thesis section 3.1; ``skeleton`` shape (H, W) bool.
    """
    n_ends = int(skeleton_ends(skeleton).sum())
    if n_ends > params.max_skeleton_ends:
        raise ImageError(
            f"the thinned ink has {n_ends} loose ends (a character has a few dozen; the limit is "
            f"{params.max_skeleton_ends}): this looks like noise or texture, not a character; "
            "clean or threshold the image first"
        )


def thin(ink: ArrayLike, *, max_hole: int = 2, params: ImageParams = DEFAULT_PARAMS) -> NDArray[np.bool_]:
    """One-pixel-wide skeleton of the ink (section 3.1), shape (H, W).

    Pinholes of up to ``max_hole`` pixels are filled first (each would become a
    loop in the skeleton), and ink cut by the page edge is extended outside it
    (edge padding) before thinning, so the skeleton of a stroke that runs off
    the page reaches the edge.
    """
    from skimage.morphology import skeletonize

    mask = np.asarray(ink, dtype=bool)
    if mask.ndim != 2:
        raise ImageError(f"thin needs a 2-D ink mask, got shape {mask.shape}")
    if max_hole > 0:
        mask = fill_holes(mask, max_hole)
    return _on_ink_box(mask, lambda m: skeletonize(m).astype(bool), params, dtype=bool)


def _on_ink_box(mask: NDArray[np.bool_], fn: Any, params: ImageParams, dtype: Any) -> NDArray[Any]:
    """Apply ``fn`` to the ink's bounding box (plus a paper margin), edge-padded; 0 outside the box.

    Thinning and the distance transform are local to the ink, so working on its
    bounding box gives the same result as on the whole page, much faster on a
    big scan with a small character. Where the box meets the page edge the ink
    is extended outside (:func:`_border_pad`).
    """
    out = np.zeros(mask.shape, dtype=dtype)
    rows, cols = np.nonzero(mask.any(axis=1))[0], np.nonzero(mask.any(axis=0))[0]
    if len(rows) == 0:
        return out
    h, w = mask.shape
    r0, r1 = max(rows[0] - 1, 0), min(rows[-1] + 2, h)
    c0, c1 = max(cols[0] - 1, 0), min(cols[-1] + 2, w)
    box = mask[r0:r1, c0:c1]
    p = _border_pad(box, params)
    out[r0:r1, c0:c1] = fn(np.pad(box, p, mode="edge"))[p:-p, p:-p]
    return out


def _border_pad(mask: NDArray[np.bool_], params: ImageParams) -> int:
    """Padding so that ink cut by the page edge continues outside it (``np.pad(mode="edge")``).

    The longest run of ink along the border bounds the width of a stroke that
    runs off the page; padding that much lets the skeleton of such a stroke
    reach the edge instead of stopping half a width short of it (and the
    distance transform give its full width there, not half).
    """
    longest = 0
    for edge in (mask[0], mask[-1], mask[:, 0], mask[:, -1]):
        if edge.any():
            d = np.diff(np.concatenate([[0], edge.astype(np.int8), [0]]))
            longest = max(longest, int((np.nonzero(d == -1)[0] - np.nonzero(d == 1)[0]).max()))
    return params.pad + min(longest, max(mask.shape))


def to_points(mask: ArrayLike) -> NDArray[np.float64]:
    """Algorithm 1 (Image to Data Points, section 3.2): coordinates of set pixels, row by row.

    Returns
    -------
    points : ndarray, shape (n, 2)
        ``[x, y] = [column, row]`` of every True pixel, in row-major order.
    """
    r, c = np.nonzero(np.asarray(mask, dtype=bool))
    return np.column_stack([c, r]).astype(float)


def thickness_map(ink: ArrayLike, params: ImageParams = DEFAULT_PARAMS) -> NDArray[np.float64]:
    """Euclidean distance from each ink pixel to the nearest paper pixel (section 4.1), shape (H, W).

    Ink cut by the page edge is taken to continue outside (edge padding), so
    a stroke running off the page keeps its full width there. On the centre
    line of a stroke ``w`` pixels wide the value is about ``w / 2`` (``(w + 1) / 2``
    for odd ``w``): twice it is the full width.
    """
    from scipy.ndimage import distance_transform_edt

    mask = np.asarray(ink, dtype=bool)
    return _on_ink_box(mask, distance_transform_edt, params, dtype=np.float64)


def _reduce(gray: NDArray[np.float64], max_size: int) -> tuple[NDArray[np.float64], float]:
    """Area-average ``gray`` so that its longer side is ``max_size``; returns it and the scale."""
    from PIL import Image

    h, w = gray.shape
    scale = max_size / max(h, w)
    size = (max(1, round(w * scale)), max(1, round(h * scale)))
    small = Image.fromarray(gray.astype(np.float32), mode="F").resize(size, Image.Resampling.BOX)
    return np.clip(np.asarray(small, dtype=np.float64), 0.0, 1.0), size[0] / w


def load_character(source: Any, *, ink: InkPolarity = "auto", threshold: float | None = None,
                   max_size: int | None = None, params: ImageParams = DEFAULT_PARAMS) -> CharacterImage:
    """Load a character and derive ink, skeleton and thickness (sections 3.1, 3.2, 4.1).

    Parameters
    ----------
    source : path, PIL image, array_like or CharacterImage
        See :func:`to_gray`. A :class:`CharacterImage` is returned unchanged.
    ink : {"auto", "dark", "light"}
        ``"dark"``: ink darker than paper (black on white); ``"light"``: white
        on black; ``"auto"`` (default): decided from the page border
        (:func:`ink_polarity`).
    threshold : float in (0, 1), optional
        Ink is ``gray < threshold`` (after any inversion); default Otsu's.
    max_size : int, optional
        Reduce images whose longer side exceeds this to that size first (see
        the module notes: coordinates are then those of the reduced image and
        ``.scale`` says by how much).
    params : ImageParams
        Limits and cleaning thresholds.

    Returns
    -------
    CharacterImage

    Raises
    ------
    ImageError
        For anything that cannot be (or hold) a character, with what to do.
    """
    if isinstance(source, CharacterImage):
        return source
    if ink not in ("auto", "dark", "light"):
        raise ImageError(f"ink must be 'auto', 'dark' or 'light', got {ink!r}")
    gray = to_gray(source, params)
    scale = 1.0
    if max_size is not None:
        if int(max_size) < params.min_side:
            raise ImageError(f"max_size must be at least {params.min_side} px, got {max_size}")
        if max(gray.shape) > int(max_size):
            gray, scale = _reduce(gray, int(max_size))
    spread = float(np.ptp(gray))
    if spread < params.min_contrast:
        mean = float(gray.mean())
        if mean < 0.5 and ink != "light":
            raise ImageError(
                f"the page is all ink (one dark colour, gray {mean:.2f}, range {spread:.3f}): no character to find; "
                "pass ink='light' only if the character is white on this dark page"
            )
        raise ImageError(
            f"the page is blank (gray levels span only {spread:.3f}, below {params.min_contrast}): "
            "it holds no character; check the file, or scan with more contrast"
        )
    polarity = ink_polarity(gray, params) if ink == "auto" else ink
    if polarity == "light":
        gray = 1.0 - gray
    if threshold is None:
        t = _otsu(gray)
        raw = gray < t
    else:
        t = float(threshold)
        raw = binarize(gray, t)
    mask = clean(raw, params)
    check_ink(mask, params, polarity=polarity)
    skeleton = thin(mask, params=params)
    check_skeleton(skeleton, params)
    return CharacterImage(gray=gray, ink=mask, skeleton=skeleton, thickness=thickness_map(mask, params),
                          threshold=t, inverted=polarity == "light", scale=scale)


# ---------------------------------------------------------------- plots (Figs. 3.1-3.3)
def _as_array(x: Any, attr: str) -> NDArray[Any]:
    return getattr(x, attr) if isinstance(x, CharacterImage) else np.asarray(x)


def plot_image(character: Any, ax: Any = None, **kwargs: Any) -> Any:
    """Draw the gray image (0 = black); returns the ``AxesImage``.

    Thesis section 3.1 (Fig. 3.1 shows the character); y points down.
    """
    from ._plot import get_ax, image_axes

    ax = get_ax(ax)
    gray = _as_array(character, "gray")
    im = ax.imshow(gray, cmap=kwargs.pop("cmap", "gray"), vmin=0, vmax=1, interpolation="nearest", **kwargs)
    image_axes(ax, gray.shape)
    return im


def plot_ink(character: Any, ax: Any = None, *, color: str = "black", **kwargs: Any) -> Any:
    """Draw the binarized ink in ``color`` on white; returns the ``AxesImage``.

    Thesis section 3.1 and Algorithm 1 (the ink below the threshold); y points down.
    """
    from matplotlib.colors import ListedColormap

    from ._plot import get_ax, image_axes

    ax = get_ax(ax)
    ink = _as_array(character, "ink").astype(float)
    im = ax.imshow(ink, cmap=ListedColormap(["white", color]), vmin=0, vmax=1, interpolation="nearest", **kwargs)
    image_axes(ax, ink.shape)
    return im


def plot_skeleton(character: Any, ax: Any = None, *, color: str = "crimson", background: bool = True,
                  **kwargs: Any) -> Any:
    """Draw the skeleton (Fig. 3.2), over the faint ink if ``background``; returns the ``AxesImage``."""
    from matplotlib.colors import ListedColormap

    from ._plot import get_ax, image_axes

    ax = get_ax(ax)
    skel = _as_array(character, "skeleton").astype(bool)
    if background and isinstance(character, CharacterImage):
        ax.imshow(character.ink, cmap=ListedColormap(["white", "#d9d9d9"]), vmin=0, vmax=1,
                  interpolation="nearest")
    shown = np.ma.masked_where(~skel, skel.astype(float))
    im = ax.imshow(shown, cmap=ListedColormap([color]), vmin=0, vmax=1, interpolation="nearest", **kwargs)
    image_axes(ax, skel.shape)
    return im


def plot_points(points: Any, ax: Any = None, *, shape: tuple[int, int] | None = None, s: float = 2.0,
                color: str = "tab:blue", **kwargs: Any) -> Any:
    """Scatter data points ``[x, y]`` in image axes (Fig. 3.3); returns the ``PathCollection``.

    ``points`` may be a :class:`CharacterImage` (its skeleton points) or an (n, 2) array.
    """
    from ._plot import get_ax, image_axes

    ax = get_ax(ax)
    if isinstance(points, CharacterImage):
        shape = shape or points.shape
        points = points.points
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    sc = ax.scatter(pts[:, 0], pts[:, 1], s=s, color=color, linewidths=0, **kwargs)
    if shape is not None:
        image_axes(ax, shape)
    else:
        if not ax.yaxis_inverted():
            ax.invert_yaxis()
        ax.set_aspect("equal")
    return sc


def plot_thickness(character: CharacterImage, ax: Any = None, *, cmap: str = "magma", **kwargs: Any) -> Any:
    """Draw the thickness map (ink radius in px, section 4.1); returns the ``AxesImage``."""
    from ._plot import get_ax, image_axes

    ax = get_ax(ax)
    shown = np.ma.masked_where(~character.ink, character.thickness)
    im = ax.imshow(shown, cmap=cmap, interpolation="nearest", **kwargs)
    image_axes(ax, character.shape)
    return im
