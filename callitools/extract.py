"""The stroke extraction entry point (thesis chapter 3).

``extract_strokes(image)`` runs either the faithful reproduction of the thesis
(``method="thesis"``: thinning, GMM + BIC, major axes, the agent, GMR) or the
default extractor (``method="default"``, see :mod:`callitools.strokegraph`).

It also satisfies the strokebench contract
(``strokebench.py eval --extractor callitools.extract:extract_strokes``).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .errors import InputError
from .image import CharacterImage, load_character
from .strokes import Stroke

METHODS = ("default", "thesis")


@dataclass(frozen=True, eq=False)
class Extraction:
    """Strokes in writing order and the intermediate results that produced them."""

    strokes: list[Stroke]
    character: CharacterImage
    method: str
    details: dict[str, Any] = field(default_factory=dict)


def extract(image: Any, *, method: str = "default", random_state: int | None = 0, **params: Any) -> Extraction:
    """Extract strokes and keep the intermediate results (for teaching and plots)."""
    if method not in METHODS:
        raise InputError(f"unknown method {method!r}: choose one of {', '.join(METHODS)}")
    character = image if isinstance(image, CharacterImage) else load_character(image)
    if method == "thesis":
        from .thesis import extract_thesis

        strokes, details = extract_thesis(character, random_state=random_state, **params)
    else:
        from .strokegraph import extract_default

        strokes, details = extract_default(character, random_state=random_state, **params)
    return Extraction(strokes=strokes, character=character, method=method, details=details)


def extract_strokes(
    image: Any, *, method: str = "default", random_state: int | None = 0, **params: Any
) -> list[Stroke]:
    """Strokes of a character image, in writing order.

    Parameters
    ----------
    image : path, PIL image, ndarray or CharacterImage
        The character; ink darker than paper by default.
    method : {"default", "thesis"}
    random_state : int or None
        Seed for every random step; the same image and seed give the same strokes.

    Returns
    -------
    list of Stroke
    """
    return extract(image, method=method, random_state=random_state, **params).strokes
