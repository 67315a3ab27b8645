"""The teaching session: an agent trains in a worker thread while a person teaches it rules.

The app owns the knowledge-base session (the file) and the controls; the training thread
owns the trainer. They meet only through messages (thread -> UI) and the loop's and the
advisor's thread-safe controls (UI -> thread).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Any

from rich.text import Text
from textual import events, work
from textual.app import App
from textual.binding import Binding
from textual.worker import get_current_worker

from rdrkit.envs.schemas import schema_for
from rdrkit.errors import RdrkitError
from rdrkit.tui.advisor import DemoAdvisor, HumanAdvisor, SessionEnded
from rdrkit.tui.messages import AdviceRequested, RuleCommitted, TrainingStopped, TrainingUpdate
from rdrkit.tui.recording import Recorder, ReplayAdvisor, ReplayEvent
from rdrkit.tui.screens.choice import ChoiceScreen
from rdrkit.tui.screens.help import HelpScreen
from rdrkit.tui.screens.review_marks import ReviewMarksScreen
from rdrkit.tui.screens.step_in import Decision, StepInScreen
from rdrkit.tui.screens.training import MOUNTAIN_CAR, TrainingScreen
from rdrkit.tui.session import TeachSession
from rdrkit.tui.teaching import Outcome, Teacher
from rdrkit.tui.training import describe, frame_of, make_trainer
from rdrkit.tui.worker import SPEEDS, Snapshot, TrainingLoop

__all__ = ["TeachApp"]

_TRAINING_ACTIONS = frozenset(
    {"toggle_run", "single_step", "step_in", "faster", "slower", "review", "undo", "reload"}
)


class TeachApp(App[int]):
    """``rdrkit teach``: watch the agent, step in, add exception rules, see it follow them."""

    CSS_PATH = "teach.tcss"
    TITLE = "rdrkit teach"
    BINDINGS = [
        ("space", "toggle_run", "Run/pause"),
        ("n", "single_step", "Step"),
        ("i", "step_in", "Step in"),
        Binding("plus,equals_sign", "faster", "Faster", key_display="+"),
        Binding("minus", "slower", "Slower", key_display="-"),
        ("r", "review", "Review"),
        ("u", "undo", "Undo"),
        Binding("ctrl+r", "reload", "Reload", show=False),
        Binding("question_mark,f1", "help", "Help", key_display="?/f1"),
        ("q", "quit_session", "Quit"),
        Binding("ctrl+c", "quit_session", "Quit", show=False, priority=True),
    ]

    def __init__(
        self,
        session: TeachSession,
        env_id: str,
        *,
        agent: str = "rdr",
        seed: int = 0,
        running: bool = True,
        speed: float | None = 100,
        demo_user: Any = None,
        recorder: Recorder | None = None,
        replay: tuple[ReplayEvent, ...] | None = None,
        trainer_factory: Callable[..., Any] | None = None,
    ) -> None:
        super().__init__()
        self.session = session
        self.env_id = env_id
        self.agent = agent
        self.seed = seed
        self.recorder = recorder
        self.schema = schema_for(env_id)
        self.conclusions = self.schema.conclusion_names
        self.teacher = Teacher(
            session, self.schema, recorder, lambda: self.loop.total_steps if self.loop else 0
        )
        self._start_running = running
        self._start_speed = speed
        self._factory = trainer_factory or make_trainer
        request = self._request_from_thread
        if replay is not None:
            self.advisor: HumanAdvisor = ReplayAdvisor(replay, request)
        elif demo_user is not None:
            self.advisor = DemoAdvisor(demo_user, request)
        else:
            self.advisor = HumanAdvisor(request)
        self.loop: TrainingLoop | None = None
        self.snapshot: Snapshot | None = None
        self._conflict = False  # the file changed on disk since the session last wrote it
        self._ending = False

    # -- layout -------------------------------------------------------------------------
    def get_default_screen(self) -> TrainingScreen:
        self.main = TrainingScreen(self.env_id, self._title_text())
        return self.main

    def on_main_screen_ready(self) -> None:
        self._note(f"{self.session.path}: {len(self.session.kb)} rule(s). Press i to step in, ? for help.")
        self._refresh_stats()
        self.set_interval(1.0, self._watch_file)
        self._train()

    async def on_event(self, event: events.Event) -> None:
        # A person at the keys gets the GIL first: training rests longer for a moment.
        if isinstance(event, (events.Key, events.MouseDown, events.MouseScrollUp, events.MouseScrollDown)):
            if self.loop is not None:
                self.loop.hold()
        await super().on_event(event)

    # -- the training thread --------------------------------------------------------------
    @work(thread=True, exclusive=True, name="training", exit_on_error=False)
    def _train(self) -> None:
        worker = get_current_worker()
        self.advisor.cancelled = lambda: worker.is_cancelled
        try:
            trainer = self._factory(
                self.env_id, agent=self.agent, advisor=self.advisor, seed=self.seed, kb=self.session.kb
            )
            self.loop = TrainingLoop(
                trainer,
                lambda s: self.post_message(TrainingUpdate(s)),
                running=self._start_running,
                max_fps=10,
                speed=self._start_speed,
                describe=lambda: describe(self.advisor),
                before_step=self.advisor.before_step if isinstance(self.advisor, ReplayAdvisor) else None,
                frame=lambda: frame_of(trainer, self.main.map_size) if self.env_id != MOUNTAIN_CAR else None,
            )
            self.loop.run(cancelled=lambda: worker.is_cancelled)
        except SessionEnded:
            return
        except Exception as exc:
            self.post_message(TrainingStopped(f"{type(exc).__name__}: {exc}"))
            return
        self.post_message(TrainingStopped())

    def _request_from_thread(self, opportunity: Any, proposal: Any = None) -> None:
        self.post_message(AdviceRequested(opportunity, proposal))

    # -- messages -----------------------------------------------------------------------
    def on_training_update(self, message: TrainingUpdate) -> None:
        self.snapshot = message.snapshot
        if self._ending:
            return  # the last snapshots may arrive while the screens are being taken down
        self.main.show(message.snapshot)
        self._refresh_stats()

    def on_training_stopped(self, message: TrainingStopped) -> None:
        if message.error:
            self._note(f"training stopped: {message.error}", "bold red")
            self.notify(message.error, title="training stopped", severity="error", timeout=10)

    def on_advice_requested(self, message: AdviceRequested) -> None:
        o, proposal = message.opportunity, message.proposal
        if isinstance(proposal, ReplayEvent):
            outcome = self.teacher.replay(o, proposal)
            self._show(outcome)
            self.advisor.answer(None if outcome is None else outcome.advice)
        elif proposal is not None:  # the demonstration's simulated user gave a rule
            outcome = self.teacher.commit(
                o, proposal.condition, proposal.conclusion, by=self._demo_tag(), accept=True
            )
            self._show(outcome, quiet=True)
            self.advisor.answer(outcome.advice)
        else:
            screen = StepInScreen(o, self.session.kb, self.conclusions, self.schema.feature_names)
            self.push_screen(screen, lambda d: self._decided(o, d))

    def on_rule_committed(self, message: RuleCommitted) -> None:
        style = "green" if message.saved else "bold red"
        self._note(f"rule {message.text}" + (f"  ({message.note})" if message.note else ""), style)

    # -- answers ------------------------------------------------------------------------
    def _decided(self, opportunity: Any, decision: Decision | None) -> None:
        if decision is None or decision.condition is None or decision.conclusion is None:
            self.teacher.agree()
            self._note(f"agreed: {opportunity.intended_conclusion}", "dim")
            self.advisor.answer(None)
            return
        outcome = self.teacher.commit(
            opportunity, decision.condition, decision.conclusion, accept=decision.accept_cornerstone_change
        )
        self._show(outcome)
        self.advisor.answer(outcome.advice)

    def _show(self, outcome: Outcome | None, *, quiet: bool = False) -> None:
        """Tell the person what became of an answer, and hand the agent the new model."""
        if outcome is None:
            self._push_kb()
            return
        if outcome.error is not None:
            if not quiet:
                self.notify(outcome.error, title="rule not added", severity="error", timeout=8)
            self._note(f"rule not added: {outcome.error}", "red")
            return
        if outcome.outside_edit is not None:
            self._outside_edit(outcome.outside_edit)
        if outcome.text:
            note = (
                (f"saved at line {outcome.line}" if outcome.line else "saved")
                if outcome.saved
                else "kept in the session, not saved"
            )
            self.post_message(RuleCommitted("", outcome.text, outcome.saved, note))
        self._push_kb()

    # -- actions ------------------------------------------------------------------------
    def check_action(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        # Training keys belong to the main screen; on the others they would act unseen.
        if action in _TRAINING_ACTIONS and len(self.screen_stack) > 1:
            return False
        return True

    def action_toggle_run(self) -> None:
        if self.loop is not None:
            self.loop.set_running(not self.loop.running)
            self._refresh_stats()

    def action_single_step(self) -> None:
        if self.loop is not None:
            if self.loop.running:
                self.loop.set_running(False)
            self.loop.single_step()

    def action_step_in(self) -> None:
        self.advisor.step_in()
        self._note("stepping in at the next step…", "yellow")
        if self.loop is not None and not self.loop.running:
            self.loop.single_step()

    def action_faster(self) -> None:
        self._change_speed(+1)

    def action_slower(self) -> None:
        self._change_speed(-1)

    def action_review(self) -> None:
        def chosen(marked: frozenset[str] | None) -> None:
            if marked is not None:
                self.advisor.review = set(marked)
                self._refresh_stats()

        self.push_screen(ReviewMarksScreen(self.conclusions, frozenset(self.advisor.review)), chosen)

    def action_undo(self) -> None:
        if not self.session.can_undo:
            self.notify("nothing to undo: no rule was added in this session", severity="warning")
            return
        self._show(self.teacher.undo())
        self._note("undone: the last rule added", "yellow")

    def action_reload(self) -> None:
        try:
            self.teacher.reload()
        except RdrkitError as err:
            self.notify(str(err), title="cannot reload", severity="error", timeout=10)
            return
        except OSError as err:
            self.notify(f"cannot read {self.session.path}: {err.strerror or err}", severity="error")
            return
        self._conflict = False
        self._push_kb()
        self._note(f"reloaded {self.session.path}: {len(self.session.kb)} rule(s)", "yellow")

    def action_help(self) -> None:
        if not isinstance(self.screen, HelpScreen):
            self.push_screen(HelpScreen())

    async def action_quit(self) -> None:  # the command palette's "Quit" comes here too
        self.action_quit_session()

    def on_unmount(self) -> None:
        # However the app ends, release the training thread (it may wait for an answer).
        self._ending = True
        if self.loop is not None:
            self.loop.stop()
        self.advisor.end()

    def action_quit_session(self) -> None:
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
                target = self.session.save_copy()
                self.notify(f"saved a copy: {target}")
                self._close_session()
            elif key == "d":
                self._close_session()

        self.push_screen(
            ChoiceScreen(
                "Unsaved rules",
                f"{self.session.path} changed on disk, so the session's rules are not written to it.",
                (("s", "Save a copy and quit"), ("d", "Discard and quit"), ("c", "Cancel")),
            ),
            answered,
        )

    # -- helpers ------------------------------------------------------------------------
    def _close_session(self) -> None:
        self._ending = True
        if self.loop is not None:
            self.loop.stop()
        self.advisor.end()
        self.workers.cancel_all()
        if self.recorder is not None:
            self.recorder.close()
        self.exit(0)

    def _push_kb(self) -> None:
        if self.loop is not None:
            self.loop.set_kb(self.session.kb)
        self._refresh_stats()

    def _change_speed(self, delta: int) -> None:
        if self.loop is None:
            return
        index = SPEEDS.index(self.loop.speed) if self.loop.speed in SPEEDS else 4
        self.loop.set_speed(SPEEDS[min(max(index + delta, 0), len(SPEEDS) - 1)])
        self._refresh_stats()

    def _watch_file(self) -> None:
        if not self._conflict and self.session.stamp is not None and self.session.changed_on_disk():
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

    def _refresh_stats(self) -> None:
        if self.loop is not None and self.snapshot is not None:
            self.main.show(replace(self.snapshot, running=self.loop.running, speed=self.loop.speed))
        file_state = "NOT SAVED" if self.session.dirty else "changed on disk" if self._conflict else "saved"
        self.main.show_state(
            rules=len(self.session.kb), file_state=file_state, review=", ".join(sorted(self.advisor.review))
        )

    def _note(self, line: str, style: str = "") -> None:
        self.main.note(line, style)

    def _demo_tag(self) -> str:
        name = str(getattr(getattr(self.advisor, "user", None), "name", "demo"))
        return name if name.startswith("sim:") else f"sim:{name}"

    def _title_text(self) -> Text:
        text = Text(" rdrkit teach ", "bold reverse")
        text.append(f"  {self.session.path}  ·  {self.env_id}  ·  agent {self.agent}  ·  seed {self.seed}")
        return text
