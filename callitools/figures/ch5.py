"""Figures of thesis chapter 5."""
from __future__ import annotations

FIGURES: dict = {}
