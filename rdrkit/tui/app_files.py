"""The teaching app's side that guards the file: outside edits, failed saves, reload and quit.

A mixin of ``TeachApp`` (``rdrkit.tui.app``): everything here is about what reaches the
disk, and about never losing a rule the person committed: a save the OS refuses offers
"save as", a reload that would drop unsaved rules or the undo history asks first, and
quitting with anything unsaved asks what to do with it.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from rdrkit.errors import RdrkitError
from rdrkit.tui.screens.choice import ChoiceScreen
from rdrkit.tui.screens.save_as import SaveAsScreen
from rdrkit.tui.teacher import Outcome

if TYPE_CHECKING:
    from textual.app import App

    from rdrkit.tui.advisor import HumanAdvisor
    from rdrkit.tui.recording import Recorder
    from rdrkit.tui.screens.main import MainScreen
    from rdrkit.tui.session import TeachSession
    from rdrkit.tui.teacher import Teacher
    from rdrkit.tui.telemetry import Telemetry
    from rdrkit.tui.training_loop import TrainingLoop

    _AppBase = App[int]
else:
    _AppBase = object

__all__ = ["FileGuard"]


class FileGuard(_AppBase):
    """File handling for ``TeachApp``; ``self`` is the app.

    A plain mixin at run time. For the type checker it is an ``App[int]`` that declares
    the parts of ``TeachApp`` it uses (``TeachApp`` sets or defines each of them), so that
    its methods are checked against the app's real types.
    """

    _conflict = False  # the file changed on disk since the session last wrote it
    _asking_save_as = False

    if TYPE_CHECKING:
        session: TeachSession
        teacher: Teacher
        telemetry: Telemetry
        advisor: HumanAdvisor
        recorder: Recorder | None
        loop: TrainingLoop | None
        _ending: bool
        main: MainScreen

        def telemetry_rows(self) -> list[dict[str, Any]]: ...
        def _push_kb(self) -> None: ...
        def _refresh_stats(self) -> None: ...
        def _note(self, line: str, style: str = "") -> None: ...

    def _watch_file(self) -> None:
        if not self._conflict and self.session.digest is not None and self.session.changed_on_disk():
            self._outside_edit(f"{self.session.path} was changed on disk by someone else")

    def _outside_edit(self, message: str) -> None:
        first = not self._conflict
        self._conflict = True
        self._refresh_stats()
        if first or self.session.dirty:
            self.notify(
                message + ". Press ctrl+r to reload it (the outside edit wins), or go on: "
                "the session will not overwrite it.",
                title="outside edit",
                severity="warning",
                timeout=12,
            )
            self._note(message, "bold red")

    def _saved_or_not(self, outcome: Outcome) -> None:
        """Tell the person when a change did not reach the file, and what they can do."""
        if outcome.outside_edit is not None:
            self._outside_edit(outcome.outside_edit)
        if outcome.save_error is not None:
            self._note(outcome.save_error, "bold red")
            self._offer_save_as(outcome.save_error)

    def _offer_save_as(self, reason: str, then: Any = None) -> None:
        if self._asking_save_as:
            return
        self._asking_save_as = True
        proposal = self.session.copy_name()
        if self.session.save_error and proposal.parent == self.session.path.parent:
            proposal = Path.home() / proposal.name  # the folder itself may be the problem

        def chosen(target: Path | None) -> None:
            self._asking_save_as = False
            if target is None:
                self.notify("the rules are kept in the session, not in a file", severity="warning")
                self._refresh_stats()
                return
            try:
                if target.exists():
                    raise RdrkitError(f"{target} exists; give a new name")
                self.session.save_as(target)
            except (RdrkitError, OSError) as err:
                self.notify(str(err), title="not saved", severity="error", timeout=10)
                self._offer_save_as(str(err), then)
                return
            self._conflict = False
            self.notify(f"saved to {target}; the session goes on with that file")
            self._note(f"saved to {target}", "green")
            self._refresh_stats()
            if then is not None:
                then()

        self.push_screen(SaveAsScreen(reason, proposal), chosen)

    # -- reload ---------------------------------------------------------------------------
    def action_reload(self) -> None:
        lost = []
        if self.session.dirty:
            lost.append("the session's rules that are not in the file")
        if self.session.can_undo or self.session.can_redo:
            lost.append("the undo history")
        if not lost:
            self._reload()
            return

        def answered(key: str | None) -> None:
            if key == "r":
                self._reload()

        self.push_screen(
            ChoiceScreen(
                "Reload from disk?",
                f"Reloading {self.session.path} drops {' and '.join(lost)}.",
                (("r", "Reload, drop them"), ("c", "Cancel")),
            ),
            answered,
        )

    def _reload(self) -> None:
        try:
            self.teacher.reload()
        except RdrkitError as err:
            self.notify(str(err), title="cannot reload", severity="error", timeout=10)
            return
        except OSError as err:
            self.notify(f"cannot read {self.session.path}: {err.strerror or err}", severity="error")
            return
        self._conflict = False
        self.telemetry.forget()
        self._push_kb()
        n = len(self.session.kb)
        self._note(f"reloaded {self.session.path}: {n} rule{'s' if n != 1 else ''}", "yellow")

    # -- quitting -------------------------------------------------------------------------
    async def action_quit(self) -> None:  # the command palette's "Quit" comes here too
        self.action_quit_session()

    def action_quit_session(self) -> None:
        from rdrkit.tui.screens.step_in import StepInScreen

        screen = self.screen
        if isinstance(screen, StepInScreen) and screen.has_draft:

            def leave(key: str | None) -> None:
                if key == "d":
                    self._close_session()

            self.push_screen(
                ChoiceScreen(
                    "A rule is being written",
                    "Quit and drop the rule not yet committed?",
                    (("d", "Drop it and quit"), ("c", "Cancel")),
                ),
                leave,
            )
            return
        if not self.session.dirty:
            self._close_session()
            return

        def answered(key: str | None) -> None:
            if key == "s":
                self._offer_save_as("Save the session's rules before quitting", then=self._close_session)
            elif key == "d":
                self._close_session(1)

        why = (
            f"{self.session.save_error}."
            if self.session.save_error
            else f"{self.session.path} changed on disk, so the session's rules are not written to it."
        )
        self.push_screen(
            ChoiceScreen(
                "Unsaved rules",
                why,
                (("s", "Save as… and quit"), ("d", "Discard and quit"), ("c", "Cancel")),
            ),
            answered,
        )

    def _close_session(self, code: int = 0) -> None:
        self._ending = True
        if self.loop is not None:
            self.loop.stop()
        self.advisor.end()
        self.workers.cancel_all()
        if self.recorder is not None:
            self.teacher.record_telemetry(self.telemetry_rows())
            self.recorder.close()
        self.exit(code, return_code=code)
