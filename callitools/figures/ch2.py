"""Figures of thesis chapter 2."""
from __future__ import annotations

FIGURES: dict = {}
