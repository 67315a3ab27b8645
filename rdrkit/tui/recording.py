"""Recording a teaching session to a file, and replaying it.

A recording is JSON Lines: a header (env, agent, seed, the agent's advice retention, the KB
text at the start) and then one
event per answer (``rule``, ``agree``), edit (``undo``, ``redo``, ``edit``, ``delete``) and
``reload``, each stamped with ``total``:
how many environment steps had been taken when it happened. Training is deterministic for a
seed and the same answers at the same steps, so replaying the events reproduces the session:
the same rules, in the same places, and the same learning curve. A recording without a
retention (made before it could be chosen) replays with "ppr", the only one there was then.

Each event is flushed and fsynced as it is written, so a killed session keeps its recording.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rdrkit.agents.knobs import SESSION_RETENTION
from rdrkit.errors import RdrValueError
from rdrkit.fileio import read_bytes
from rdrkit.tui.advisor import HumanAdvisor

__all__ = ["Recorder", "Recording", "ReplayAdvisor", "ReplayEvent", "read_recording"]

FORMAT = "rdrkit-teach-recording/1"
# Events that happen between two steps (the rest answer the step they are recorded at).
_BETWEEN_STEPS = ("undo", "redo", "edit", "delete", "reload")


@dataclass(frozen=True)
class ReplayEvent:
    """One recorded event: ``rule``, ``agree``, ``undo``, ``redo``, ``edit``, ``delete``, ``reload``.

    ``telemetry`` events (per-rule figures written at the end) are read and not replayed.
    """

    kind: str
    total: int
    condition: str | None = None
    conclusion: str | None = None
    accept: bool = False
    by: str | None = None
    text: str | None = None  # the file's text after a reload
    path: str | None = None  # the rule an edit or a delete changed
    parent: str = ""  # a rule's place in a @kind multiple tree: the rule it went under


@dataclass(frozen=True)
class Recording:
    """A whole recording: where it started, and what happened."""

    env: str
    agent: str
    seed: int
    kb_text: str
    events: tuple[ReplayEvent, ...]
    retention: str = "ppr"  # Knobs.retention; older recordings have none and were made with "ppr"


class Recorder:
    """Appends events to a recording file as the session goes."""

    def __init__(
        self, path: Path, *, env: str, agent: str, seed: int, kb_text: str, retention: str = SESSION_RETENTION
    ) -> None:
        self.path = Path(path)
        # Open for the whole session (closed by close()); "x": never overwrite a recording.
        self._file = open(self.path, "x", encoding="utf-8")  # noqa: SIM115
        self._write(
            {
                "format": FORMAT,
                "env": env,
                "agent": agent,
                "seed": seed,
                "retention": retention,
                "kb": kb_text,
            }
        )

    def record(self, kind: str, total: int, **fields: Any) -> None:
        self._write({"kind": kind, "total": total, **{k: v for k, v in fields.items() if v is not None}})

    def close(self) -> None:
        self._file.close()

    def _write(self, obj: dict[str, Any]) -> None:
        self._file.write(json.dumps(obj, sort_keys=True) + "\n")
        self._file.flush()
        os.fsync(self._file.fileno())


def read_recording(path: Path) -> Recording:
    """Read a recording; a damaged one gives a located ``RdrValueError``."""
    try:
        lines = read_bytes(path).decode("utf-8").splitlines()
    except UnicodeDecodeError:
        raise RdrValueError(f"{path}: not a teaching-session recording (not UTF-8 text)") from None
    try:
        head = json.loads(lines[0]) if lines else {}
        if not isinstance(head, dict) or head.get("format") != FORMAT:
            raise RdrValueError(f"{path}:1: not a teaching-session recording (expected format {FORMAT!r})")
        from rdrkit.agents.spec import RETENTIONS

        retention = head.get("retention", "ppr")
        if retention not in RETENTIONS:
            raise RdrValueError(
                f"{path}:1: unknown retention {retention!r} (expected one of {', '.join(RETENTIONS)})"
            )
        events = []
        for number, line in enumerate(lines[1:], start=2):
            if not line.strip():
                continue
            obj = json.loads(line)
            if isinstance(obj, dict) and obj.get("kind") == "telemetry":
                continue  # figures about the session, not something to replay
            try:
                events.append(
                    ReplayEvent(
                        kind=str(obj["kind"]),
                        total=int(obj["total"]),
                        condition=obj.get("condition"),
                        conclusion=obj.get("conclusion"),
                        accept=bool(obj.get("accept", False)),
                        by=obj.get("by"),
                        text=obj.get("text"),
                        path=obj.get("path"),
                        parent=str(obj.get("parent", "")),
                    )
                )
            except (KeyError, TypeError, ValueError) as err:
                raise RdrValueError(
                    f"{path}:{number}: a recording event needs 'kind' and 'total' ({err})"
                ) from None
    except json.JSONDecodeError as err:
        raise RdrValueError(f"{path}: damaged recording: {err.msg} at line {err.lineno}") from None
    return Recording(
        str(head.get("env", "")),
        str(head.get("agent", "rdr")),
        int(head.get("seed", 0)),
        str(head.get("kb", "")),
        tuple(events),
        str(retention),
    )


class ReplayAdvisor(HumanAdvisor):
    """Answers from a recording: at the recorded step, each event goes to the UI to be applied.

    ``request(opportunity, event)`` receives each ``ReplayEvent``; the UI applies it and
    answers with the Advice to give (None for agree/undo/reload). The person may still step in.
    """

    def __init__(self, events: tuple[ReplayEvent, ...], request: Callable[..., None]) -> None:
        super().__init__(request)
        self._events = list(events)
        self._calls = 0

    @property
    def remaining(self) -> int:
        return len(self._events)

    def before_step(self, index: int) -> None:
        """Apply the undo and reload events recorded before step ``index`` (training thread)."""
        while self._events and self._events[0].kind in _BETWEEN_STEPS and self._events[0].total <= index:
            self._ask(self.last, self._events.pop(0))

    def advise(self, opportunity: Any) -> Any:
        index = self._calls
        self._calls += 1
        self._see(opportunity)
        answer = None
        while self._events and self._events[0].total <= index:
            event = self._events.pop(0)
            answer = self._ask(opportunity, event)
            if event.kind in ("rule", "agree"):
                return answer
        if self.wants(opportunity):
            return self._maybe_ask(opportunity)
        return answer
