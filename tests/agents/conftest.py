"""Rule-based users load the hand-built paper trees in tests (no dependency on the parser)."""

from __future__ import annotations

import pytest

from tests.agents.paper_kbs import BY_NAME


@pytest.fixture
def paper_kbs(monkeypatch: pytest.MonkeyPatch) -> None:
    """Make ``rules:mc_full`` etc. resolve to the hand-built trees."""

    def load(name: str):
        return BY_NAME[name]()

    monkeypatch.setattr("rdrkit.agents.users.load_user_kb", load)
    monkeypatch.setattr("rdrkit.agents.batch_users.load_user_kb", load)
