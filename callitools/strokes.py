"""Strokes: the ``Stroke`` type and stroke retrieval by GMR (thesis section 3.5).

A stroke is an ordered, directed trajectory in pixel coordinates of the input
image: ``[x, y]`` with x to the right and y downwards, the integer point
``(x=c, y=r)`` being the centre of pixel ``img[r, c]``, points in writing
direction, together with the full ink width at every point.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._random import check_random_state
from .errors import InputError


@dataclass(frozen=True, eq=False)
class Stroke:
    """One stroke of a character.

    Attributes
    ----------
    points : ndarray, shape (N, 2)
        ``[x, y]`` in pixels (x right, y down), in writing direction.
    widths : ndarray, shape (N,)
        Full ink width in pixels at each point (twice the distance-transform
        radius, thesis section 4.1).
    components : tuple of int
        Indices of the mixture components the stroke was built from (empty for
        methods that use no mixture).
    """

    points: NDArray[np.float64]
    widths: NDArray[np.float64]
    components: tuple[int, ...] = field(default=())

    def __post_init__(self) -> None:
        try:
            pts = np.asarray(self.points, dtype=float)
            wid = np.asarray(self.widths, dtype=float)
        except (TypeError, ValueError) as exc:
            raise InputError(f"Stroke.points (N, 2) and Stroke.widths (N,) must be numbers: {exc}") from exc
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise InputError(f"Stroke.points must have shape (N, 2), got {pts.shape}")
        if wid.shape != (pts.shape[0],):
            raise InputError(f"Stroke.widths must have shape ({pts.shape[0]},), got {wid.shape}")
        pts.setflags(write=False)
        wid.setflags(write=False)
        object.__setattr__(self, "points", pts)
        object.__setattr__(self, "widths", wid)
        object.__setattr__(self, "components", tuple(int(c) for c in self.components))

    def __len__(self) -> int:
        return self.points.shape[0]

    @property
    def start(self) -> NDArray[np.float64]:
        """First point, shape (2,)."""
        return self.points[0]

    @property
    def end(self) -> NDArray[np.float64]:
        """Last point, shape (2,)."""
        return self.points[-1]

    @property
    def length(self) -> float:
        """Arc length in pixels."""
        return float(np.linalg.norm(np.diff(self.points, axis=0), axis=1).sum())

    def reversed(self) -> Stroke:
        """The same stroke drawn the other way."""
        return Stroke(self.points[::-1], self.widths[::-1], self.components[::-1])

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict: ``{"points": [[x, y], ...], "widths": [...], "components": [...]}``."""
        return {
            "points": np.round(self.points, 3).tolist(),
            "widths": np.round(self.widths, 3).tolist(),
            "components": list(self.components),
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Stroke:
        """Inverse of :meth:`to_dict`."""
        pts = np.asarray(d["points"], dtype=float).reshape(-1, 2)
        wid = np.asarray(d.get("widths", np.zeros(len(pts))), dtype=float)
        return cls(pts, wid, tuple(d.get("components", ())))

    @classmethod
    def from_points(cls, points: ArrayLike, widths: ArrayLike | float = 0.0) -> Stroke:
        """A stroke from ``(N, 2)`` points and a width per point (or one width for all)."""
        try:
            pts = np.asarray(points, dtype=float)
            wid = np.asarray(widths, dtype=float)
        except (TypeError, ValueError) as exc:
            raise InputError(f"points (N, 2) and widths (N,) must be numbers: {exc}") from exc
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise InputError(f"points must have shape (N, 2), got {pts.shape}")
        try:
            wid = np.broadcast_to(wid, (pts.shape[0],)).copy()
        except ValueError as exc:
            raise InputError(f"widths must be one number or shape ({pts.shape[0]},), got {wid.shape}") from exc
        return cls(pts, wid)


# ---------------------------------------------------------------- stroke retrieval by GMR (section 3.5)
@dataclass(frozen=True)
class RetrievalParams:
    """Knobs of the stroke retrieval (section 3.5; the thesis gives no numbers).

    Attributes
    ----------
    spacing : float
        Distance in px between the samples laid along each major axis.
    components_per_axis : float
        GMM components on ``(t, x, y)`` per major axis of the stroke (rounded,
        at least 1).
    out_spacing : float
        Approximate distance in px between the points of the GMR trajectory.
    min_points : int
        Fewest points of a retrieved stroke.
    reg_covar : float
        Covariance regularization of the ``(t, x, y)`` mixture.
    """

    spacing: float = 1.0
    components_per_axis: float = 1.0
    out_spacing: float = 2.0
    min_points: int = 10
    reg_covar: float = 1e-6

    def __post_init__(self) -> None:
        if self.spacing <= 0 or self.out_spacing <= 0 or self.components_per_axis <= 0 or self.min_points < 2:
            raise InputError("RetrievalParams: spacing, out_spacing, components_per_axis must be > 0, min_points >= 2")


def stroke_samples(axes: Any, path: Any, spacing: float = 1.0) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Samples along the major axes of a stroke with an increasing variable (section 3.5).

    Each axis in ``path`` is "linearly divided into samples" from its entry end
    point to its other end point (one sample every ``spacing`` px, at least 2),
    in stroke order; the samples get ``t`` increasing linearly from 0 to 1.

    Parameters
    ----------
    axes : list of MajorAxis
    path : sequence of (axis, entry_end)
        As in :attr:`callitools.agent.AgentStroke.path`.
    spacing : float

    Returns
    -------
    t : ndarray, shape (n,)
        In [0, 1], increasing.
    xy : ndarray, shape (n, 2)
    """
    chunks = []
    for a, entry in path:
        e = axes[a].endpoints
        p, q = e[entry], e[1 - entry]
        n = max(2, int(np.ceil(np.linalg.norm(q - p) / spacing)) + 1)
        s = np.linspace(0.0, 1.0, n)[:, None]
        chunks.append(p + s * (q - p))
    if not chunks:
        raise InputError("stroke_samples needs a path with at least one axis")
    xy = np.concatenate(chunks)
    t = np.linspace(0.0, 1.0, len(xy))
    return t, xy


def retrieve_stroke(axes: Any, path: Any, *, character: Any = None, params: RetrievalParams = RetrievalParams(),
                    random_state: Any = 0) -> tuple[Stroke, dict[str, Any]]:
    """One stroke by GMM + GMR on ``(t, x, y)`` (section 3.5, Figs. 3.12-3.13).

    The samples of :func:`stroke_samples` are modelled by a GMM on
    ``(t, x, y)`` (``components_per_axis`` components per axis); GMR with ``t``
    as input (Eqs. 2.12-2.15) gives the smooth trajectory ``E[x, y | t]`` on an
    even grid of ``t``.  Widths come from the thickness map
    (:meth:`callitools.image.CharacterImage.width_at`, section 4.1).

    Returns
    -------
    stroke : Stroke
        ``components`` = the mixture component indices in stroke order.
    info : dict
        ``t``, ``samples`` (the ``(n, 2)`` samples), ``gmm`` (the ``(t, x, y)``
        mixture), ``t_out``, ``cov`` (GMR covariance, shape ``(N, 2, 2)``).
    """
    from .gmm import GaussianMixture
    from .gmr import gmr

    t, xy = stroke_samples(axes, path, params.spacing)
    data = np.column_stack([t, xy])
    k = max(1, int(round(params.components_per_axis * len(path))))
    k = min(k, len(data) // 3 or 1)
    gmm = GaussianMixture(k, reg_covar=params.reg_covar, random_state=random_state).fit(data)
    length = float(np.linalg.norm(np.diff(xy, axis=0), axis=1).sum())
    n_out = max(params.min_points, int(np.ceil(length / params.out_spacing)) + 1)
    t_out = np.linspace(0.0, 1.0, n_out)
    mean, cov = gmr(gmm, t_out[:, None], [0])
    mean = np.asarray(mean, dtype=float)
    widths = character.width_at(mean) if character is not None else np.zeros(len(mean))
    comps = tuple(int(axes[a].index) for a, _ in path)
    stroke = Stroke(mean, widths, comps)
    return stroke, {"t": t, "samples": xy, "gmm": gmm, "t_out": t_out, "cov": np.asarray(cov)}


def retrieve_strokes(axes: Any, agent_strokes: Any, *, character: Any = None,
                     params: RetrievalParams = RetrievalParams(), random_state: Any = 0
                     ) -> tuple[list[Stroke], list[dict[str, Any]]]:
    """:func:`retrieve_stroke` for every stroke the agent found, in its order.

    Thesis section 3.5 (Figs. 3.12, 3.13); GMR as in Eqs. 2.12-2.15.

    ``random_state`` seeds one generator that is passed down, so the result is
    deterministic for a seed.
    """
    rng = check_random_state(random_state)
    strokes, infos = [], []
    for s in agent_strokes:
        stroke, info = retrieve_stroke(axes, s.path, character=character, params=params, random_state=rng)
        strokes.append(stroke)
        infos.append(info)
    return strokes, infos


# ---------------------------------------------------------------- plots
def plot_strokes(strokes: list[Stroke], image: Any = None, ax: Any = None, *, numbers: bool = True,
                 arrows: bool = True, lw: float = 2.0, cmap: str = "tab10") -> Any:
    """Draw strokes in order over the character: colour per stroke, order numbers at the starts, arrow at the ends.

    Thesis Fig. 3.13; ``strokes`` a list of :class:`Stroke`, ``image`` shape (H, W).

    Parameters
    ----------
    strokes : list of Stroke
    image : CharacterImage, 2-D array or None
        Drawn in grey underneath (a ``CharacterImage`` shows its ink).
    ax : matplotlib axes or None

    Returns
    -------
    matplotlib axes
    """
    from ._plot import get_ax, image_axes

    ax = get_ax(ax)
    shape = None
    if image is not None:
        arr = getattr(image, "ink", None)
        if arr is not None:
            arr = np.where(arr, 0.55, 1.0)
        else:
            arr = np.asarray(image, dtype=float)
            if arr.max() > 1.0:
                arr = arr / 255.0
            arr = 0.45 + 0.55 * arr
        ax.imshow(arr, cmap="gray", vmin=0, vmax=1, interpolation="nearest")
        shape = arr.shape
    import matplotlib

    colors = matplotlib.colormaps[cmap]
    for i, s in enumerate(strokes):
        c = colors(i % colors.N)
        p = s.points
        ax.plot(p[:, 0], p[:, 1], "-", color=c, lw=lw)
        if arrows and len(p) >= 2:
            j = max(0, len(p) - 1 - max(1, len(p) // 8))
            ax.annotate("", xy=p[-1], xytext=p[j], arrowprops=dict(arrowstyle="-|>", color=c, lw=lw))
        if numbers and len(p):
            ax.annotate(str(i + 1), p[0], color="white", fontsize=8, ha="center", va="center",
                        bbox=dict(boxstyle="circle,pad=0.2", fc=c, ec="none"))
    image_axes(ax, shape)
    return ax


def save_strokes_plot(strokes: list[Stroke], image: Any, path: Any, *, title: str | None = None,
                      dpi: int = 110) -> Any:
    """Write :func:`plot_strokes` over ``image`` to a PNG at ``path`` (no display needed); returns the path.

    Thesis Fig. 3.13 (used by ``callitools extract --plot``).
    """
    from matplotlib.figure import Figure  # no pyplot: works headless and leaves a notebook's backend alone

    fig = Figure(figsize=(5, 5))
    ax = fig.add_subplot()
    plot_strokes(strokes, image, ax=ax)
    if title:
        ax.set_title(title, fontsize=9)
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    return path


def plot_retrieval(info: dict[str, Any], stroke: Stroke | None = None, *, ax: Any = None, band: bool = True) -> Any:
    """Fig. 3.12: the samples along a stroke's axes (coloured by ``t``), the ``(t, x, y)`` mixture
    projected on ``(x, y)``, and the GMR trajectory with its 2-sigma band; returns the matplotlib axes."""
    from ._plot import get_ax
    from .axes import plot_ellipse

    ax = get_ax(ax)
    xy, t = info["samples"], info["t"]
    ax.scatter(xy[:, 0], xy[:, 1], c=t, cmap="viridis", s=6, zorder=1)
    g = info["gmm"]
    for m, c in zip(g.means_, g.covariances_):
        plot_ellipse(m[1:], c[1:, 1:], ax=ax, color="tab:orange", lw=1.0)
    if stroke is not None:
        p = stroke.points
        if band and "cov" in info:
            for q, c in zip(p[:: max(1, len(p) // 25)], info["cov"][:: max(1, len(p) // 25)]):
                plot_ellipse(q, c + 1e-9 * np.eye(2), ax=ax, color="tab:red", lw=0.5, alpha=0.4)
        ax.plot(p[:, 0], p[:, 1], "-", color="tab:red", lw=2)
        ax.annotate("", xy=p[-1], xytext=p[max(0, len(p) - 4)], arrowprops=dict(arrowstyle="-|>", color="tab:red"))
    ax.set_aspect("equal")
    if not ax.yaxis_inverted():
        ax.invert_yaxis()
    return ax
