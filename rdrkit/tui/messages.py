"""Every custom message of the teaching session, in one place.

The training thread talks to the UI only through these (posted with ``post_message``,
which is thread-safe); the payloads are frozen values.
"""

from __future__ import annotations

from typing import Any

from textual.message import Message

from rdrkit.tui.training_loop import Snapshot

__all__ = [
    "BrowserAsks",
    "AdviceRequested",
    "DifferencesTicked",
    "MainScreenReady",
    "RuleCommitted",
    "TrainingStopped",
    "TrainingUpdate",
]


class TrainingUpdate(Message):
    """Training moved on: the counters, the curve and the current case to draw."""

    def __init__(self, snapshot: Snapshot) -> None:
        super().__init__()
        self.snapshot = snapshot


class AdviceRequested(Message):
    """The training thread waits for an answer on this ``Opportunity``.

    ``proposal`` is the demonstration user's ``Advice`` when a simulated user gave a rule
    (the UI commits it and answers); None when the person is to answer.
    """

    def __init__(self, opportunity: Any, proposal: Any = None) -> None:
        super().__init__()
        self.opportunity = opportunity
        self.proposal = proposal


class TrainingStopped(Message):
    """The training thread ended; ``error`` is a one-line reason when it failed."""

    def __init__(self, error: str | None = None) -> None:
        super().__init__()
        self.error = error


class RuleCommitted(Message):
    """The step-in screen committed a rule (already saved, or the save was refused).

    ``text`` is the rule as ``.rdr``; ``parent``, in a ``@kind multiple`` tree, the rule it
    went under (``""``: the root)."""

    def __init__(
        self, path: str, text: str, saved: bool, note: str | None = None, parent: str | None = None
    ) -> None:
        super().__init__()
        self.path = path
        self.text = text
        self.saved = saved
        self.note = note
        self.parent = parent


class MainScreenReady(Message):
    """The main screen is composed: the app may start training and write to it."""


class DifferencesTicked(Message):
    """The ticks of the difference list changed: ``condition`` is what they build (may be "")."""

    def __init__(self, condition: str) -> None:
        super().__init__()
        self.condition = condition


class BrowserAsks(Message):
    """The rule browser asks the app for a change: ``kind`` is ``edit`` (with ``edit``, an
    ``Edit``), ``delete``, ``undo`` or ``redo``; ``path`` the rule. The app makes it (the
    browser only asks) and answers with ``RuleBrowserScreen.done``."""

    def __init__(self, kind: str, path: str | None = None, edit: Any = None) -> None:
        super().__init__()
        self.kind = kind
        self.path = path
        self.edit = edit
