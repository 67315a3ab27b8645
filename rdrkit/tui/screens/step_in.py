"""Stepping in: the case against its cornerstone, the tree, and the exception-rule editor.

The screen dismisses with a ``Decision``: agree with the agent (no rule), stop reviewing,
or a rule that has been checked, and whose changes to stored cornerstones the person
accepted. With a history it can rewind over the last steps and teach on any of them.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.css.query import NoMatches
from textual.widgets import Input, Label, OptionList, Static
from textual.widgets.option_list import Option

from rdrkit.conditions import Condition
from rdrkit.engine import Classification, affected_cornerstones, classify
from rdrkit.kb import FeatureSpec, KnowledgeBase
from rdrkit.tui.advisor import DemoCheck
from rdrkit.tui.differences import feature_specs
from rdrkit.tui.highlight import rdr_text
from rdrkit.tui.messages import DifferencesTicked
from rdrkit.tui.rulecheck import (
    Check,
    check_condition,
    example_condition,
    stored_cornerstones,
    suggest_conditions,
)
from rdrkit.tui.screens.answer_keys import AnswerScreen
from rdrkit.tui.widgets.condition_editor import ConditionEditor
from rdrkit.tui.widgets.difference_list import DifferenceList
from rdrkit.tui.widgets.footer import Footer
from rdrkit.tui.widgets.rule_tree import RuleTree

__all__ = ["Decision", "StepIn", "StepInScreen"]

_HOW = {
    "advice": "following its advice model",
    "greedy": "greedy on its Q-values",
    "explore": "exploring at random",
}


@dataclass(frozen=True)
class Decision:
    """The person's answer: ``condition`` None means "agree, let the agent go on".

    ``opportunity`` is the step the rule was written for (an earlier one after a rewind);
    ``stop_reviewing`` asks the session to stop stepping in by itself; ``parent``, in a
    ``@kind multiple`` tree, is the rule the new one goes under (the root: ``""``).
    """

    condition: Condition | None = None
    conclusion: str | None = None
    accept_cornerstone_change: bool = False
    opportunity: Any = None
    stop_reviewing: bool = False
    parent: str = ""


class StepIn(AnswerScreen[Decision]):
    """What both step-ins (this one and MCRDR's) answer alike: agree, stop reviewing, and
    rewind over the steps kept (``history``, the one shown at ``index``)."""

    opportunity: Any
    history: tuple[Any, ...]
    index: int
    # each screen's own mount (declared, not defined: Textual calls every on_mount up the MRO)
    on_mount: Callable[[], None]

    def _look(self, opportunity: Any) -> None:
        """Take ``opportunity`` (a step of ``history``) as the case shown."""
        raise NotImplementedError

    def _recheck(self) -> Any:
        """Check the condition being written against the case and the cornerstones; show it."""
        raise NotImplementedError

    def _show_detail(self) -> None:
        """Explain the widget under the cursor."""
        raise NotImplementedError

    def action_commit(self) -> None:
        raise NotImplementedError

    # -- handlers both step-ins share ----------------------------------------------------
    @on(Input.Changed, "#condition")
    def _changed(self, event: Input.Changed) -> None:
        self.query_one(DifferenceList).follow(event.value)
        self._recheck()

    @on(Input.Submitted, "#condition")
    def _submitted(self) -> None:
        self.action_commit()

    @on(DifferencesTicked)
    def _ticked(self, message: DifferencesTicked) -> None:
        self.query_one(ConditionEditor).value = message.condition
        self._show_detail()
        self._recheck()

    def action_agree(self) -> None:
        self.dismiss(Decision(opportunity=self.opportunity))

    def action_stop_reviewing(self) -> None:
        self.dismiss(Decision(opportunity=self.opportunity, stop_reviewing=True))

    async def action_rewind(self, delta: int) -> None:
        index = min(max(self.index + delta, 0), len(self.history) - 1)
        if index == self.index:
            self.notify("no earlier step kept" if delta < 0 else "this is the current step", timeout=3)
            return
        self.index = index
        self._look(self.history[index])
        await self.recompose()
        self.on_mount()


class StepInScreen(StepIn):
    """The paper's advice gathering, for one case, with a person answering."""

    ANSWER_ORDER = ("conclusions", "condition", "differences", "suggestions")

    def __init__(
        self,
        opportunity: Any,
        kb: KnowledgeBase,
        conclusions: tuple[str, ...],
        feature_names: tuple[str, ...] = (),
        *,
        features: tuple[FeatureSpec, ...] = (),
        history: Sequence[Any] = (),
        reason: str = "",
        demo: Any = None,
        demo_speed: float = 1.0,
        figures: dict[str, Any] | None = None,
    ) -> None:
        super().__init__()
        self.figures = figures or {}  # per-rule telemetry, shown in the tree
        self.demo = demo  # the simulated user's Advice, played here at a watchable pace
        self._pace = 1.0 / max(demo_speed, 0.01)
        self.kb = kb
        # the file's @feature specs, the environment's (``features``) for those it lacks
        self.features = feature_specs(kb.header.features, features)
        self.conclusions = conclusions
        self.feature_names = feature_names
        self.reason = reason
        steps = [o for o in history if o is not opportunity]
        self.history: tuple[Any, ...] = (*steps, opportunity)
        self.current = opportunity
        self.index = len(self.history) - 1
        self._check: Check | None = None
        self._look(opportunity)

    def _look(self, opportunity: Any) -> None:
        """Take ``opportunity`` as the step being taught on."""
        self.opportunity = opportunity
        self.case = opportunity.case
        self.result: Classification = classify(self.kb, self.case)
        self.cornerstone = self.result.cornerstone
        self.suggestions = suggest_conditions(self.kb, self.case, self.cornerstone, self.features)

    def compose(self) -> ComposeResult:
        yield Static(self._summary(), id="step-summary")
        with Horizontal(id="step-body"):
            with Vertical(id="step-left"):
                yield Label(self._cornerstone_title(), id="diff-title", classes="title")
                yield DifferenceList(self.case, self.cornerstone, self.features, id="differences")
                yield Static("", id="diff-detail")
                yield Label("rule tree (✓ held, ✗ did not)", classes="title")
                # Not focusable: tab moves between the things one answers with.
                with VerticalScroll(id="tree-scroll", can_focus=False):
                    yield RuleTree(id="rule-tree")
            with Vertical(id="step-right"):
                yield Label("1. the agent should (THEN):  ↑↓ enter", id="then-label", classes="title")
                yield OptionList(*(Option(c, id=c) for c in self.conclusions), id="conclusions")
                # Short enough for the column at 120 columns (the difference list says "space ticks").
                yield Label("2. when (IF): tick differences or type; enter commits", classes="title")
                yield ConditionEditor(id="editor", example=example_condition(self.case, self.feature_names))
                yield Label(self._suggestion_title(), classes="title")
                options = [
                    Option(self._suggestion_label(s), id=str(i)) for i, s in enumerate(self.suggestions)
                ]
                yield OptionList(*options, id="suggestions")
        yield Footer()

    def on_resize(self) -> None:
        with contextlib.suppress(NoMatches):
            self.query_one(RuleTree).refit()  # figures under a rule where they no longer fit

    def on_mount(self) -> None:
        self.query_one(RuleTree).show(self.kb, self.result, self.figures)
        picker = self.query_one("#conclusions", OptionList)
        picker.highlighted = self._start_conclusion()
        self._show_then()
        picker.focus()
        self._show_detail()
        self._recheck()
        if self.demo is not None and not getattr(self, "_demo_started", False):
            self._demo_started = True
            if isinstance(self.demo, DemoCheck):
                # A look at the case beside the rule's cornerstone: the difference list has
                # the cursor, long enough to read it, then the user agrees.
                self.query_one(DifferenceList).focus()
                self.set_timer(3.0 * self._pace, self.action_agree)
            else:
                self.set_timer(0.8 * self._pace, self._demo_pick)

    # -- the demonstration: the simulated user's turn, played through the same screen -----
    def _demo_pick(self) -> None:
        picker = self.query_one("#conclusions", OptionList)
        conclusion = self.demo.conclusion or self.conclusions[self.demo.action]
        if conclusion in self.conclusions:
            picker.highlighted = self.conclusions.index(conclusion)
            self._show_then()
        self.query_one("#condition", Input).focus()
        from rdrkit.syntax import format_condition

        self._demo_text = format_condition(self.demo.condition)
        self._demo_typed = 0
        self._demo_typing = self.set_interval(
            max(1.2 * self._pace / max(len(self._demo_text), 1), 0.01), self._demo_type
        )

    def _demo_type(self) -> None:
        self._demo_typed += 1
        self.query_one(ConditionEditor).value = self._demo_text[: self._demo_typed]
        if self._demo_typed >= len(self._demo_text):
            self._demo_typing.stop()
            self.set_timer(0.8 * self._pace, self._demo_commit)

    def _demo_commit(self) -> None:
        check = self._recheck()
        conclusion = self._conclusion()
        if check.condition is None or conclusion is None or not check.holds_on_case:
            self.dismiss(Decision(opportunity=self.opportunity))  # the user's rule cannot be added here
            return
        self._review(check.condition, conclusion)

    def _start_conclusion(self) -> int:
        """The first conclusion that would change something: not what the case gets now.

        Stepping in usually means disagreeing, so where the model gives no advice it also
        skips what the agent intends.
        """
        now = self.result.conclusion
        avoid = {now}
        if now == self.kb.no_advice:
            avoid.add(getattr(self.opportunity, "intended_conclusion", None))
        for wanted in (avoid, {now}):
            for i, c in enumerate(self.conclusions):
                if c not in wanted:
                    return i
        return 0

    @property
    def has_draft(self) -> bool:
        """Whether a condition has been written that would be lost on leaving."""
        return bool(self.query_one(ConditionEditor).value.strip())

    # -- actions ----------------------------------------------------------------------

    def action_suggest(self) -> None:
        suggestions = self.query_one("#suggestions", OptionList)
        index = suggestions.highlighted if suggestions.highlighted is not None else 0
        if index < len(self.suggestions):
            self._use_suggestion(index)

    def action_commit(self) -> None:
        check = self._recheck()
        conclusion = self._conclusion()
        self._show_then()  # what is committed is what the title says
        if conclusion is None:
            self._say("pick a conclusion first (the THEN list)")
            return
        if not check.ok and check.holds_on_cornerstone is not True:
            self._say("the rule cannot be added: " + (check.error or "it does not hold on this case"))
            self.query_one("#condition", Input).focus()
            return
        assert check.condition is not None
        if conclusion == self.result.conclusion:
            self._confirm_no_change(check.condition, conclusion)
            return
        self._review(check.condition, conclusion)

    def _confirm_no_change(self, condition: Condition, conclusion: str) -> None:
        from rdrkit.tui.screens.choice import ChoiceScreen

        def answered(key: str | None) -> None:
            if key == "c":
                self._review(condition, conclusion)
            else:
                self.query_one("#conclusions", OptionList).focus()

        self.app.push_screen(
            ChoiceScreen(
                "This rule changes nothing",
                f"The case already gets {conclusion} from the tree: a rule concluding {conclusion} "
                "here is redundant (lint reports it). Pick another conclusion?",
                (("b", "Back to the rule"), ("c", "Commit anyway")),
            ),
            answered,
        )

    def _review(self, condition: Condition, conclusion: str) -> None:
        changed = affected_cornerstones(self.kb, self.case, condition, conclusion)
        if not changed:
            self.dismiss(Decision(condition, conclusion, False, self.opportunity))
            return
        from rdrkit.tui.screens.review_changes import ReviewChangesScreen

        def reviewed(accepted: bool | None) -> None:
            if accepted:
                self.dismiss(Decision(condition, conclusion, True, self.opportunity))
            else:
                self._say("refine the condition so that it excludes the cornerstones listed")
                self.query_one("#condition", Input).focus()

        auto = 1.5 * self._pace if self.demo is not None else None
        self.app.push_screen(ReviewChangesScreen(changed, self.kb, conclusion, accept_after=auto), reviewed)

    # -- handlers ---------------------------------------------------------------------
    @on(OptionList.OptionHighlighted, "#conclusions")
    def _highlighted(self) -> None:
        self._show_then()

    def _show_then(self) -> None:
        """The THEN title names what a commit would conclude: the picker's highlight as it is
        now, not the option an event carried (an event handled after a later move, or a move
        that sends none, left the title naming another conclusion than the one committed)."""
        conclusion = self._conclusion()
        words = "  ↑↓ enter" if conclusion is None else f" {conclusion}"
        self.query_one("#then-label", Label).update(f"1. the agent should (THEN):{words}")

    @on(OptionList.OptionSelected, "#conclusions")
    def _picked(self) -> None:
        editor = self.query_one(ConditionEditor)
        if editor.value.strip():
            self.query_one("#condition", Input).focus()
        else:
            self.query_one(DifferenceList).focus()  # the RDR way: pick from the differences
            self._show_detail()

    @on(OptionList.OptionSelected, "#suggestions")
    def _suggestion_picked(self, event: OptionList.OptionSelected) -> None:
        self._use_suggestion(int(event.option.id or 0))

    def on_descendant_focus(self, _event: object) -> None:
        self._show_detail()

    # -- helpers ----------------------------------------------------------------------
    def _show_detail(self) -> None:
        diffs = self.query_one(DifferenceList)
        detail = diffs.detail() if diffs.rows else Text("")
        if diffs.has_focus:
            detail.append("   space ticks, ← → threshold; typing goes to the IF field", "dim")
        self.query_one("#diff-detail", Static).update(detail)

    def _use_suggestion(self, index: int) -> None:
        self.query_one(ConditionEditor).value = self.suggestions[index].text
        self.query_one("#condition", Input).focus()
        self._recheck()

    def _conclusion(self) -> str | None:
        picker = self.query_one("#conclusions", OptionList)
        if picker.highlighted is None:
            return None
        return self.conclusions[picker.highlighted]

    def _recheck(self) -> Check:
        editor = self.query_one(ConditionEditor)
        check = check_condition(editor.value, self.case, self.cornerstone, self.feature_names)
        editor.show_check(check, self.cornerstone is not None)
        self._check = check
        return check

    def _say(self, message: str) -> None:
        self.query_one("#check", Static).update(Text(f"✗ {message}", "bold red"))

    def _summary(self) -> Text:
        o = self.opportunity
        text = Text()
        text.append(f"episode {o.episode + 1}, step {o.step}  ", "bold")
        back = len(self.history) - 1 - self.index
        if back:
            text.append(f"({back} step{'s' if back > 1 else ''} back, PgDn returns)  ", "bold magenta")
        text.append("the agent would ")
        text.append(str(o.intended_conclusion), "bold cyan")
        text.append(f" ({_HOW.get(o.chosen_by, o.chosen_by)})")
        node = self.result.classification_node
        if node is not None:
            text.append("  model: ")
            text.append(str(self.result.conclusion), "bold")
            if node.line:
                text.append(f" (line {node.line})", "dim")
        if self.reason:
            text.append(f"\n{self.reason}", "yellow")
        return text

    def _cornerstone_title(self) -> str:
        node = self.result.classification_node
        where = f"line {node.line}" if node is not None and node.line else "the rule that fired"
        if self.cornerstone is None:
            stored = len(stored_cornerstones(self.kb))
            kept = f"; {stored} stored elsewhere" if stored else ""
            return f"this case ({where} has no cornerstone{kept})"
        if dict(self.cornerstone) == dict(self.case):
            return "this case equals the cornerstone: no rule can tell them apart"
        return f"this case vs the cornerstone of {where}"

    def _suggestion_title(self) -> str:
        return "suggestions (ctrl+g), by cornerstones excluded"

    @staticmethod
    def _suggestion_label(s: Any) -> Text:
        text = rdr_text(s.text)
        if s.excludes:
            text.append(f"   excludes {s.excludes}", "dim")
        return text
