"""Figures of thesis chapter 4."""
from __future__ import annotations

FIGURES: dict = {}
