"""Stepping in on a ``@kind multiple`` tree: the case's conclusions, and MCRDR's corrections.

The case gets a *set* of conclusions, each from a rule (docs/language.md, "Multiple
classification"). The teacher picks what to correct, by MCRDR practice: stop a wrong
conclusion (a STOP exception under the rule that gave it), replace it (an exception there
with the right conclusion), or add a missing one (a rule at the root, or under a rule that
held whose context it refines). The difference list compares the case with the cornerstone
of the rule the new one goes under; before the commit, every stored cornerstone whose
conclusions the rule would change is shown for review (``multiple.cornerstone_changes``),
to refine the condition or accept. The screen dismisses with the same ``Decision`` as the
single-classification step-in, its ``parent`` naming where the rule goes.
"""

from __future__ import annotations

import contextlib
from collections.abc import Sequence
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
from rdrkit.errors import RdrkitError
from rdrkit.kb import Case, FeatureSpec, KnowledgeBase
from rdrkit.multiple import STOP, MultiClassification, classify_all, cornerstone_changes
from rdrkit.tui.differences import feature_specs
from rdrkit.tui.rulecheck import Check, check_condition, example_condition
from rdrkit.tui.screens.step_in import _HOW, Decision, StepIn
from rdrkit.tui.widgets.condition_editor import ConditionEditor
from rdrkit.tui.widgets.difference_list import DifferenceList
from rdrkit.tui.widgets.footer import Footer
from rdrkit.tui.widgets.rule_tree import RuleTree

__all__ = ["Fix", "MultipleStepInScreen", "fixes_for"]

SHORT = 30  # rows: a screen shorter than this shows the rule tree as a line


@dataclass(frozen=True)
class Fix:
    """One correction the teacher may make: ``action`` is ``stop``, ``replace`` or ``add``;
    ``parent`` the rule the new one goes under; ``wrong`` the conclusion stopped or replaced."""

    action: str
    parent: str
    wrong: str | None = None

    @property
    def key(self) -> str:
        return f"{self.action}:{self.parent}"


def fixes_for(kb: KnowledgeBase, result: MultiClassification) -> tuple[Fix, ...]:
    """What can be corrected on the case, in the order offered: each conclusion given (other
    than the no-advice one) stopped or replaced under its rule, then a conclusion added at the
    root and under each rule that held without giving one (its exceptions fired)."""
    no_advice = kb.no_advice
    out: list[Fix] = []
    for path in result.paths:
        given = kb.node_at(path).conclusion
        if given != no_advice:
            out += [Fix("stop", path, given), Fix("replace", path, given)]
    out.append(Fix("add", ""))
    giving = set(result.paths)
    out += [Fix("add", p) for p in result.satisfied if p and p not in giving]
    return tuple(out)


class MultipleStepInScreen(StepIn):
    """MCRDR's knowledge acquisition for one case, with a person answering."""

    ANSWER_ORDER = ("corrections", "conclusions", "condition", "differences", "suggestions")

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
        figures: dict[str, Any] | None = None,
    ) -> None:
        super().__init__()
        self.kb = kb
        # the file's @feature specs, the environment's (``features``) for those it lacks
        self.features = feature_specs(kb.header.features, features)
        self.all_conclusions = conclusions
        self.feature_names = feature_names
        self.reason = reason
        self.figures = figures or {}
        # The last steps, to rewind over and teach on (as the single-classification step-in)
        self.history: tuple[Any, ...] = (*(o for o in history if o is not opportunity), opportunity)
        self.index = len(self.history) - 1
        self.suggestions: tuple[Any, ...] = ()
        self._look(opportunity)

    def _look(self, opportunity: Any) -> None:
        """Take ``opportunity`` as the step being taught on."""
        self.opportunity = opportunity
        self.case: Case = opportunity.case
        self.result = classify_all(self.kb, self.case)
        self.fixes = fixes_for(self.kb, self.result)
        self.fix = self.fixes[0]
        self.conclusions: tuple[str, ...] = self._then_for(self.fix)

    # -- what the chosen correction implies ------------------------------------------------
    def _then_for(self, fix: Fix) -> tuple[str, ...]:
        """The conclusions the new rule may give: STOP to stop; another one to replace; one the
        case does not get yet (nor the no-advice one) to add."""
        if fix.action == "stop":
            return (STOP,)
        given = set(self.result.conclusions)
        if fix.action == "replace":
            return tuple(c for c in self.all_conclusions if c != fix.wrong and c != self.kb.no_advice)
        return tuple(c for c in self.all_conclusions if c not in given and c != self.kb.no_advice)

    @property
    def cornerstone(self) -> Case | None:
        """The cornerstone the difference list compares with: the new rule's parent's."""
        return self.kb.node_at(self.fix.parent).cornerstone if self.kb.root is not None else None

    # -- layout ---------------------------------------------------------------------------
    def compose(self) -> ComposeResult:
        yield Static(self._summary(), id="step-summary")
        with Horizontal(id="step-body"):
            with Vertical(id="step-left"):
                yield Label("1. correct:  ↑↓ enter", classes="title wraps")
                yield OptionList(
                    *(Option(self._fix_label(f), id=f.key) for f in self.fixes), id="corrections"
                )
                yield Label(self._cornerstone_title(), id="diff-title", classes="title wraps")
                yield self._difference_list()
                yield Static("", id="diff-detail")
                yield Label(
                    "rule tree (✓ held, ✗ did not; the bar gives a conclusion)",
                    id="tree-title",
                    classes="title wraps",
                )
                yield Static("", id="tree-line")  # the tree in a line, where the screen is short
                with VerticalScroll(id="tree-scroll", can_focus=False):
                    yield RuleTree(id="rule-tree")
            with Vertical(id="step-right"):
                yield Label("", id="then-label", classes="title wraps")
                yield OptionList(*(Option(c) for c in self.conclusions), id="conclusions")
                yield Label("3. when (IF): tick differences or type; enter commits", classes="title wraps")
                yield ConditionEditor(id="editor", example=example_condition(self.case, self.feature_names))
                yield Static("", id="fix-note")
                yield Label("suggestions (ctrl+g), fewest changes first", classes="title wraps")
                yield OptionList(id="suggestions")
        yield Footer()

    def _difference_list(self) -> DifferenceList:
        return DifferenceList(self.case, self.cornerstone, self.features, id="differences")

    def on_resize(self) -> None:
        # Below SHORT rows the left column (corrections, differences, the tree) left the tree
        # a box with no line in it (80x24): it collapses to a line that says what it holds.
        self.set_class(self.size.height < SHORT, "-short")
        with contextlib.suppress(NoMatches):
            self.query_one(RuleTree).refit()  # figures under a rule where they no longer fit

    def on_mount(self) -> None:
        self._show_fix()
        self.query_one("#corrections", OptionList).focus()
        self._recheck()

    # -- actions --------------------------------------------------------------------------

    def action_commit(self) -> None:
        check = self._recheck()
        conclusion = self._conclusion()
        if conclusion is None:
            self._say("pick a conclusion first (the THEN list): the case gets every one there is already")
            return
        if check.condition is None or check.holds_on_case is not True:
            self._say("the rule cannot be added: " + (check.error or "it does not hold on this case"))
            self.query_one("#condition", Input).focus()
            return
        self._review(check.condition, conclusion)

    def _review(self, condition: Condition, conclusion: str) -> None:
        parent = self.fix.parent
        try:
            changed = cornerstone_changes(self.kb, self.case, condition, conclusion, parent)
        except RdrkitError as err:
            self._say(f"the rule cannot be added: {err}")
            return
        if not changed:
            self.dismiss(Decision(condition, conclusion, False, self.opportunity, parent=parent))
            return
        from rdrkit.tui.screens.review_changes import ReviewChangesScreen

        def reviewed(accepted: bool | None) -> None:
            if accepted:
                self.dismiss(Decision(condition, conclusion, True, self.opportunity, parent=parent))
            else:
                self._say("refine the condition so that it excludes the cornerstones listed")
                self.query_one("#condition", Input).focus()

        self.app.push_screen(ReviewChangesScreen(changed, self.kb, conclusion), reviewed)

    # -- handlers ---------------------------------------------------------------------------
    @on(OptionList.OptionHighlighted, "#corrections")
    async def _fix_highlighted(self, event: OptionList.OptionHighlighted) -> None:
        fix = next(f for f in self.fixes if f.key == event.option.id)
        if fix == self.fix:
            return
        self.fix = fix
        self.conclusions = self._then_for(fix)
        picker = self.query_one("#conclusions", OptionList)
        picker.clear_options()
        picker.add_options([Option(c) for c in self.conclusions])
        picker.highlighted = 0 if self.conclusions else None
        # Another parent, another cornerstone: a new list (the old one removed first: same id).
        await self.query_one(DifferenceList).remove()
        await self.query_one("#step-left").mount(self._difference_list(), before="#diff-detail")
        self.query_one("#diff-title", Label).update(self._cornerstone_title())
        self._show_fix()
        self._recheck()

    @on(OptionList.OptionSelected, "#corrections")
    def _fix_picked(self) -> None:
        self.query_one("#conclusions", OptionList).focus()

    @on(OptionList.OptionSelected, "#conclusions")
    def _then_picked(self) -> None:
        if self.query_one(ConditionEditor).value.strip():
            self.query_one("#condition", Input).focus()
        else:
            self.query_one(DifferenceList).focus()

    @on(OptionList.OptionHighlighted, "#conclusions")
    def _then_highlighted(self) -> None:
        self._show_then()
        self._suggest()

    @on(OptionList.OptionSelected, "#suggestions")
    def _suggestion_picked(self, event: OptionList.OptionSelected) -> None:
        self._use_suggestion(int(event.option.id or 0))

    def action_suggest(self) -> None:
        suggestions = self.query_one("#suggestions", OptionList)
        index = suggestions.highlighted if suggestions.highlighted is not None else 0
        if index < len(self.suggestions):
            self._use_suggestion(index)

    def _use_suggestion(self, index: int) -> None:
        self.query_one(ConditionEditor).value = self.suggestions[index].text
        self.query_one("#condition", Input).focus()
        self._recheck()

    def _suggest(self) -> None:
        """The suggestions for the correction and conclusion picked now."""
        from rdrkit.tui.highlight import rdr_text
        from rdrkit.tui.suggest_multiple import suggest_multiple

        conclusion = self._conclusion()
        self.suggestions = (
            ()
            if conclusion is None
            else suggest_multiple(
                self.kb, self.case, self.cornerstone, conclusion, self.fix.parent, self.features
            )
        )
        picker = self.query_one("#suggestions", OptionList)
        picker.clear_options()
        for i, s in enumerate(self.suggestions):
            label = rdr_text(s.text)
            label.append(
                "   changes no cornerstone" if not s.changes else f"   changes {s.changes} cornerstone(s)",
                "dim",
            )
            picker.add_option(Option(label, id=str(i)))

    def on_descendant_focus(self, _event: object) -> None:
        self._show_detail()

    # -- helpers ----------------------------------------------------------------------------
    def _show_fix(self) -> None:
        self.query_one(RuleTree).show(self.kb, self.result, self.figures, under=self.fix.parent)
        self.query_one("#tree-line", Static).update(self._tree_line())
        self._show_then()
        self._suggest()
        self._show_detail()
        self.query_one("#fix-note", Static).update(Text(self._fix_words(), "dim"))

    def _tree_line(self) -> Text:
        """The rule tree in a line: how many rules, and how many held (where the new rule goes
        is in the note under the editor)."""
        text = Text("rule tree: ", "bold")
        text.append(f"{len(self.kb)} rules, {len(self.result.satisfied)} held")
        text.append(f"  (shown from {SHORT} rows)", "dim")
        return text

    def _show_then(self) -> None:
        conclusion = self._conclusion()
        if self.fix.action == "stop":
            words = f" STOP (withdraws {self.fix.wrong})"
        elif conclusion is None:
            words = " (none left to add: the case gets every conclusion)" if not self.conclusions else "  ↑↓"
        else:
            words = f" {conclusion}"
        self.query_one("#then-label", Label).update(f"2. the new rule concludes (THEN):{words}")

    def _show_detail(self) -> None:
        diffs = self.query_one(DifferenceList)
        detail = diffs.detail() if diffs.rows else Text("")
        if diffs.has_focus:
            detail.append("   space ticks, ← → threshold; typing goes to the IF field", "dim")
        self.query_one("#diff-detail", Static).update(detail)

    def _conclusion(self) -> str | None:
        picker = self.query_one("#conclusions", OptionList)
        if picker.highlighted is None or picker.highlighted >= len(self.conclusions):
            return None
        return self.conclusions[picker.highlighted]

    def _recheck(self) -> Check:
        editor = self.query_one(ConditionEditor)
        check = check_condition(editor.value, self.case, self.cornerstone, self.feature_names)
        editor.show_check(check, self.cornerstone is not None)
        return check

    def _say(self, message: str) -> None:
        self.query_one("#check", Static).update(Text(f"✗ {message}", "bold red"))

    def _line(self, path: str) -> str:
        """The rule by its line (``the root`` where it has none)."""
        line = self.kb.node_at(path).line
        return f"line {line}" if line else ("the root" if path == "" else f"rule {path}")

    def _where(self, path: str) -> str:
        """Where a new rule goes: ``the root``, or the rule by its line."""
        return "the root" if path == "" else self._line(path)

    def _fix_label(self, fix: Fix) -> Text:
        if fix.action == "stop":
            return Text(f"stop {fix.wrong} ({self._line(fix.parent)})")
        if fix.action == "replace":
            return Text(f"replace {fix.wrong} ({self._line(fix.parent)}) by another conclusion")
        if fix.parent == "":
            return Text("add a conclusion (a rule under the root)")
        if self.kb.node_at(fix.parent).conclusion == STOP:
            return Text(f"add a conclusion under {self._line(fix.parent)} (an exception to its STOP)")
        return Text(f"add a conclusion under {self._line(fix.parent)} (refines its context)")

    def _fix_words(self) -> str:
        where = self._where(self.fix.parent)
        if self.fix.action == "stop":
            return f"a STOP rule under {where}: where it holds, {self.fix.wrong} is withdrawn"
        if self.fix.action == "replace":
            return f"an exception under {where}: where it holds, its conclusion replaces {self.fix.wrong}"
        if not self.result.advice:
            return f"a new rule under {where}: where it holds, the case gets its conclusion as advice"
        return f"a new rule under {where}: where it holds, its conclusion joins the case's others"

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
        text.append("  conclusions: ")
        by = self.result.by_conclusion()
        parts = []
        for conclusion in self.result.conclusions:
            lines = ", ".join(self._line(p) for p in by[conclusion])
            parts.append(f"{conclusion} ({lines})")
        text.append("{" + "; ".join(parts) + "}" if parts else "none", "bold")
        if self.result.stopped:
            text.append(f"  stopped by {', '.join(self._line(p) for p in self.result.stopped)}", "dim")
        if self.reason:
            text.append(f"\n{self.reason}", "yellow")
        return text

    def _cornerstone_title(self) -> str:
        where = self._where(self.fix.parent)
        if self.cornerstone is None:
            return f"this case ({where} has no cornerstone: the review lists any the rule would change)"
        if dict(self.cornerstone) == dict(self.case):
            return f"this case equals the cornerstone of {where}: no rule can tell them apart"
        return f"this case vs the cornerstone of {where}"
