"""The session's side of advice gathering: turning answers into rules, undo and reload, recorded.

``Teacher`` knows nothing of Textual: the app calls it on the UI thread and shows the
``Outcome``. It owns the order of things that must not drift apart: the rule is added and
saved, the answer recorded, and the Advice for the agent built from the same rule.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from rdrkit.conditions import Condition
from rdrkit.errors import RdrkitError
from rdrkit.tui.recording import Recorder, ReplayEvent
from rdrkit.tui.session import OutsideEditError, TeachSession
from rdrkit.tui.training import make_advice

__all__ = ["Outcome", "Teacher"]


@dataclass(frozen=True)
class Outcome:
    """What became of an answer: the Advice for the agent and what to tell the person.

    ``saved`` is False when the rule is in the session but the file changed on disk
    (``outside_edit`` says so); ``error`` is set when no rule was added at all.
    """

    advice: Any = None
    text: str = ""
    saved: bool = False
    line: int | None = None
    error: str | None = None
    outside_edit: str | None = None


class Teacher:
    """Commits rules to the session, undoes and reloads, and records each of these."""

    def __init__(
        self,
        session: TeachSession,
        schema: Any,
        recorder: Recorder | None = None,
        total_steps: Callable[[], int] = lambda: 0,
    ) -> None:
        self.session = session
        self.schema = schema
        self.recorder = recorder
        self._total = total_steps

    def commit(
        self, o: Any, condition: Condition, conclusion: str, *, by: str | None = None, accept: bool = False
    ) -> Outcome:
        """Add ``IF condition : conclusion`` for the opportunity's case, save it, record it."""
        from rdrkit.syntax import format_condition

        action = self.schema.action_of(conclusion)
        text = f"IF {format_condition(condition)} : {conclusion}"
        try:
            ins = self.session.add_rule(
                o.case,
                condition,
                conclusion,
                episode=o.episode,
                step=o.step,
                by=by,
                accept_cornerstone_change=accept,
            )
        except OutsideEditError as err:
            outcome = Outcome(make_advice(action, condition, conclusion), text, False, None, None, str(err))
        except RdrkitError as err:
            return Outcome(make_advice(action) if action is not None else None, text, error=str(err))
        else:
            outcome = Outcome(
                make_advice(action, condition, conclusion), text, True, self.session.line_of(ins.path)
            )
        self._record(
            "rule", condition=format_condition(condition), conclusion=conclusion, accept=accept, by=by
        )
        return outcome

    def agree(self) -> None:
        self._record("agree")

    def undo(self) -> Outcome:
        """Remove the last rule of this session (RdrkitError when there is none)."""
        outside = None
        try:
            self.session.undo()
        except OutsideEditError as err:
            outside = str(err)
        self._record("undo")
        return Outcome(saved=outside is None, outside_edit=outside)

    def reload(self) -> None:
        """Take the file as it is on disk now (raises RdrkitError/OSError when it cannot)."""
        from rdrkit.syntax import format_kb

        self.session.reload()
        self._record("reload", text=format_kb(self.session.kb))

    def replay(self, o: Any, event: ReplayEvent) -> Outcome | None:
        """Apply one recorded event; the Outcome of a replayed rule, else None."""
        from rdrkit.syntax import parse, parse_condition

        if event.kind == "undo" and self.session.can_undo:
            return self.undo()
        if event.kind == "reload" and event.text is not None:
            self.session.kb = parse(event.text, source=str(self.session.path))
            self.session.save()  # the replay's own file takes what the recorded one had
            self._record("reload", text=event.text)
        elif event.kind == "rule" and event.condition and event.conclusion:
            return self.commit(
                o, parse_condition(event.condition), event.conclusion, by=event.by, accept=event.accept
            )
        elif event.kind == "agree":
            self.agree()
        return None

    def _record(self, kind: str, **fields: Any) -> None:
        if self.recorder is not None:
            self.recorder.record(kind, self._total(), **fields)
