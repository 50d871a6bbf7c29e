"""Figures of thesis chapter 3_image (ch3_image)."""
from __future__ import annotations

FIGURES: dict = {}
