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
from dataclasses import dataclass
from typing import Any

from rdrkit.tui.breakpoints import Breakpoint

__all__ = ["HISTORY", "DemoAdvisor", "DemoCheck", "HumanAdvisor", "SessionEnded"]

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
        self.offered = 0  # steps on which the advice model gave advice (followed or not)
        self.reason = ""  # why the last step-in happened
        self.waiting = False
        # Set by the owner of the training thread: whether that thread was cancelled.
        self.cancelled: Callable[[], bool] = lambda: False
        # The advice model as it stands (set by the owner of the trainer): a ``@kind multiple``
        # one gives no Classification on the opportunity, so its conclusions are read here.
        self.model: Callable[[], Any] = lambda: None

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
        """The person agreed on a reviewed step: that rule is not reviewed again this episode
        (in an MCRDR tree, each rule that gave the case a conclusion)."""
        for _, path in self.given(opportunity):
            self._agreed.add((opportunity.episode, path))

    def _lines_given(self, opportunity: Any) -> set[int | None]:
        kb = self.model()
        return set() if kb is None else {kb.node_at(p).line for _, p in self.given(opportunity)}

    def given(self, opportunity: Any) -> list[tuple[str, str]]:
        """(conclusion, the rule's path) for each conclusion the model gives on the step."""
        c = getattr(opportunity, "classification", None)
        if c is not None:
            conclusion = getattr(c, "conclusion", None)
            return [] if conclusion is None else [(conclusion, c.classification_path)]
        kb = self.model()
        if kb is None or not kb.header.multiple:
            return []
        from rdrkit.multiple import classify_all

        return [(kb.node_at(p).conclusion, p) for p in classify_all(kb, opportunity.case).paths]

    def after_step(self, crashed: bool) -> None:
        """Told by the loop after each step (training thread). A crash is shown at once, on
        the step whose action crashed (the last one seen): waiting for the next step would
        show the first step of the next episode instead."""
        if not (crashed and any(b.enabled and b.kind == "crash" for b in self.breakpoints)):
            return
        if self.last is None:
            return
        self.reason = (
            "breakpoint: the car crashed after this step's action (PgUp rewinds to the steps before it)"
        )
        self._ask(self.last)  # the answer is for a step already taken: its rule is kept, its advice not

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
            elif b.hits(opportunity, lambda: self._lines_given(opportunity)):
                return f"breakpoint: {b.describe()}"
        if not self.review:
            return None
        for conclusion, path in self.given(opportunity):
            if conclusion in self.review and (opportunity.episode, path) not in self._agreed:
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
        c = getattr(opportunity, "classification", None)
        if c is not None:
            self.offered += getattr(c, "advice", None) is not None
        elif (kb := self.model()) is not None and kb.header.multiple:
            from rdrkit.multiple import classify_all

            self.offered += bool(classify_all(kb, opportunity.case).advice)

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


@dataclass(frozen=True)
class DemoCheck:
    """The simulated user's look at a rule it gave, on a case of a later episode that the
    rule classifies: the case beside the rule's cornerstone, then agreed with."""

    line: int | None


class DemoAdvisor(HumanAdvisor):
    """A simulated user answers, through the same step-in screen a person uses.

    The person may still step in (their key wins over the simulated user on that step).
    ``request(opportunity, proposal)`` receives the simulated user's rule-based ``Advice``;
    the UI plays it in the step-in screen and answers with it.

    A rule user adds its rules where the root classifies (``rules:mc_full``'s two rules both
    go below the root, which has no cornerstone), so its step-ins alone would never show
    the core RDR view. It also looks, once per rule it gave, at the first case of a later
    episode that the rule classifies: beside the rule's cornerstone, the view a teacher
    uses to check a rule and to write an exception to it. It agrees and training goes on.
    """

    def __init__(self, user: Any, request: Callable[..., None], review: Iterable[str] = ()) -> None:
        super().__init__(request, review)
        self.user = user
        self._checked: set[str] = set()  # paths of the rules already looked at

    def advise(self, opportunity: Any) -> Any:
        self._see(opportunity)
        if self.wants(opportunity):
            return self._maybe_ask(opportunity)
        advice = self.user.advise(opportunity)
        name = getattr(self.user, "name", "the simulated user")
        if advice is None or getattr(advice, "condition", None) is None:
            check = self._check_due(opportunity)
            if check is not None:
                self.reason = (
                    f"demo: {name} checks its rule at line {check.line} on a new case, "
                    "beside the case it was written for"
                )
                self._ask(opportunity, check)
            return advice
        self.reason = f"demo: {name} steps in"
        return self._ask(opportunity, advice)

    def _check_due(self, opportunity: Any) -> DemoCheck | None:
        """A look at the classifying rule, if it is this user's, unseen, from an earlier episode."""
        c = getattr(opportunity, "classification", None)
        if c is None:
            return None
        node = c.classification_node
        if node is None or node.cornerstone is None or c.classification_path in self._checked:
            return None
        prov = node.provenance
        ours = prov is not None and prov.by == getattr(self.user, "name", None)
        if not ours or prov.episode is None or prov.episode >= opportunity.episode:
            return None
        self._checked.add(c.classification_path)
        return DemoCheck(node.line)
