"""The trainer in a process of its own, so the UI and training do not share one GIL.

``ProcessLoop`` has the controls of ``TrainingLoop`` (the app cannot tell them apart) and
runs, in the app's worker thread, a child process that holds the trainer, a
``TrainingLoop`` and the advisor's logic (when to step in). They talk over one pipe: the
child sends snapshots (with the per-rule telemetry) and questions; the parent sends the
controls, new trees and answers. ``RemoteAdvisor`` is the parent's face of the child's
advisor: the app sets review marks and breakpoints on it and answers through it as it
would on a ``HumanAdvisor``. Started with "spawn": the parent has threads, and a forked
child would inherit their locks.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import threading
import time
from collections.abc import Callable
from typing import Any

from rdrkit.tui.advisor import HumanAdvisor, SessionEnded
from rdrkit.tui.breakpoints import Breakpoint
from rdrkit.tui.loop_controls import CONTROLS, LoopControls

__all__ = ["ProcessLoop", "RemoteAdvisor", "off_the_terminal"]


def off_the_terminal() -> None:
    """A training process's own output away from the terminal the session draws on.

    A child inherits the terminal as its stdout and stderr, and what it wrote there (gymnasium's
    "Taxi-v3 is out of date" warning, SDL's "XDG_RUNTIME_DIR is invalid" from a frame's render)
    was drawn over the session's top line. Both go to the null device, at the descriptors, so
    C libraries are silenced too; what the session must know comes over the pipe (an error is
    sent as one, and a child that dies is noticed by its parent).
    """
    import os

    null = os.open(os.devnull, os.O_WRONLY)
    try:
        for fd in (1, 2):
            os.dup2(null, fd)
    finally:
        os.close(null)


class RemoteAdvisor(HumanAdvisor):
    """The parent's side of the child's advisor: state set here is sent to the child."""

    def __init__(self, request: Callable[..., None], send: Callable[..., None] | None = None) -> None:
        self._send = send or (lambda *a: None)
        self._review: set[str] = set()
        self._breakpoints: tuple[Breakpoint, ...] = ()
        super().__init__(request)

    @property
    def review(self) -> set[str]:
        return self._review

    @review.setter
    def review(self, marks: set[str]) -> None:
        self._review = set(marks)
        self._send("review", set(marks))

    @property
    def breakpoints(self) -> tuple[Breakpoint, ...]:
        return self._breakpoints

    @breakpoints.setter
    def breakpoints(self, points: tuple[Breakpoint, ...]) -> None:
        self._breakpoints = tuple(points)
        self._send("breaks", tuple(points))

    def step_in(self, reason: str = "you pressed i") -> None:
        self._send("step_in", reason)

    def agreed(self, opportunity: Any) -> None:
        for _, path in self.given(opportunity):
            self._send("agreed", (opportunity.episode, path))

    def answer(self, advice: Any) -> None:
        self._send("answer", advice)

    def end(self) -> None:
        self._send("stop", None)


class ProcessLoop(LoopControls):
    """``TrainingLoop``'s controls (the same ``LoopControls``), for a trainer that steps in a
    child process: each control is applied here and sent to the child's loop."""

    def __init__(
        self,
        config: dict[str, Any],
        advisor: RemoteAdvisor,
        post: Callable[[Any], object],  # its result is ignored (post_message returns a bool)
        *,
        running: bool = True,
        speed: float | None = 100,
        on_figures: Callable[[dict[str, Any]], None] = lambda f: None,
    ) -> None:
        super().__init__(running=running, speed=speed)
        ctx = multiprocessing.get_context("spawn")
        self._conn, child = ctx.Pipe()
        self._lock = threading.Lock()
        self._advisor = advisor
        advisor._send = self._send
        self._post = post
        self._on_figures = on_figures
        self._held = 0.0
        self.total_steps = 0
        self.trainer = None  # in the child
        config = {**config, "running": running, "speed": speed}
        self._process = ctx.Process(target=_child_main, args=(child, config), daemon=True)

    @property
    def pid(self) -> int | None:
        """The training process's id (None before it started)."""
        return self._process.pid

    def _apply(self, kind: str, value: Any) -> None:
        if kind == "hold":
            # A key every few milliseconds need not be a message each: one per half second.
            now = time.monotonic()
            if now - self._held <= 0.5:
                return
            self._held = now
        self._send(kind, value)

    def set_size(self, size: tuple[int, int]) -> None:
        self._send("size", size)

    def forget(self, path: str | None, exact: bool) -> None:
        self._send("forget", (path, exact))

    def _send(self, kind: str, value: Any) -> None:
        # The child may be gone: the parent learns it from the pipe.
        with self._lock, contextlib.suppress(OSError, EOFError, ValueError):
            self._conn.send((kind, value))

    # -- the parent's reading thread -------------------------------------------------------
    def run(self, cancelled: Callable[[], bool] = lambda: False) -> None:
        import sys

        # Textual captures sys.stdout/stderr with objects that have no file descriptor, and
        # multiprocessing hands stderr's descriptor to its helper process: give it the real ones.
        captured = sys.stdout, sys.stderr
        if sys.__stderr__ is not None and sys.__stdout__ is not None:
            sys.stdout, sys.stderr = sys.__stdout__, sys.__stderr__
        try:
            self._process.start()
        finally:
            sys.stdout, sys.stderr = captured
        try:
            while not (self._stop or cancelled()):
                if not self._conn.poll(0.1):
                    if not self._process.is_alive():
                        raise RuntimeError("the training process ended unexpectedly")
                    continue
                kind, value = self._conn.recv()
                if kind == "snapshot":
                    snapshot, figures = value
                    self.total_steps = snapshot.total_steps
                    self._on_figures(figures)
                    self._post(snapshot)
                elif kind == "ask":
                    opportunity, extra, reason, history, last = value
                    a = self._advisor
                    a.reason, a.history, a.last = reason, history, last
                    a._request(opportunity, *extra)
                elif kind == "error":
                    raise RuntimeError(value)
        except EOFError:
            if not self._stop:
                raise RuntimeError("the training process ended unexpectedly") from None
        finally:
            self._send("stop", None)
            self._process.join(3)
            if self._process.is_alive():
                self._process.kill()


def _child_main(conn: Any, config: dict[str, Any]) -> None:
    """The child: trainer, loop and advisor; controls read by a thread of its own."""
    off_the_terminal()
    from rdrkit.envs.schemas import schema_for
    from rdrkit.tui.advisor import DemoAdvisor
    from rdrkit.tui.env_views import MOUNTAIN_CAR, frame_of
    from rdrkit.tui.recording import ReplayAdvisor
    from rdrkit.tui.telemetry import Telemetry, rule_fired
    from rdrkit.tui.trainer_factory import DEFAULT_RETENTION, describe, make_trainer
    from rdrkit.tui.training_loop import TrainingLoop

    send_lock = threading.Lock()
    if config.get("schema") is not None:
        from rdrkit.envs.schemas import PAPER_ENV_IDS, register_schema

        if config["env_id"] not in PAPER_ENV_IDS:
            register_schema(config["schema"])

    def send(kind: str, value: Any) -> None:
        with send_lock:
            conn.send((kind, value))

    def request(opportunity: Any, *extra: Any) -> None:
        send("ask", (opportunity, extra, advisor.reason, tuple(advisor.history), advisor.last))

    if config.get("replay") is not None:
        advisor: HumanAdvisor = ReplayAdvisor(config["replay"], request)
    elif config.get("demo_user") is not None:
        advisor = DemoAdvisor(config["demo_user"], request)
    else:
        advisor = HumanAdvisor(request)
    advisor.breakpoints = tuple(config.get("breakpoints", ()))
    advisor.model = lambda: trainer.kb
    env_id = config["env_id"]
    retention = config.get("retention", DEFAULT_RETENTION)
    trainer = make_trainer(
        env_id,
        agent=config["agent"],
        advisor=advisor,
        seed=config["seed"],
        kb=config["kb"],
        retention=retention,
    )
    telemetry = Telemetry()
    schema = schema_for(env_id)
    size = [(60, 20)]
    no_advice = config["kb"].no_advice
    holder: dict[str, Any] = {}

    def after_step(record: Any) -> None:
        over = trainer.episode != record.episode
        if advisor.last is not None:
            fired, margin = rule_fired(trainer, advisor.last, schema)
            telemetry.on_step(
                advisor.last,
                record.chosen_by == "advice",
                float(record.reward),
                over,
                no_advice,
                margin,
                getattr(trainer, "trials", None),
                fired=fired,
            )
        if advisor.breakpoints:  # only a crash breakpoint looks (gymnasium's unwrapped is a walk)
            env = getattr(trainer, "env", None)
            advisor.after_step(bool(getattr(getattr(env, "unwrapped", None), "crashed", False)))

    loop = TrainingLoop(
        trainer,
        lambda s: send("snapshot", (s, telemetry.figures())),
        running=config["running"],
        max_fps=10,
        speed=config["speed"],
        describe=lambda: describe(advisor),
        before_step=advisor.before_step if isinstance(advisor, ReplayAdvisor) else None,
        offered=lambda: advisor.offered,
        after_step=after_step,
        frame=(lambda: frame_of(trainer, size[0])) if env_id != MOUNTAIN_CAR else None,
        rest=0.0,  # nothing here competes with the UI for a GIL
        rest_interactive=2.0,  # but for a core, on a busy machine, while keys are pressed
    )
    holder["loop"] = loop

    def controls() -> None:
        while True:
            try:
                kind, value = conn.recv()
            except (EOFError, OSError):
                kind, value = "stop", None
            if kind in CONTROLS:
                loop.control(kind, value)  # the same controls the parent applied on its side
                if kind == "stop":
                    advisor.end()
                    return
            elif kind == "answer":
                advisor.answer(value)
            elif kind == "review":
                advisor.review = set(value)
            elif kind == "breaks":
                advisor.breakpoints = tuple(value)
            elif kind == "step_in":
                advisor.step_in(value)
            elif kind == "agreed":
                advisor._agreed.add(value)
            elif kind == "forget":
                telemetry.forget(value[0], exact=value[1])
            elif kind == "size":
                size[0] = value

    threading.Thread(target=controls, daemon=True).start()
    try:
        loop.run()
    except SessionEnded:
        pass
    except Exception as exc:  # shown in the parent's UI as "training stopped: ..."
        with contextlib.suppress(OSError, ValueError):
            send("error", f"{type(exc).__name__}: {exc}")
