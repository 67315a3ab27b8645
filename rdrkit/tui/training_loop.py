"""The training loop behind the teaching session: steps a trainer under pause, step and speed.

It runs in a worker thread and knows nothing of Textual: it reports through a ``post``
callable (the app's ``post_message``, which is thread-safe) and never touches a widget. It
posts a ``Snapshot`` at a bounded rate (``max_fps``), however many environment steps it
runs between two of them, so the UI stays responsive at full speed.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from rdrkit.kb import Case, KnowledgeBase
from rdrkit.tui.loop_controls import SPEEDS, LoopControls

__all__ = ["SPEEDS", "Snapshot", "TrainingLoop", "snapshot_of"]
_HISTORY = 400  # episodes of the learning curve carried in each snapshot
_MAX_BATCH = 0.04  # seconds of stepping at full speed before the loop rests (a key waits at most this)


@dataclass(frozen=True)
class Snapshot:
    """What the UI shows of training at one moment: counters, curve, the current case."""

    episode: int
    episode_step: int
    total_steps: int
    interactions: int
    episode_steps: tuple[int, ...]
    episode_rewards: tuple[float, ...]
    case: Case | None
    last_action: str | None
    chosen_by: str | None
    running: bool
    speed: float | None
    frame: Any = None  # a picture of the environment (text, or an rgb array), for envs that draw one
    model: str | None = None  # what the advice model concluded on the case, and the rule's line
    episodes: int = 0  # finished episodes in all (the curve carries the last _HISTORY)
    reuse: float | None = None  # the probability of reusing the advice model this episode
    baseline_steps: tuple[int, ...] = ()  # the no-rules baseline's (baseline.py), added by the app
    baseline_rewards: tuple[float, ...] = ()
    offered: int = 0  # steps on which the advice model gave advice
    followed: int = 0  # steps on which the agent took it


def snapshot_of(
    trainer: Any,
    *,
    running: bool,
    speed: float | None,
    total_steps: int,
    case: Case | None,
    last_action: str | None,
    chosen_by: str | None,
    frame: Any = None,
    model: str | None = None,
    offered: int = 0,
    followed: int = 0,
) -> Snapshot:
    """A ``Snapshot`` of ``trainer`` (anything with the ``Trainer`` counters)."""
    reuse = getattr(trainer, "ppr_probability", None)
    return Snapshot(
        episode=int(getattr(trainer, "episode", 0)),
        episode_step=int(getattr(trainer, "episode_step", 0)),
        total_steps=total_steps,
        interactions=int(getattr(trainer, "interactions", 0)),
        episode_steps=_last(getattr(trainer, "episode_steps", ()), int),
        episode_rewards=_last(getattr(trainer, "episode_rewards", ()), float),
        case=case,
        last_action=last_action,
        chosen_by=chosen_by,
        running=running,
        speed=speed,
        frame=frame,
        model=model,
        episodes=len(getattr(trainer, "episode_steps", ())),
        reuse=float(reuse()) if callable(reuse) else None,
        offered=offered,
        followed=followed,
    )


def _last(values: Any, kind: Callable[[Any], Any]) -> tuple[Any, ...]:
    """The last ``_HISTORY`` values (the list grows all run long: sliced, not copied whole)."""
    values = values if isinstance(values, (list, tuple)) else list(values)
    return tuple(kind(v) for v in values[-_HISTORY:])


class TrainingLoop(LoopControls):
    """Runs ``trainer.step()`` in its thread, under the controls (``LoopControls``) set from
    any other thread.

    ``post(snapshot)`` is called at most ``max_fps`` times a second while running, once after
    each single step, and once when the state changes. ``describe()`` supplies the case, the
    last action, how it was chosen and the advice model's verdict (the advisor saw them);
    ``frame()`` an optional picture.
    ``set_kb`` hands the trainer a new advice model between two steps, never during one.
    ``before_step(n)`` runs before step ``n`` (counted from 0), ``after_step(record)`` after
    each step with the trainer's ``StepRecord``, both in the training thread. ``offered()``
    counts the steps on which the advice model gave advice (the advisor sees each).
    At full speed the loop rests ``rest`` times as long as each batch took, and
    ``rest_interactive`` times as long for a second after ``hold()`` (the app calls it on
    every key and click), leaving the UI thread the GIL (docs/teaching.md has the figures).
    """

    def __init__(
        self,
        trainer: Any,
        post: Callable[[Snapshot], object],  # its result is ignored (post_message returns a bool)
        *,
        running: bool = True,
        speed: float | None = 100,
        max_fps: float = 20,
        describe: Callable[[], tuple[Case | None, str | None, str | None, str | None]] | None = None,
        frame: Callable[[], Any] | None = None,
        before_step: Callable[[int], None] | None = None,
        after_step: Callable[[Any], None] | None = None,
        offered: Callable[[], int] = lambda: 0,
        rest: float = 0.1,
        rest_interactive: float = 2.0,
        batch: float = _MAX_BATCH,
    ) -> None:
        super().__init__(running=running, speed=speed)
        self.trainer = trainer
        self._post = post
        self._min_interval = 1.0 / max_fps
        self._batch = batch
        self._rest = rest
        self._rest_interactive = rest_interactive
        self._hold_until = 0.0
        self._describe = describe or (lambda: (None, None, None, None))
        self._frame = frame or (lambda: None)
        self._before_step = before_step
        self._after_step = after_step
        self._offered = offered
        self.followed = 0  # steps whose action the advice model chose
        self._wake = threading.Condition()
        self._single_steps = 0
        self._pending_kb: KnowledgeBase | None = None
        self.total_steps = 0
        self.error: BaseException | None = None

    def _apply(self, kind: str, value: Any) -> None:
        if kind == "hold":
            # No wake-up: the point is to rest longer, not to start the next batch at once.
            self._hold_until = time.monotonic() + float(value)
            return
        with self._wake:
            if kind == "step":
                self._single_steps += 1
            elif kind == "kb":
                self._pending_kb = value
            self._wake.notify_all()

    # -- the loop (worker thread) ------------------------------------------------------
    def run(self, cancelled: Callable[[], bool] = lambda: False) -> None:
        """Step until stopped or ``cancelled()``; posts snapshots as it goes."""
        last_post = 0.0
        self._emit()
        while not (self._stop or cancelled()):
            with self._wake:
                if not self._running and self._single_steps == 0:
                    if self._pending_kb is not None:
                        self.trainer.kb, self._pending_kb = self._pending_kb, None
                    self._wake.wait(0.1)
                    continue
                single = not self._running
                if single:
                    self._single_steps -= 1
                speed = self._speed
            started = time.monotonic()
            steps = 1 if single or (speed is not None and speed <= 1 / self._min_interval) else 0
            if steps:
                self._one_step()
            else:
                # Full speed (or faster than the refresh rate): a batch per refresh.
                budget = min(self._min_interval, self._batch) if speed is None else None
                target = None if speed is None else max(1, int(speed * self._min_interval))
                while not (self._stop or cancelled()):
                    self._one_step()
                    steps += 1
                    if target is not None and steps >= target:
                        break
                    if budget is not None and time.monotonic() - started >= budget:
                        break
                    if not self._running:
                        break
            now = time.monotonic()
            if single or now - last_post >= self._min_interval:
                self._emit()
                last_post = now
            if not single:
                wait = self.rest_after(time.monotonic() - started, steps, speed)
                if wait > 0:
                    with self._wake:
                        self._wake.wait(wait)
        self._emit()

    def rest_after(self, spent: float, steps: int, speed: float | None) -> float:
        """How long to rest after ``steps`` steps that took ``spent`` seconds.

        At a set speed: what is left of the steps' time (never a catching up). At full speed,
        a share of the batch, so the UI thread gets the GIL for whole frames (a thread that
        never blocks starves it): of the batch's budget at most, because ``spent`` also counts
        a step-in, however long the person took, and resting in proportion to that would
        freeze training after it.
        """
        if speed is not None:
            return steps / speed - spent
        rest = self._rest_interactive if time.monotonic() < self._hold_until else self._rest
        return min(spent, min(self._min_interval, self._batch)) * rest

    def _one_step(self) -> None:
        if self._before_step is not None:
            self._before_step(self.total_steps)  # may change the model: applied just below
        if self._pending_kb is not None:  # read without the lock: the lock only to take it
            self._apply_kb()
        record = self.trainer.step()
        self.total_steps += 1
        self.followed += getattr(record, "chosen_by", None) == "advice"
        if self._after_step is not None:
            self._after_step(record)
        if self._pending_kb is not None:
            self._apply_kb()

    def _apply_kb(self) -> None:
        with self._wake:
            if self._pending_kb is not None:
                self.trainer.kb = self._pending_kb
                self._pending_kb = None

    def _emit(self) -> None:
        case, action, chosen_by, model = self._describe()
        self._post(
            snapshot_of(
                self.trainer,
                running=self._running and not self._stop,
                speed=self._speed,
                total_steps=self.total_steps,
                case=case,
                last_action=action,
                chosen_by=chosen_by,
                frame=self._frame(),
                model=model,
                offered=self._offered(),
                followed=self.followed,
            )
        )
