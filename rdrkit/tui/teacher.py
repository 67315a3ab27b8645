"""The session's side of advice gathering: answers become rules, edits, undo/redo, recorded.

``Teacher`` knows nothing of Textual: the app calls it on the UI thread and shows the
``Outcome``. It owns the order of things that must not drift apart: the change is made and
saved, the answer recorded, and the Advice for the agent built from the same rule.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from rdrkit.conditions import Condition
from rdrkit.errors import RdrkitError
from rdrkit.tui.recording import Recorder, ReplayEvent
from rdrkit.tui.session import OutsideEditError, SaveError, TeachSession
from rdrkit.tui.trainer_factory import make_advice

__all__ = ["Outcome", "Teacher"]


@dataclass(frozen=True)
class Outcome:
    """What became of an answer or an edit: the Advice for the agent and what to tell the person.

    ``saved`` is False when the change is in the session but not in the file:
    ``outside_edit`` says the file changed on disk, ``save_error`` that the OS refused the
    write. ``error`` is set when nothing changed at all.
    """

    advice: Any = None
    text: str = ""
    saved: bool = False
    line: int | None = None
    error: str | None = None
    outside_edit: str | None = None
    save_error: str | None = None
    path: str | None = None  # the rule added, by its tree path (a stable anchor; lines move)
    parent: str | None = None  # in a @kind multiple tree, the rule it went under ("": the root)


class Teacher:
    """Commits rules to the session, edits, undoes and reloads, and records each of these."""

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
        self,
        o: Any,
        condition: Condition,
        conclusion: str,
        *,
        by: str | None = None,
        accept: bool = False,
        parent: str = "",
    ) -> Outcome:
        """Add ``IF condition: conclusion`` for the opportunity's case, save it, record it.

        ``parent``: in a ``@kind multiple`` tree, the rule the new one goes under (the root,
        ``""``, by default)."""
        from rdrkit.multiple import STOP
        from rdrkit.syntax import format_condition

        multiple = self.session.kb.header.multiple
        # a stopping rule names no action (it withdraws its parent's conclusion)
        action = None if multiple and conclusion == STOP else self.schema.action_of(conclusion)
        text = f"IF {format_condition(condition)}: {conclusion}"
        advice = make_advice(action, condition, conclusion)
        path = None
        try:
            ins = self.session.add_rule(
                o.case,
                condition,
                conclusion,
                episode=o.episode,
                step=o.step,
                by=by,
                accept_cornerstone_change=accept,
                parent=parent,
            )
            path = ins.path
            if multiple:
                advice = self.multiple_advice(o, conclusion)
            outcome = Outcome(
                advice, text, True, self.session.line_of(path), path=path, parent=parent if multiple else None
            )
        except OutsideEditError as err:
            outcome = Outcome(
                self.multiple_advice(o, conclusion) if multiple else advice, text, outside_edit=str(err)
            )
        except SaveError as err:
            outcome = Outcome(
                self.multiple_advice(o, conclusion) if multiple else advice, text, save_error=str(err)
            )
        except RdrkitError as err:
            return Outcome(make_advice(action) if action is not None else None, text, error=str(err))
        fields: dict[str, Any] = {"parent": parent} if multiple else {}
        self._record(
            "rule",
            condition=format_condition(condition),
            conclusion=conclusion,
            accept=accept,
            by=by,
            **fields,
        )
        return outcome

    def multiple_advice(self, o: Any, conclusion: str) -> Any:
        """The answer for the agent after an MCRDR rule went in (the tree is the session's now).

        The rule is in the session's tree already, and the agent gets that tree between two
        steps; so the advice carries no rule (the agent's own insertion, always under the
        root, would put it elsewhere). On this step the agent takes the new rule's action
        (a conclusion added or put in place of a wrong one); after a STOP, the first action
        the case still gets when the one it meant to take is no longer acceptable, else its
        own choice.
        """
        from rdrkit.multiple import STOP, classify_all

        now = classify_all(self.session.kb, o.case).advice
        if conclusion != STOP:
            action = self.schema.action_of(conclusion)
        elif getattr(o, "intended_conclusion", None) in now:
            action = None
        else:
            actions = [a for c in now if (a := self.schema.action_of(c)) is not None]
            action = actions[0] if actions else None
        return make_advice(action)

    def agree(self) -> None:
        self._record("agree")

    def _saving(self, kind: str, change: Callable[[], Any], **fields: Any) -> Outcome:
        """Make an edit, record it, and say whether it reached the file."""
        try:
            change()
        except OutsideEditError as err:
            outcome = Outcome(outside_edit=str(err))
        except SaveError as err:
            outcome = Outcome(save_error=str(err))
        except (RdrkitError, KeyError) as err:
            return Outcome(error=str(err))
        else:
            outcome = Outcome(saved=True)
        self._record(kind, **fields)
        return outcome

    def undo(self) -> Outcome:
        return self._saving("undo", self.session.undo)

    def redo(self) -> Outcome:
        return self._saving("redo", self.session.redo)

    def edit(self, path: str, condition: Condition, conclusion: str, *, accept: bool = False) -> Outcome:
        from rdrkit.syntax import format_condition

        return self._saving(
            "edit",
            lambda: self.session.edit_rule(path, condition, conclusion, accept_cornerstone_change=accept),
            path=path,
            condition=format_condition(condition),
            conclusion=conclusion,
            accept=accept,
        )

    def delete(self, path: str) -> Outcome:
        return self._saving("delete", lambda: self.session.delete_leaf(path), path=path)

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
        if event.kind == "redo" and self.session.can_redo:
            return self.redo()
        if event.kind == "delete" and event.path is not None:
            return self.delete(event.path)
        if event.kind == "edit" and event.path is not None and event.condition and event.conclusion:
            return self.edit(
                event.path, parse_condition(event.condition), event.conclusion, accept=event.accept
            )
        if event.kind == "reload" and event.text is not None:
            self.session.kb = parse(event.text, source=str(self.session.path))
            self.session.save()  # the replay's own file takes what the recorded one had
            self._record("reload", text=event.text)
        elif event.kind == "rule" and event.condition and event.conclusion:
            return self.commit(
                o,
                parse_condition(event.condition),
                event.conclusion,
                by=event.by,
                accept=event.accept,
                parent=event.parent,
            )
        elif event.kind == "agree":
            self.agree()
        return None

    def record_telemetry(self, rows: list[dict[str, Any]]) -> None:
        """Write the per-rule telemetry (at the end of a recorded session)."""
        self._record("telemetry", rules=rows)

    def _record(self, kind: str, **fields: Any) -> None:
        if self.recorder is not None:
            self.recorder.record(kind, self._total(), **fields)
