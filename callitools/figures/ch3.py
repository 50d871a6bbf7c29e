"""Figures of thesis chapter 3."""
from __future__ import annotations

FIGURES: dict = {}
