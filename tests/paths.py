"""Paths of the checkout the suite runs in: the repository root and the shipped machines.

Import them as ``from tests.paths import ROOT`` (tests/README.md: one import style).
"""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
"""The repository root (the folder holding pyproject.toml)."""

MACHINES = ROOT / "machines"
"""The shipped example machines."""

SHIPPED_MACHINES = sorted(MACHINES.glob("*.yaml"))
"""Every machine file in :data:`MACHINES`, sorted."""
