"""The person as an ``Advisor``: the trainer asks on every step, the person answers when asked.

``advise`` runs in the training thread. It returns at once (no advice) unless the person
asked to step in, or the agent's advice model gives a conclusion the person marked to
review. Then it hands the ``Opportunity`` to the UI through ``request`` and blocks until
``answer`` is called from the UI thread (or the session ends).
"""

from __future__ import annotations

import queue
import threading
from collections.abc import Callable, Iterable
from typing import Any

__all__ = ["DemoAdvisor", "HumanAdvisor", "SessionEnded"]

_ENDED = object()


class SessionEnded(Exception):
    """Raised in the training thread when the session closes while it waits for an answer."""


class HumanAdvisor:
    """An ``Advisor`` (kind ``"rules"``) whose answers come from the teaching session's UI."""

    kind = "rules"

    def __init__(self, request: Callable[[Any], None], review: Iterable[str] = ()) -> None:
        self._request = request
        self._answers: queue.Queue[Any] = queue.Queue()
        self._step_in = threading.Event()
        self.review: set[str] = set(review)
        self.last: Any = None  # the last Opportunity seen (what the UI draws)
        self.waiting = False
        # Set by the owner of the training thread: whether that thread was cancelled.
        self.cancelled: Callable[[], bool] = lambda: False

    def step_in(self) -> None:
        """Ask to be shown the next step (any thread)."""
        self._step_in.set()

    @property
    def step_in_pending(self) -> bool:
        return self._step_in.is_set()

    def wants(self, opportunity: Any) -> bool:
        """Whether the person is to be asked about ``opportunity``."""
        if self._step_in.is_set():
            return True
        c = getattr(opportunity, "classification", None)
        conclusion = getattr(c, "conclusion", None) if c is not None else None
        return conclusion is not None and conclusion in self.review

    def advise(self, opportunity: Any) -> Any:
        self.last = opportunity
        if not self.wants(opportunity):
            return None
        self._step_in.clear()
        return self._ask(opportunity)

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
    """A simulated user answers; its rules go through the UI so they are shown and saved.

    The person may still step in (their key wins over the simulated user on that step).
    ``request(opportunity, proposal)`` receives the simulated user's rule-based ``Advice``.
    """

    def __init__(self, user: Any, request: Callable[..., None], review: Iterable[str] = ()) -> None:
        super().__init__(request, review)
        self.user = user

    def advise(self, opportunity: Any) -> Any:
        if self.wants(opportunity):
            return super().advise(opportunity)
        self.last = opportunity
        advice = self.user.advise(opportunity)
        if advice is None or getattr(advice, "condition", None) is None:
            return advice
        return self._ask(opportunity, advice)
