"""Shared test set-up: hypothesis profiles (see ``tests/profiles.py``) and the paths and
schemas many tests use."""

from __future__ import annotations

from pathlib import Path

import pytest

import tests.profiles  # noqa: F401  (registers and loads the hypothesis profile)
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID, SELF_DRIVING_CAR_ID

ROOT = Path(__file__).resolve().parents[1]
KNOWLEDGE_BASES = ROOT / "knowledge_bases"
# The environment ids have one home, rdrkit.envs.schemas; the tests import them from there.
MC, CAR = MOUNTAIN_CAR_ID, SELF_DRIVING_CAR_ID


@pytest.fixture
def mc_schema():
    """The Mountain Car schema (features position and velocity, three actions)."""
    from rdrkit.envs.schemas import schema_for

    return schema_for(MC)


@pytest.fixture
def kb_path():
    """The path of a bundled knowledge base by name: ``kb_path("mc_full")``."""
    return lambda name: KNOWLEDGE_BASES / f"{name}.rdr"
