"""callitools: robotic calligraphy from character images.

A teaching toolkit that reproduces the master thesis *Robotic Calligraphy:
Learning From Character Images* (Dortmund, 2015), one module per thesis concept:

======================  =============================================  =========
module                  thesis                                         chapter
======================  =============================================  =========
``callitools.gmm``      Gaussian mixture, EM, BIC by merging           2.1-2.3, 3.3
``callitools.gmr``      Gaussian mixture regression                    2.4
``callitools.dmp``      dynamic movement primitives                    2.5
``callitools.rl``       EM-based policy search (PoWER)                 2.6, 4
``callitools.image``    thinning, image to data points, thickness      3.1, 3.2, 4.1
``callitools.axes``     major axes and their intersections             3.4 (Eqs. 3.1-3.2)
``callitools.agent``    the end-point search agent                     3.4
``callitools.strokes``  the ``Stroke`` type and stroke retrieval       3.5
``callitools.extract``  the entry point ``extract_strokes``            3
``callitools.brush``    brush models and rendering                     5
``callitools.reproduce`` thickness, a DMP per stroke, learning         4, 5
``callitools.robot``    KUKA LWR kinematics and the writing plan       5
``callitools.viewer``   meshcat scene and HTML animation               5
======================  =============================================  =========

``import callitools`` is cheap: the submodules (and matplotlib, pinocchio,
meshcat) load on first use.
"""
from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

_SUBMODULES = {
    "gmm", "gmr", "dmp", "rl", "image", "axes", "agent", "strokes", "extract",
    "strokegraph", "order", "thesis", "samples", "reward", "brush", "reproduce", "robot", "viewer",
    "figures", "errors",
}
_ATTRIBUTES = {
    "GaussianMixture": "gmm",
    "select_n_components": "gmm",
    "gmr": "gmr",
    "DMP": "dmp",
    "power": "rl",
    "load_character": "image",
    "Stroke": "strokes",
    "extract_strokes": "extract",
    "render": "brush",
    "reproduce": "reproduce",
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
