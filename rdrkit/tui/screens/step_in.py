"""Stepping in: the case against its cornerstone, the tree, and the exception-rule editor.

The screen dismisses with a ``Decision``: agree with the agent (no rule), or a rule that
has been checked, and whose changes to stored cornerstones the person accepted.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.screen import Screen
from textual.widgets import Footer, Input, Label, OptionList, Static
from textual.widgets.option_list import Option

from rdrkit.conditions import Condition
from rdrkit.engine import Classification, affected_cornerstones, classify
from rdrkit.kb import KnowledgeBase
from rdrkit.tui.rulecheck import Check, check_condition, suggest_conditions
from rdrkit.tui.widgets.case_table import CaseTable
from rdrkit.tui.widgets.condition_editor import ConditionEditor
from rdrkit.tui.widgets.rule_tree import RuleTree

__all__ = ["Decision", "StepInScreen"]

_HOW = {
    "advice": "following its advice model",
    "greedy": "greedy on its Q-values",
    "explore": "exploring at random",
}


@dataclass(frozen=True)
class Decision:
    """The person's answer: ``condition`` None means "agree, let the agent go on"."""

    condition: Condition | None = None
    conclusion: str | None = None
    accept_cornerstone_change: bool = False


class StepInScreen(Screen[Decision]):
    """The paper's advice gathering, for one case, with a person answering."""

    BINDINGS = [
        Binding("escape", "agree", "Agree", priority=True),
        Binding("ctrl+s", "commit", "Commit rule", priority=True),
        Binding("ctrl+g", "suggest", "Use suggestion", priority=True),
    ]

    def __init__(
        self,
        opportunity: Any,
        kb: KnowledgeBase,
        conclusions: tuple[str, ...],
        feature_names: tuple[str, ...] = (),
    ) -> None:
        super().__init__()
        self.opportunity = opportunity
        self.kb = kb
        self.conclusions = conclusions
        self.feature_names = feature_names
        self.case = opportunity.case
        self.result: Classification = classify(kb, self.case)
        self.cornerstone = self.result.cornerstone
        self.suggestions = suggest_conditions(kb, self.case, self.cornerstone, kb.header.features)
        self._check: Check | None = None

    def compose(self) -> ComposeResult:
        yield Static(self._summary(), id="step-summary")
        with Horizontal(id="step-body"):
            with Vertical(id="step-left"):
                yield Label(self._cornerstone_title(), classes="title")
                yield CaseTable(self.case, self.cornerstone, id="case-table")
                yield Label("rule tree (✓ held, ✗ did not)", classes="title")
                # Not focusable: tab moves between the three things one answers with.
                with VerticalScroll(id="tree-scroll", can_focus=False):
                    yield RuleTree(id="rule-tree")
            with Vertical(id="step-right"):
                yield Label("1. the agent should (THEN):  ↑↓ enter", id="then-label", classes="title")
                yield OptionList(*(Option(c, id=c) for c in self.conclusions), id="conclusions")
                yield Label("2. when (IF):  enter commits the rule", classes="title")
                yield ConditionEditor(id="editor")
                yield Label(self._suggestion_title(), classes="title")
                options = [
                    Option(self._suggestion_label(s), id=str(i)) for i, s in enumerate(self.suggestions)
                ]
                yield OptionList(*options, id="suggestions")
        yield Footer()

    def on_mount(self) -> None:
        self.query_one(RuleTree).show(self.kb, self.result)
        picker = self.query_one("#conclusions", OptionList)
        intended = getattr(self.opportunity, "intended_conclusion", None)
        # Start on a conclusion other than the agent's: stepping in usually means disagreeing.
        start = next((i for i, c in enumerate(self.conclusions) if c != intended), 0)
        picker.highlighted = start
        picker.focus()
        self._recheck()

    @property
    def has_draft(self) -> bool:
        """Whether a condition has been typed that would be lost on leaving."""
        return bool(self.query_one(ConditionEditor).value.strip())

    # -- actions ----------------------------------------------------------------------
    def action_agree(self) -> None:
        self.dismiss(Decision())

    def action_suggest(self) -> None:
        suggestions = self.query_one("#suggestions", OptionList)
        index = suggestions.highlighted if suggestions.highlighted is not None else 0
        if index < len(self.suggestions):
            self._use_suggestion(index)

    def action_commit(self) -> None:
        check = self._recheck()
        conclusion = self._conclusion()
        if conclusion is None:
            self._say("pick a conclusion first (the THEN list)")
            return
        if not check.ok and check.holds_on_cornerstone is not True:
            self._say("the rule cannot be added: " + (check.error or "it does not hold on this case"))
            self.query_one("#condition", Input).focus()
            return
        assert check.condition is not None
        changed = affected_cornerstones(self.kb, self.case, check.condition, conclusion)
        if not changed:
            self.dismiss(Decision(check.condition, conclusion, False))
            return
        from rdrkit.tui.screens.review_changes import ReviewChangesScreen

        def reviewed(accepted: bool | None) -> None:
            if accepted:
                self.dismiss(Decision(check.condition, conclusion, True))
            else:
                self._say("refine the condition so that it excludes the cornerstones listed")
                self.query_one("#condition", Input).focus()

        self.app.push_screen(ReviewChangesScreen(changed, self.kb, conclusion), reviewed)

    # -- handlers ---------------------------------------------------------------------
    @on(Input.Changed, "#condition")
    def _changed(self) -> None:
        self._recheck()

    @on(Input.Submitted, "#condition")
    def _submitted(self) -> None:
        self.action_commit()

    @on(OptionList.OptionHighlighted, "#conclusions")
    def _highlighted(self, event: OptionList.OptionHighlighted) -> None:
        self.query_one("#then-label", Label).update(f"1. the agent should (THEN): {event.option.id}")

    @on(OptionList.OptionSelected, "#conclusions")
    def _picked(self) -> None:
        editor = self.query_one(ConditionEditor)
        field = self.query_one("#condition", Input)
        field.focus()
        if not editor.value.strip() and self.suggestions:
            # Offer the best suggestion, selected, so that typing replaces it rather than
            # appending to it (a person who types their own rule should not have to clear it).
            editor.value = self.suggestions[0].text
            field.select_all()

    @on(OptionList.OptionSelected, "#suggestions")
    def _suggestion_picked(self, event: OptionList.OptionSelected) -> None:
        self._use_suggestion(int(event.option.id or 0))

    # -- helpers ----------------------------------------------------------------------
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
        text.append(f"episode {o.episode + 1}, step {o.step}   ", "bold")
        text.append("the agent would ")
        text.append(str(o.intended_conclusion), "bold cyan")
        text.append(f" ({_HOW.get(o.chosen_by, o.chosen_by)})")
        node = self.result.classification_node
        if node is not None:
            text.append("   advice model: ")
            text.append(str(self.result.conclusion), "bold")
            if node.line:
                text.append(f" (rule at line {node.line})", "dim")
        return text

    def _cornerstone_title(self) -> str:
        if self.cornerstone is None:
            return "this case (no cornerstone to compare with yet)"
        if dict(self.cornerstone) == dict(self.case):
            return "this case equals the cornerstone: no rule can tell them apart"
        return "this case vs the cornerstone (≠ differs)"

    def _suggestion_title(self) -> str:
        n = sum(1 for _, node in self.kb.nodes() if node.cornerstone is not None)
        return f"suggestions (ctrl+g), by cornerstones excluded of {n}"

    @staticmethod
    def _suggestion_label(s: Any) -> Text:
        text = Text(s.text, "green")
        if s.excludes:
            text.append(f"   excludes {s.excludes}", "dim")
        return text
