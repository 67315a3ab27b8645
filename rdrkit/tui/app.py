"""The teaching session: an agent trains in a worker thread while a person teaches it rules.

The app owns the knowledge-base session (the file) and the controls; the training thread
owns the trainer. They meet only through messages (thread -> UI) and the loop's and the
advisor's thread-safe controls (UI -> thread). What reaches the disk is ``FileGuard``'s
(``app_files.py``).
"""

from __future__ import annotations

import gc
import threading
import time
from dataclasses import replace
from typing import Any

from rich.text import Text
from textual import events, work
from textual.app import App
from textual.binding import Binding
from textual.notifications import Notify
from textual.widgets import Input
from textual.worker import get_current_worker

from rdrkit.agents.knobs import SESSION_RETENTION
from rdrkit.envs.schemas import schema_for
from rdrkit.tui.advisor import DemoAdvisor, HumanAdvisor, SessionEnded
from rdrkit.tui.app_files import FileGuard
from rdrkit.tui.breakpoints import Breakpoint
from rdrkit.tui.env_views import MOUNTAIN_CAR, frame_of
from rdrkit.tui.messages import (
    AdviceRequested,
    BrowserAsks,
    RuleCommitted,
    TrainingStopped,
    TrainingUpdate,
)
from rdrkit.tui.recording import Recorder, ReplayAdvisor, ReplayEvent
from rdrkit.tui.screens.answer_keys import AnswerScreen
from rdrkit.tui.screens.help import HelpScreen
from rdrkit.tui.screens.main import MainScreen
from rdrkit.tui.screens.review_marks import ReviewMarksScreen
from rdrkit.tui.screens.step_in import Decision, StepInScreen
from rdrkit.tui.screens.step_in_multiple import MultipleStepInScreen
from rdrkit.tui.session import TeachSession
from rdrkit.tui.teacher import Outcome, Teacher
from rdrkit.tui.telemetry import Telemetry, rule_fired
from rdrkit.tui.trainer_factory import TrainerFactory, describe, make_advice, make_trainer
from rdrkit.tui.training_loop import Snapshot, TrainingLoop

__all__ = ["TeachApp"]

# Seconds between two redraws while training runs: slow speeds show each step, fast ones
# change too quickly to read anyway, and at full speed each frame is CPU the trainer's core
# loses on a busy machine (docs/teaching.md, "Speed").
_DRAW_SLOW, _DRAW_FAST, _DRAW_MAX = 0.1, 0.25, 0.5
_TRAINING_ACTIONS = frozenset(
    {
        "toggle_run",
        "single_step",
        "step_in",
        "faster",
        "slower",
        "review",
        "undo",
        "redo",
        "reload",
        "breakpoints",
        "rules",
    }
)


class TeachApp(FileGuard, App[int]):
    """``rdrkit teach``: watch the agent, step in, add exception rules, see it follow them."""

    CSS_PATH = "teach.tcss"
    TITLE = "rdrkit teach"
    # No command palette: every key of the session is bound, and the palette, opened by a
    # stray ctrl+p, swallowed the keys typed after it (themes are all it would offer).
    ENABLE_COMMAND_PALETTE = False
    # Help and Quit first: the footer drops what does not fit, from the end.
    BINDINGS = [
        Binding("question_mark", "help", "Help", key_display="?"),
        # f1 works everywhere but is not listed: beside a screen's own ? Help it was a second one.
        Binding("f1", "help", "Help", show=False),
        ("q", "quit_session", "Quit"),
        ("space", "toggle_run", "Run/pause"),
        ("i", "step_in", "Step in"),
        ("b", "breakpoints", "Breaks"),
        ("t", "rules", "Rules"),
        ("n", "single_step", "Step"),
        Binding("plus,equals_sign", "faster", "Faster", key_display="+"),
        Binding("minus", "slower", "Slower", key_display="-"),
        ("r", "review", "Review"),
        ("u", "undo", "Undo"),
        Binding("y", "redo", "Redo", show=False),
        Binding("ctrl+r", "reload", "Reload", show=False),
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
        demo_speed: float = 1.0,
        recorder: Recorder | None = None,
        replay: tuple[ReplayEvent, ...] | None = None,
        trainer_factory: TrainerFactory | None = None,
        breakpoints: tuple[Breakpoint, ...] = (),
        baseline: bool = False,
        process: bool = False,
        retention: str = SESSION_RETENTION,
    ) -> None:
        super().__init__()
        self.session = session
        self.env_id = env_id
        self.agent = agent
        self.seed = seed
        self.retention = retention  # how the agent keeps advice (Knobs.retention; the paper's is "ppr")
        self.recorder = recorder
        self.schema = schema_for(env_id)
        self.conclusions = self.schema.conclusion_names
        self.teacher = Teacher(
            session, self.schema, recorder, lambda: self.loop.total_steps if self.loop else 0
        )
        self.telemetry = Telemetry()
        self.demo_speed = demo_speed
        self._start_running = running
        self._start_speed = speed
        self._factory: TrainerFactory = trainer_factory or make_trainer
        self._baseline = baseline
        request = self._request_from_thread
        self._process = process  # the trainer in a process of its own (trainer_process.py)
        self._demo_user = demo_user
        self._replay = replay
        if process:
            from rdrkit.tui.trainer_process import RemoteAdvisor

            self.advisor: HumanAdvisor = RemoteAdvisor(request)
        elif replay is not None:
            self.advisor = ReplayAdvisor(replay, request)
        elif demo_user is not None:
            self.advisor = DemoAdvisor(demo_user, request)
        else:
            self.advisor = HumanAdvisor(request)
        self.advisor.breakpoints = tuple(breakpoints)
        self.advisor.model = lambda: self.session.kb  # what the trainer is handed (an immutable value)
        self.loop: TrainingLoop | None = None  # or a ProcessLoop, which has the same controls
        self.snapshot: Snapshot | None = None
        self._latest: Snapshot | None = None  # arrived, not yet taken by the UI
        self._latest_lock = threading.Lock()
        self._drawn = 0.0
        self._draw_timer: Any = None
        self._ending = False
        self._map_size: tuple[int, int] | None = None
        self.baseline: Any = None  # a BaselineRun: the same seed without rules, in its own process
        self._behind_said = 0  # the length of the streak behind the baseline last told in the log

    # -- layout -------------------------------------------------------------------------
    def get_default_screen(self) -> MainScreen:
        self.main = MainScreen(self.env_id, self._title_text(), self.session.line_of_rule)
        return self.main

    def on_main_screen_ready(self) -> None:
        # What exists now (the imported modules, the widgets, the tree) lives as long as the
        # session: exempt it from the collector, whose full passes over it took 70-240 ms, and
        # a key arriving then waited that long (benchmarks/bench_teach.py).
        gc.freeze()
        n = len(self.session.kb)
        self._note(f"{self.session.path}: {n} rule{'s' if n != 1 else ''}. Press i to step in, ? for help.")
        for b in self.advisor.breakpoints:
            self._note(f"breakpoint: {b.describe()}", "yellow")
        self._refresh_stats()
        self.set_interval(1.0, self._watch_file)
        if self._baseline:
            from rdrkit.tui.baseline import BaselineRun

            self.baseline = BaselineRun(
                self.env_id, agent=self.agent, seed=self.seed, retention=self.retention, schema=self.schema
            )
            self.baseline.start()
        self._train()

    async def on_event(self, event: events.Event) -> None:
        # A person at the keys gets the GIL first: training rests longer for a moment.
        keys = (events.Key, events.MouseDown, events.MouseScrollUp, events.MouseScrollDown)
        if isinstance(event, keys) and self.loop is not None:
            self.loop.hold()
        if isinstance(event, events.Key) and not event.is_forwarded and isinstance(self.screen, AnswerScreen):
            self.screen.take_typing(event)  # a condition typed on a list goes to the IF field
        if (
            isinstance(event, events.Paste)
            and not event.is_forwarded
            and isinstance(self.screen, AnswerScreen)
        ):
            self.screen.take_paste()
        await super().on_event(event)

    # -- the training thread --------------------------------------------------------------
    @work(thread=True, exclusive=True, name="training", exit_on_error=False)
    def _train(self) -> None:
        worker = get_current_worker()
        self.advisor.cancelled = lambda: worker.is_cancelled
        if self._process:
            self._train_in_process(worker)
            return
        try:
            trainer = self._factory(
                self.env_id,
                agent=self.agent,
                advisor=self.advisor,
                seed=self.seed,
                kb=self.session.kb,
                retention=self.retention,
            )
            self.loop = TrainingLoop(
                trainer,
                self._deliver,
                running=self._start_running,
                max_fps=10,
                speed=self._start_speed,
                describe=lambda: describe(self.advisor),
                before_step=self.advisor.before_step if isinstance(self.advisor, ReplayAdvisor) else None,
                offered=lambda: self.advisor.offered,
                after_step=lambda record: self._after_step(trainer, record),
                frame=lambda: frame_of(trainer, self.main.map_size) if self.env_id != MOUNTAIN_CAR else None,
            )
            self.loop.run(cancelled=lambda: worker.is_cancelled)
        except SessionEnded:
            return
        except Exception as exc:
            self.post_message(TrainingStopped(f"{type(exc).__name__}: {exc}"))
            return
        self.post_message(TrainingStopped())

    def _process_config(self) -> dict[str, Any]:
        """What the training process needs to build its trainer and advisor."""
        return {
            "env_id": self.env_id,
            "agent": self.agent,
            "seed": self.seed,
            "retention": self.retention,
            "kb": self.session.kb,
            "breakpoints": self.advisor.breakpoints,
            "demo_user": self._demo_user,
            "replay": self._replay,
            "schema": self.schema,  # a schema registered from a header lives in this process only
        }

    def _train_in_process(self, worker: Any) -> None:
        from rdrkit.tui.trainer_process import ProcessLoop, RemoteAdvisor

        assert isinstance(self.advisor, RemoteAdvisor)
        try:
            loop = ProcessLoop(
                self._process_config(),
                self.advisor,
                self._deliver,
                running=self._start_running,
                speed=self._start_speed,
                on_figures=self.telemetry.set_figures,
            )
            self.telemetry.relay = loop.forget
            self.loop = loop  # type: ignore[assignment]  # a ProcessLoop has TrainingLoop's controls
            loop.run(cancelled=lambda: worker.is_cancelled)
        except Exception as exc:
            self.post_message(TrainingStopped(f"{type(exc).__name__}: {exc}"))
            return
        self.post_message(TrainingStopped())

    def _after_step(self, trainer: Any, record: Any) -> None:
        """Per-step bookkeeping in the training thread: telemetry, the crash breakpoint."""
        over = getattr(trainer, "episode", 0) != getattr(record, "episode", 0)
        o = self.advisor.last
        if o is not None:
            followed = getattr(record, "chosen_by", None) == "advice"
            fired, margin = rule_fired(trainer, o, self.schema)
            self.telemetry.on_step(
                o,
                followed,
                float(getattr(record, "reward", 0.0)),
                over,
                self.session.kb.no_advice,
                margin,
                getattr(trainer, "trials", None),
                fired=fired,
            )
        if self.advisor.breakpoints:  # only a crash breakpoint looks (gymnasium's unwrapped is a walk)
            env = getattr(trainer, "env", None)
            self.advisor.after_step(bool(getattr(getattr(env, "unwrapped", None), "crashed", False)))

    def _request_from_thread(self, opportunity: Any, proposal: Any = None) -> None:
        self.post_message(AdviceRequested(opportunity, proposal))

    def _deliver(self, snapshot: Snapshot) -> None:
        """A snapshot from the training side (any thread): only the newest is kept, and a
        message is posted only when the last one was taken, so a busy UI never queues
        snapshots it would draw one after the other."""
        with self._latest_lock:
            waiting = self._latest is not None
            self._latest = snapshot
        if not waiting:
            self.post_message(TrainingUpdate(snapshot))

    # -- messages -----------------------------------------------------------------------
    def on_training_update(self, message: TrainingUpdate) -> None:
        with self._latest_lock:
            self.snapshot, self._latest = self._latest or message.snapshot, None
        if self._ending or not self.screen_stack:
            return  # the last snapshots may arrive while the screens are being taken down
        # Drawn at a fixed rate while it runs (every step when paused or slow): a frame costs
        # the UI process milliseconds that the trainer's core would otherwise lose.
        s = self.snapshot
        interval = (
            0.0
            if not s.running
            else _DRAW_MAX
            if s.speed is None
            else _DRAW_SLOW
            if s.speed <= 30
            else _DRAW_FAST
        )
        wait = self._drawn + interval - time.monotonic()
        if wait > 0:
            if self._draw_timer is None:
                self._draw_timer = self.set_timer(wait, self._draw)
            return
        self._draw()

    def _draw(self) -> None:
        self._draw_timer = None
        if self._ending or not self.screen_stack or self.snapshot is None:
            return
        self._drawn = time.monotonic()
        self.main.marks = tuple(self.telemetry.marks)
        self._refresh_stats()
        set_size = getattr(self.loop, "set_size", None)  # the trainer's process draws the car map
        if set_size is not None and self.main.map_size != self._map_size:
            self._map_size = self.main.map_size
            set_size(self._map_size)
        from rdrkit.tui.screens.rule_browser import RuleBrowserScreen

        if isinstance(self.screen, RuleBrowserScreen):
            self.screen.show_figures(self.telemetry.figures(), self.session.kb)

    def on_notify(self, message: Notify) -> None:
        """A toast said again replaces the one still shown (its time starts again): the
        difference list's "the side is set by the cornerstone", once a key press, stacked
        eight deep down the screen."""
        new = message.notification
        for shown in list(self._notifications):
            if shown is not new and (shown.message, shown.title, shown.severity) == (
                new.message,
                new.title,
                new.severity,
            ):
                self._unnotify(shown)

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
            return
        args = (o, self.session.kb, self.conclusions, self.schema.feature_names)
        shared: dict[str, Any] = {
            "features": self.schema.features,
            "history": tuple(self.advisor.history),
            "reason": self.advisor.reason,
            "figures": self.telemetry.figures(),
        }
        screen: StepInScreen | MultipleStepInScreen
        if self.session.kb.header.multiple:
            # MCRDR: the case's conclusions, and a rule to stop, replace or add one
            screen = MultipleStepInScreen(*args, **shared)
        else:
            screen = StepInScreen(*args, demo=proposal, demo_speed=self.demo_speed, **shared)
        self.push_screen(screen, lambda d: self._decided(o, d, demo=proposal is not None))

    def on_rule_committed(self, message: RuleCommitted) -> None:
        style = "green" if message.saved else "bold red"
        anchor = self.session.anchor_of(message.path) if message.path else None
        note = (message.note or "").replace("{line}", "{line0}")
        anchors: tuple[object, ...] = (anchor,) if anchor is not None else ()
        if anchor is None:
            note = note.replace("{line0}", f"line {self.session.line_of(message.path)}")
        if message.parent is not None:  # MCRDR: where it went, by the parent's anchor too
            parent = self.session.anchor_of(message.parent)
            if message.parent == "":
                where = "under the root"
            elif parent is None:
                where = f"under line {self.session.line_of(message.parent)}"
            else:
                where, anchors = f"under {{line{len(anchors)}}}", (*anchors, parent)
            note = f"{where}; {note}" if note else where
        line = f"rule {message.text}" + (f"  ({note})" if note else "")
        self.main.note(line, style, rules=anchors, rdr=message.text)

    # -- answers ------------------------------------------------------------------------
    def _decided(self, current: Any, decision: Decision | None, *, demo: bool = False) -> None:
        if decision is not None and decision.stop_reviewing:
            self.advisor.stop_reviewing()
            self._note("stopped reviewing: no more automatic step-ins (b and r turn them on again)", "yellow")
            self._refresh_stats()
        if decision is None or decision.condition is None or decision.conclusion is None:
            self.teacher.agree()
            self.advisor.agreed(current)
            self._note(f"agreed: {current.intended_conclusion}", "dim")
            self.advisor.answer(None)
            return
        o = decision.opportunity or current
        outcome = self.teacher.commit(
            o,
            decision.condition,
            decision.conclusion,
            by=self._demo_tag() if demo else None,
            accept=decision.accept_cornerstone_change,
            parent=decision.parent,
        )
        self._show(outcome)
        if outcome.error is None:
            self.telemetry.rule_added(current.episode)
        advice = outcome.advice
        if o is not current and advice is not None:
            # Taught on an earlier step: the agent gets what the new tree says now, not the rule.
            conclusion = self._now_says(current)
            advice = make_advice(self.schema.action_of(conclusion)) if conclusion else None
        self.advisor.answer(advice)

    def _now_says(self, o: Any) -> str | None:
        from rdrkit.multiple import classify_all

        advice = classify_all(self.session.kb, o.case).advice  # the first, for an MCRDR tree
        return advice[0] if advice else None

    def _show(self, outcome: Outcome | None, *, quiet: bool = False) -> None:
        """Tell the person what became of an answer, and hand the agent the new model."""
        if outcome is None:
            self._push_kb()
            return
        if outcome.error is not None:
            if not quiet:
                self.notify(outcome.error, title="not done", severity="error", timeout=8)
            self._note(f"not done: {outcome.error}", "red")
            return
        self._saved_or_not(outcome)
        if outcome.text:
            note = (
                ("saved, {line}" if outcome.path else "saved")
                if outcome.saved
                else "kept in the session, not saved"
            )
            self.post_message(
                RuleCommitted(outcome.path or "", outcome.text, outcome.saved, note, outcome.parent)
            )
        self._push_kb()

    # -- actions ------------------------------------------------------------------------
    def check_action(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        # Training keys belong to the main screen; on the others they would act unseen.
        if action in _TRAINING_ACTIONS and len(self.screen_stack) > 1:
            return False
        # In a text field q and ? are letters: the footer shows the field's ^c Quit, f1 Help.
        return not (action in ("quit_session", "help") and isinstance(self.focused, Input))

    def action_quit_typing(self) -> None:
        self.action_quit_session()

    def action_help_typing(self) -> None:
        self.action_help()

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

    def action_breakpoints(self) -> None:
        from rdrkit.tui.screens.breakpoints import BreakpointsScreen

        def chosen(points: tuple[Breakpoint, ...] | None) -> None:
            if points is not None:
                self.advisor.breakpoints = points
                self._refresh_stats()

        from rdrkit.tui.rulecheck import example_condition

        names = self.schema.feature_names
        example = example_condition(self.snapshot.case if self.snapshot else None, names)
        self.push_screen(BreakpointsScreen(self.advisor.breakpoints, names, example), chosen)

    def action_rules(self) -> None:
        from rdrkit.tui.screens.rule_browser import RuleBrowserScreen

        browser = RuleBrowserScreen(
            self.session.kb,
            self.telemetry.figures(),
            self.conclusions,
            self.schema.feature_names,
            specs=self.schema.features,
        )
        self.push_screen(browser)

    def on_browser_asks(self, message: BrowserAsks) -> None:
        """A change the rule browser asks for: made here, and the browser told what became of it."""
        path, edit = message.path, message.edit
        outcome: Outcome | None = None
        if message.kind == "edit" and path is not None:
            self.telemetry.forget(path, exact=True)  # a new rule, new figures
            outcome = self.teacher.edit(
                path, edit.condition, edit.conclusion, accept=edit.accept_cornerstone_change
            )
            done = "edited and saved (u undoes it)"
        elif message.kind == "delete" and path is not None:
            self.telemetry.forget(path)
            outcome, done = self.teacher.delete(path), "deleted (u undoes it)"
        elif message.kind == "undo":
            can = self.session.can_undo
            outcome, done = (
                (self.teacher.undo(), "undone (y redoes it)") if can else (None, "nothing to undo")
            )
        else:
            can = self.session.can_redo
            outcome, done = (self.teacher.redo(), "redone") if can else (None, "nothing to redo")
        if outcome is not None:
            self._show(outcome)
        from rdrkit.tui.screens.rule_browser import RuleBrowserScreen

        if isinstance(self.screen, RuleBrowserScreen):
            self.screen.done(self.session.kb, outcome, done)

    def action_undo(self) -> None:
        if not self.session.can_undo:
            self.notify("nothing to undo: no change was made in this session", severity="warning")
            return
        what = self.session._undo[-1].what
        self._show(self.teacher.undo())
        self._note(f"undone: the last {'rule added' if what == 'add' else what}", "yellow")

    def action_redo(self) -> None:
        if not self.session.can_redo:
            self.notify("nothing to redo", severity="warning")
            return
        self._show(self.teacher.redo())
        self._note("redone", "yellow")

    def action_help(self) -> None:
        if not isinstance(self.screen, HelpScreen):
            # One help screen for the session: its rendered text is kept between openings
            # (rendering the Markdown took most of the time a `?` waited, 100-300 ms).
            if not self.is_screen_installed("help"):
                self.install_screen(HelpScreen(), "help")
            self.push_screen("help")

    def exit(self, *args: Any, **kwargs: Any) -> None:
        self._ending = True  # snapshots still arriving are not drawn on screens going away
        super().exit(*args, **kwargs)

    def on_unmount(self) -> None:
        # However the app ends, release the training thread (it may wait for an answer).
        self._ending = True
        if self.loop is not None:
            self.loop.stop()
        self.advisor.end()
        if self.baseline is not None:
            self.baseline.stop()

    # -- helpers ------------------------------------------------------------------------
    def telemetry_rows(self) -> list[dict[str, Any]]:
        figures = self.telemetry.figures()
        return [f.as_dict(path, self.session.line_of(path)) for path, f in sorted(figures.items())]

    def _push_kb(self) -> None:
        if self.loop is not None:
            self.loop.set_kb(self.session.kb)
        self.main.relabel()  # the log's rule lines as they stand now
        self._refresh_stats()

    def _change_speed(self, delta: int) -> None:
        if self.loop is None:
            return
        self.loop.change_speed(delta)
        self._refresh_stats()

    def _refresh_stats(self) -> None:
        if self.loop is not None and self.snapshot is not None:
            s = replace(self.snapshot, running=self.loop.running, speed=self.loop.speed)
            self.main.show(self._with_baseline(s))
        file_state = "NOT SAVED" if self.session.dirty else "changed on disk" if self._conflict else "saved"
        auto = [f"review {', '.join(sorted(self.advisor.review))}"] if self.advisor.review else []
        auto += [b.text for b in self.advisor.breakpoints if b.enabled]
        self.main.show_state(
            rules=len(self.session.kb),
            file_state=file_state,
            review="; ".join(auto),
            title=self._title_text(),
        )

    def _with_baseline(self, s: Snapshot) -> Snapshot:
        """The snapshot with the baseline's episodes beside the taught agent's (the same
        episodes: the curve pairs them from the end), and what the comparison says."""
        if self.baseline is None:
            return s
        self.baseline.want(s.episodes + 1)  # level with the episode the taught agent is in
        steps, rewards = self.baseline.curve()
        first = s.episodes - len(s.episode_steps)  # the episode number of the curve's first value
        shown = range(first, min(s.episodes, len(steps)))
        s = replace(
            s,
            baseline_steps=tuple(steps[i] for i in shown),
            baseline_rewards=tuple(rewards[i] for i in shown),
        )
        self._tell_standing(s)
        return s

    def _tell_standing(self, s: Snapshot) -> None:
        """Say in the status line (and once in the log) when the taught agent has fallen
        behind the baseline for BEHIND episodes in a row, naming the rules it followed most."""
        from rdrkit.tui.baseline import BEHIND, behind

        mc = self.env_id == MOUNTAIN_CAR
        taught = s.episode_steps if mc else s.episode_rewards
        base = s.baseline_steps if mc else s.baseline_rewards
        n = behind(taught[: len(base)], base, higher_better=not mc)
        if n < BEHIND:
            self._behind_said = 0
            self.main.standing = ""
            return
        counts = {
            path: sum(f.recent[-n:]) for path, f in self.telemetry.figures().items() if sum(f.recent[-n:])
        }
        top = sorted(counts, key=lambda p: -counts[p])[:3]
        head = f"behind the no-rules agent for {n} episodes in a row"
        named = ", ".join(f"line {self.session.line_of(p)} ({counts[p]}×)" for p in top)
        self.main.standing = head + (
            f"; followed most then: {named}" if named else "; no rule was followed then"
        )
        if not self._behind_said:
            # In the log each rule is named by its anchor, so the line given stays the rule's
            # line after later edits (a rule with no provenance has none: its line as now).
            anchors: list[tuple[object, ...]] = []
            parts = []
            for p in top:
                anchor = self.session.anchor_of(p)
                if anchor is None:
                    parts.append(f"line {self.session.line_of(p)} ({counts[p]}×)")
                else:
                    parts.append(f"{{line{len(anchors)}}} ({counts[p]}×)")
                    anchors.append(anchor)
            said = head + (
                f"; followed most then: {', '.join(parts)}" if parts else "; no rule was followed then"
            )
            self.main.note(
                said + " (t shows what following each rule has done)", "bold yellow", rules=tuple(anchors)
            )
        self._behind_said = n

    def _note(self, line: str, style: str = "") -> None:
        self.main.note(line, style)

    def _demo_tag(self) -> str:
        name = str(getattr(self._demo_user, "name", "demo"))
        return name if name.startswith("sim:") else f"sim:{name}"

    def _title_text(self) -> Text:
        text = Text(" rdrkit teach ", "bold reverse")
        if self.session.dirty:
            text.append(" NOT SAVED ", "bold white on red")
        elif self._conflict:
            text.append(" CHANGED ON DISK ", "bold black on yellow")
        text.append(f"  {self.session.path}  ·  {self.env_id}  ·  agent {self.agent}  ·  seed {self.seed}")
        more = f"  ·  retention {self.retention}"
        if text.cell_len + len(more) <= self.size.width:  # on a narrow screen, none of it rather than part
            text.append(more)
        return text
