"""Plots for mixtures, EM, BIC and GMR (thesis chapter 2). matplotlib is imported lazily.

Every function takes ``ax=`` (a new figure when None) and returns what it drew.

* :func:`plot_ellipses` -- the ``n_std``-sigma ellipse of each component;
* :func:`plot_responsibilities` -- points coloured by their responsibilities (Eq. 2.7);
* :func:`plot_em_step` -- both, for one EM iteration (``GaussianMixture.history_``);
* :func:`plot_log_likelihood` -- the EM log-likelihood curve;
* :func:`plot_bic` -- the BIC curve of :func:`callitools.gmm.select_n_components` (Figs. 2.2 / 3.6);
* :func:`plot_gmr` -- the GMR mean with its confidence band over one input;
* :func:`plot_gmr_tube` -- a 2-D GMR trajectory with its covariance ellipses.
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._plot import get_ax


def component_colors(n_components: int, cmap: str | None = None) -> NDArray[np.float64]:
    """One RGBA colour per component, shape (K, 4) (``tab10`` up to 10 components, else ``tab20``/``hsv``).

    For the figures of thesis sections 2.2-2.4.
    """
    import matplotlib

    if cmap is None:
        cmap = "tab10" if n_components <= 10 else "tab20" if n_components <= 20 else "hsv"
    cm = matplotlib.colormaps[cmap]
    if cm.N < 256:  # a qualitative map: take its colours in order
        return np.array([cm(k % cm.N) for k in range(n_components)])
    return cm(np.linspace(0, 1, n_components, endpoint=False))


def _params(gmm: Any) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    from .gmr import mixture_params

    return mixture_params(gmm)


def ellipse_axes(cov: ArrayLike, n_std: float = 2.0) -> tuple[float, float, float]:
    """Full width, full height and angle (degrees) of the ``n_std``-sigma ellipse of a 2 x 2 covariance.

    The half-axes are ``n_std * sqrt(eigenvalue)`` along the eigenvectors. (The thesis's Eq. 3.1
    multiplies the eigenvalue itself, ``2 lambda``; a length needs its square root.)
    """
    vals, vecs = np.linalg.eigh(np.asarray(cov, dtype=float))
    vals = np.clip(vals, 0.0, None)
    major = vecs[:, 1]
    angle = float(np.degrees(np.arctan2(major[1], major[0])))
    return 2.0 * n_std * float(np.sqrt(vals[1])), 2.0 * n_std * float(np.sqrt(vals[0])), angle


def plot_ellipses(gmm: Any, ax: Any = None, *, n_std: float = 2.0, colors: ArrayLike | None = None,
                  dims: Sequence[int] = (0, 1), show_means: bool = True, alpha: float = 0.25,
                  linewidth: float = 1.5) -> list[Any]:
    """Draw the ``n_std``-sigma ellipse of every component (of two of its dimensions).

    Thesis section 2.1 (Eq. 2.1); for Figs. 3.4-3.6 and the GMR plots of section 2.4.

    Parameters
    ----------
    gmm : GaussianMixture or (weights, means, covariances)
    ax : matplotlib Axes, optional
    n_std : float
        Ellipse half-axes in standard deviations (2 holds about 86 % of a 2-D Gaussian).
    colors : array-like, shape (K, 3 or 4), optional
    dims : two ints
        Which dimensions of the mixture are x and y.

    Returns
    -------
    list of matplotlib.patches.Ellipse
    """
    from matplotlib.patches import Ellipse

    ax = get_ax(ax)
    w, m, c = _params(gmm)
    i, j = dims
    K = w.shape[0]
    cols = component_colors(K) if colors is None else np.asarray(colors)
    patches = []
    for k in range(K):
        sub = c[k][np.ix_([i, j], [i, j])]
        width, height, angle = ellipse_axes(sub, n_std)
        for fill in (True, False):
            e = Ellipse((m[k, i], m[k, j]), width, height, angle=angle, facecolor=cols[k] if fill else "none",
                        edgecolor=cols[k], alpha=alpha if fill else 1.0, linewidth=0 if fill else linewidth)
            ax.add_patch(e)
            patches.append(e)
    if show_means:
        ax.scatter(m[:, i], m[:, j], c=cols[:, :3], marker="x", s=30, zorder=3)
    ax.autoscale_view()
    return patches


def plot_responsibilities(X: ArrayLike, resp: ArrayLike, ax: Any = None, *, colors: ArrayLike | None = None,
                          s: float = 8.0, dims: Sequence[int] = (0, 1)) -> Any:
    """Scatter ``X`` with each point's colour mixed from the component colours by its responsibilities.

    A point that belongs clearly to component ``k`` (``w_ki`` near 1, Eq. 2.7) takes its colour;
    a point shared by two components a blend. Returns the PathCollection.
    """
    ax = get_ax(ax)
    X = np.asarray(X, dtype=float)
    resp = np.asarray(resp, dtype=float)
    cols = component_colors(resp.shape[1]) if colors is None else np.asarray(colors)
    rgb = np.clip(resp @ cols[:, :3], 0.0, 1.0)
    return ax.scatter(X[:, dims[0]], X[:, dims[1]], c=rgb, s=s, linewidths=0)


def plot_em_step(X: ArrayLike, step: Any, ax: Any = None, *, n_std: float = 2.0, s: float = 8.0,
                 title: bool = True) -> Any:
    """One EM iteration: points coloured by responsibility and the component ellipses.

    Thesis section 2.2: the responsibilities of Eq. 2.7 and the parameters of Eqs. 2.8-2.10.

    ``step`` is an :class:`callitools.gmm.EMStep` (from ``fit(X, record=True)``) or a fitted mixture.
    Returns the Axes.
    """
    from .gmm import EMStep, e_step

    ax = get_ax(ax)
    X = np.asarray(X, dtype=float)
    if isinstance(step, EMStep):
        params = (step.weights, step.means, step.covariances)
        resp = step.resp
    else:
        params = _params(step)
        resp = e_step(X, *params)[0]
    cols = component_colors(params[0].shape[0])
    plot_responsibilities(X, resp, ax, colors=cols, s=s)
    plot_ellipses(params, ax, n_std=n_std, colors=cols)
    if title and isinstance(step, EMStep):
        ax.set_title(f"iteration {step.iteration}: mean log-likelihood {step.log_likelihood:.3f}")
    ax.set_aspect("equal")
    return ax


def plot_log_likelihood(values: ArrayLike | Any, ax: Any = None, *, current: int | None = None) -> list[Any]:
    """The mean log-likelihood per sample over EM iterations (never decreasing).

    Thesis section 2.2: Eq. 2.4 over the EM iterations.

    ``values`` is a sequence of numbers, or a fitted mixture with ``history_`` (or ``lower_bounds_``).
    ``current`` marks one iteration (the slider position). Returns the drawn lines.
    """
    ax = get_ax(ax)
    if hasattr(values, "history_"):
        values = ([s.log_likelihood for s in values.history_] if values.history_ is not None
                  else values.lower_bounds_)
    ll = np.asarray(values, dtype=float)
    it = np.arange(ll.size)
    lines = ax.plot(it, ll, "o-", color="0.3", markersize=3)
    if current is not None:
        lines += ax.plot([it[current]], [ll[current]], "o", color="C3", markersize=8)
    ax.set_xlabel("EM iteration")
    ax.set_ylabel("mean log-likelihood (Eq. 2.4 / n)")
    return lines


def plot_bic(selection: Any, ax: Any = None, *, label: str | None = None, mark_best: bool = True,
             current: int | None = None, **line_kw: Any) -> list[Any]:
    """The BIC curve (Eq. 2.11) over the number of components, lowest BIC marked.

    ``selection`` is a :class:`callitools.gmm.Selection` or a pair ``(n_components, bic)``.
    ``current`` marks one K (the slider position). Returns the drawn lines.
    """
    ax = get_ax(ax)
    if hasattr(selection, "bic"):
        ks, bic = selection.n_components, selection.bic
        label = label or selection.strategy
    else:
        ks, bic = selection
    ks, bic = np.asarray(ks), np.asarray(bic, dtype=float)
    line_kw = {"marker": "o", "markersize": 4, **line_kw}
    lines = ax.plot(ks, bic, label=label, **line_kw)
    if mark_best:
        b = int(np.argmin(bic))
        lines += ax.plot([ks[b]], [bic[b]], "*", markersize=14, color=lines[0].get_color(),
                         markeredgecolor="k", label=f"lowest BIC: K = {ks[b]}" + (f" ({label})" if label else ""))
    if current is not None:
        idx = int(np.flatnonzero(ks == current)[0])
        lines += ax.plot([ks[idx]], [bic[idx]], "o", markersize=10, markerfacecolor="none", color="C3")
    ax.set_xlabel("number of components K")
    ax.set_ylabel("BIC (Eq. 2.11)")
    return lines


def plot_gmr(x: ArrayLike, mean: ArrayLike, cov: ArrayLike, ax: Any = None, *, dim: int = 0, n_std: float = 2.0,
             color: Any = None, label: str | None = None) -> tuple[Any, Any]:
    """GMR mean of output ``dim`` over a 1-D input with its ``+- n_std`` standard-deviation band.

    Thesis section 2.4, Eqs. 2.14-2.15; ``x`` shape (n,), ``mean`` (n, d_out), ``cov`` (n, d_out, d_out).

    ``x`` shape (n,) or (n, 1), ``mean`` (n, d_out), ``cov`` (n, d_out, d_out) as returned by
    :func:`callitools.gmr.gmr`. Returns ``(line, band)``.
    """
    ax = get_ax(ax)
    x = np.asarray(x, dtype=float).reshape(-1)
    mu = np.asarray(mean, dtype=float)[:, dim]
    sd = np.sqrt(np.clip(np.asarray(cov, dtype=float)[:, dim, dim], 0.0, None))
    (line,) = ax.plot(x, mu, color=color, label=label)
    band = ax.fill_between(x, mu - n_std * sd, mu + n_std * sd, color=line.get_color(), alpha=0.25, linewidth=0,
                           label=f"± {n_std:g} sd")
    return line, band


def plot_gmr_tube(mean: ArrayLike, cov: ArrayLike, ax: Any = None, *, n_std: float = 2.0, every: int = 1,
                  color: Any = "C0", alpha: float = 0.08, dims: Sequence[int] = (0, 1)) -> tuple[Any, list[Any]]:
    """A 2-D GMR trajectory (``mean`` (n, >=2)) with the ``n_std``-sigma ellipse of every ``every``-th point.

    Thesis section 2.4 (Eqs. 2.14-2.15) and Fig. 3.12 (b).

    The ellipses overlap into a tube: the confidence band of the trajectory in the plane.
    Returns ``(line, ellipses)``.
    """
    from matplotlib.patches import Ellipse

    ax = get_ax(ax)
    mean = np.asarray(mean, dtype=float)
    cov = np.asarray(cov, dtype=float)
    i, j = dims
    patches = []
    for n in range(0, mean.shape[0], max(int(every), 1)):
        width, height, angle = ellipse_axes(cov[n][np.ix_([i, j], [i, j])], n_std)
        e = Ellipse((mean[n, i], mean[n, j]), width, height, angle=angle, facecolor=color, edgecolor="none",
                    alpha=alpha)
        ax.add_patch(e)
        patches.append(e)
    (line,) = ax.plot(mean[:, i], mean[:, j], color=color, linewidth=2)
    ax.autoscale_view()
    return line, patches
