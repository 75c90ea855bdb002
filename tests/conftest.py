"""Shared test configuration: Hypothesis profiles and the fixtures every test module may use.

Fixtures only: test modules ask for them by parameter name and never import this module (paths
are in :mod:`tests.paths`; see tests/README.md).

Profiles: ``dev`` (default, quick), ``ci`` (more examples; chosen when CI=true), ``thorough``
(for a long local run: ``HYPOTHESIS_PROFILE=thorough python -m pytest``).
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

from tests.paths import MACHINES, SHIPPED_MACHINES

settings.register_profile("dev", max_examples=60, deadline=None)
settings.register_profile(
    "ci", max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("thorough", max_examples=2000, deadline=None)
settings.load_profile(
    os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") == "true" else "dev")
)


@pytest.fixture(params=SHIPPED_MACHINES, ids=lambda p: p.stem)
def shipped_machine_path(request: pytest.FixtureRequest) -> Path:
    """Each machine file shipped in machines/."""
    path: Path = request.param
    return path


@pytest.fixture
def obstacle_avoider_path() -> Path:
    """The spec's robot."""
    return MACHINES / "obstacle_avoider.yaml"
