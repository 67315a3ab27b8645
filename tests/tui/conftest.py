"""Fixtures of the TUI tests: a new KB file, and an app on it (the real Trainer, paused)."""

from __future__ import annotations

import pytest

from .helpers import make_app, new_kb_file


@pytest.fixture
def kb_file(tmp_path):
    return new_kb_file(tmp_path)


@pytest.fixture
def app(kb_file):
    return make_app(kb_file)
