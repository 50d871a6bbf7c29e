"""callitools: robotic calligraphy from character images.

A teaching toolkit that reproduces the master thesis *Robotic Calligraphy:
Learning From Character Images* (Dortmund, 2015), one module per thesis concept:

- ``gmm``: Gaussian mixture, EM, BIC by merging (2.1-2.3, 3.3)
- ``gmr``: Gaussian mixture regression (2.4)
- ``dmp``: dynamic movement primitives (2.5)
- ``rl``: EM-based policy search, PoWER (2.6, Eqs. 2.16-2.17, 4.1)
- ``image``: loading, thinning, image to data points, thickness map (3.1, 3.2)
- ``axes``: major axes and their intersections (3.4, Eqs. 3.1-3.2)
- ``agent``: the end-point search agent (3.4)
- ``strokes``: the ``Stroke`` type and stroke retrieval by GMR (3.5)
- ``thesis``: the thesis's stroke extraction, stage by stage (3)
- ``strokegraph``, ``order``: the default extractor and stroke-order rules (beyond the thesis)
- ``extract``: the entry point ``extract_strokes`` (3)
- ``samples``: bundled Hangul characters
- ``thickness``: stroke widths from the image (4.1)
- ``brush``: brush models and rendering (5)
- ``reward``: image rewards, correlation, IoU, SSIM (4, Eq. 4.1)
- ``reproduction``: a DMP per stroke and learning, ``reproduce`` (4, 5)
- ``robot``: KUKA LWR kinematics and the writing plan (5)
- ``viewer``: meshcat scene and HTML animation (5)

``import callitools`` is cheap: the submodules (and matplotlib, pinocchio,
meshcat) load on first use.
"""
from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

_SUBMODULES = {
    "gmm", "gmr", "dmp", "rl", "image", "axes", "agent", "strokes", "extract",
    "strokegraph", "order", "thesis", "samples", "reward", "thickness", "brush", "reproduction", "robot", "viewer",
    "figures", "errors",
}
_ATTRIBUTES = {
    "GaussianMixture": "gmm",
    "select_n_components": "gmm",
    "DMP": "dmp",
    "power": "rl",
    "load_character": "image",
    "Stroke": "strokes",
    "extract_strokes": "extract",
    "render": "brush",
    "reproduce": "reproduction",
    "load_robot": "robot",
    "plan_writing": "robot",
    "CallitoolsError": "errors",
    "InputError": "errors",
}

__all__ = sorted(_ATTRIBUTES) + ["__version__"]

def __getattr__(name: str) -> Any:
    if name in _ATTRIBUTES:
        module = importlib.import_module(f".{_ATTRIBUTES[name]}", __name__)
        value = getattr(module, name)
        globals()[name] = value
        return value
    if name in _SUBMODULES:
        module = importlib.import_module(f".{name}", __name__)
        globals()[name] = module
        return module
    raise AttributeError(f"module 'callitools' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__) | _SUBMODULES)
