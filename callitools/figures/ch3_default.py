"""Figures of thesis chapter 3_default (ch3_default)."""
from __future__ import annotations

FIGURES: dict = {}
