"""The person as an ``Advisor``: the trainer asks on every step, the person answers when asked.

``advise`` runs in the training thread. It returns at once (no advice) unless the person
asked to step in, the model gives a conclusion the person marked to review, or a
breakpoint hits. Then it hands the ``Opportunity`` to the UI through ``request`` and blocks
until ``answer`` is called from the UI thread (or the session ends).

A reviewed rule that the person agreed with is not asked about again in the same
episode: reviewing a conclusion the model gives on most steps would otherwise step in on
every step. The last ``HISTORY`` opportunities are kept for rewinding in step-in.
"""

from __future__ import annotations

import queue
import threading
from collections import deque
from collections.abc import Callable, Iterable
from typing import Any

from rdrkit.tui.breakpoints import Breakpoint

__all__ = ["HISTORY", "DemoAdvisor", "HumanAdvisor", "SessionEnded"]

HISTORY = 200  # steps kept for rewinding (the last N steps, across an episode's end)
_ENDED = object()


class SessionEnded(Exception):
    """Raised in the training thread when the session closes while it waits for an answer."""


class HumanAdvisor:
    """An ``Advisor`` (kind ``"rules"``) whose answers come from the teaching session's UI."""

    kind = "rules"

    def __init__(self, request: Callable[..., None], review: Iterable[str] = ()) -> None:
        self._request = request
        self._answers: queue.Queue[Any] = queue.Queue()
        self._step_in = threading.Event()
        self._step_in_reason = ""
        self.review: set[str] = set(review)
        self.breakpoints: tuple[Breakpoint, ...] = ()  # replaced whole from the UI thread
        self.history: deque[Any] = deque(maxlen=HISTORY)
        self._agreed: set[tuple[int, str]] = set()  # (episode, rule path) reviewed and agreed
        self._steps_hit: set[tuple[int, int]] = set()
        self.last: Any = None  # the last Opportunity seen (what the UI draws)
        self.reason = ""  # why the last step-in happened
        self.waiting = False
        # Set by the owner of the training thread: whether that thread was cancelled.
        self.cancelled: Callable[[], bool] = lambda: False

    # -- controls (any thread) ------------------------------------------------------------
    def step_in(self, reason: str = "you pressed i") -> None:
        """Ask to be shown the next step."""
        self._step_in_reason = reason
        self._step_in.set()

    @property
    def step_in_pending(self) -> bool:
        return self._step_in.is_set()

    def stop_reviewing(self) -> None:
        """No more automatic step-ins: review marks cleared, breakpoints disabled (kept listed)."""
        self.review = set()
        self.breakpoints = tuple(
            Breakpoint(b.kind, b.text, b.condition, b.number, False) for b in self.breakpoints
        )

    def agreed(self, opportunity: Any) -> None:
        """The person agreed on a reviewed step: that rule is not reviewed again this episode."""
        c = getattr(opportunity, "classification", None)
        if c is not None:
            self._agreed.add((opportunity.episode, c.classification_path))

    def after_step(self, crashed: bool) -> None:
        """Told by the loop after each step (training thread)."""
        if crashed and any(b.enabled and b.kind == "crash" for b in self.breakpoints):
            self.step_in("breakpoint: the car crashed (PgUp rewinds to the steps before it)")

    # -- asking -------------------------------------------------------------------------
    def why(self, opportunity: Any) -> str | None:
        """Why the person is to be asked about ``opportunity`` (None: they are not)."""
        if self._step_in.is_set():
            return self._step_in_reason
        for b in self.breakpoints:
            if b.kind == "steps" and b.hits(opportunity):
                key = (opportunity.episode, b.number)
                if key not in self._steps_hit:
                    self._steps_hit.add(key)
                    return f"breakpoint: {b.describe()}"
            elif b.hits(opportunity):
                return f"breakpoint: {b.describe()}"
        c = getattr(opportunity, "classification", None)
        conclusion = getattr(c, "conclusion", None) if c is not None else None
        if (
            c is not None
            and conclusion is not None
            and conclusion in self.review
            and (opportunity.episode, c.classification_path) not in self._agreed
        ):
            return f"review: the model concludes {conclusion}"
        return None

    def wants(self, opportunity: Any) -> bool:
        return self.why(opportunity) is not None

    def advise(self, opportunity: Any) -> Any:
        self._see(opportunity)
        return self._maybe_ask(opportunity)

    def _maybe_ask(self, opportunity: Any) -> Any:
        reason = self.why(opportunity)
        if reason is None:
            return None
        self._step_in.clear()
        self.reason = reason
        return self._ask(opportunity)

    def _see(self, opportunity: Any) -> None:
        self.last = opportunity
        self.history.append(opportunity)

    def _ask(self, opportunity: Any, *extra: Any) -> Any:
        """Hand ``opportunity`` to the UI and wait for its answer, or for the session to end."""
        self.waiting = True
        try:
            self._request(opportunity, *extra)
            while True:
                try:
                    answer = self._answers.get(timeout=0.1)
                    break
                except queue.Empty:
                    if self.cancelled():
                        answer = _ENDED
                        break
        finally:
            self.waiting = False
        if answer is _ENDED:
            raise SessionEnded("the teaching session closed while waiting for advice")
        return answer

    def answer(self, advice: Any) -> None:
        """Give the answer (an ``Advice``, or None to agree with the agent) (UI thread)."""
        self._answers.put(advice)

    def end(self) -> None:
        """Release a training thread that waits for an answer."""
        self._answers.put(_ENDED)


class DemoAdvisor(HumanAdvisor):
    """A simulated user answers, through the same step-in screen a person uses.

    The person may still step in (their key wins over the simulated user on that step).
    ``request(opportunity, proposal)`` receives the simulated user's rule-based ``Advice``;
    the UI plays it in the step-in screen and answers with it.
    """

    def __init__(self, user: Any, request: Callable[..., None], review: Iterable[str] = ()) -> None:
        super().__init__(request, review)
        self.user = user

    def advise(self, opportunity: Any) -> Any:
        self._see(opportunity)
        if self.wants(opportunity):
            return self._maybe_ask(opportunity)
        advice = self.user.advise(opportunity)
        if advice is None or getattr(advice, "condition", None) is None:
            return advice
        self.reason = f"demo: {getattr(self.user, 'name', 'the simulated user')} steps in"
        return self._ask(opportunity, advice)
