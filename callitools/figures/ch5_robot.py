"""Figures of thesis chapter 5_robot (ch5_robot)."""
from __future__ import annotations

FIGURES: dict = {}
