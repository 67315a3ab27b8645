"""Knowledge bases as code under test: cornerstones and case files as regression tests.

Every rule's cornerstone is a test (classified by the whole tree, it must still reach its
rule and get the rule's conclusion: a later rule that captured it broke the rule's reason to
be), and every row of a case file is one (it must get its ``expected`` conclusion; a case no
rule holds for gets the no-advice conclusion). ``run_tests`` is pure; the command prints.

Under ``@kind multiple`` a case gets a set of conclusions: its ``expected`` cell lists them
all, separated by ``|`` (``GO LEFT|DO NOTHING``, in any order), and the test passes when the
set is exactly that (no conclusion at all is the no-advice conclusion). A cornerstone passes
when its own rule still gives its conclusion for it (a stopping rule: still stops it).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from rdrkit.authoring.cases import LabelledCase
from rdrkit.engine import Classification, classify
from rdrkit.errors import MissingFeatureError
from rdrkit.kb import Case, KnowledgeBase

__all__ = ["TestOutcome", "run_tests", "conclusion_of", "trace_lines", "expected_set"]


@dataclass(frozen=True)
class TestOutcome:
    """One test: what it is, where it comes from, what it expects and what the tree gave."""

    kind: str  # "cornerstone" | "case"
    where: str  # FILE:LINE of the rule (cornerstones) or of the case row
    name: str
    expected: str
    got: str | None
    got_line: int | None  # the line of the rule that concluded (None: no rule held)
    passed: bool
    detail: str = ""  # why it failed beyond the conclusion (a cornerstone that left its rule)
    trace: tuple[str, ...] = ()
    kb_source: str = ""  # the knowledge base's file name, for "rule at KB:LINE"

    __test__ = False  # not a pytest test class

    @property
    def message(self) -> str:
        got = self.got if self.got is not None else "no conclusion"
        at = f" (rule at {self.source_of_rule})" if self.got_line is not None else " (no rule held)"
        text = f"{self.where}: expected {self.expected}, got {got}{at}"
        return text + (f"; {self.detail}" if self.detail else "")

    @property
    def source_of_rule(self) -> str:
        return f"{self.kb_source}:{self.got_line}"


def conclusion_of(kb: KnowledgeBase, result: Classification) -> str:
    """The conclusion a case gets: the classification node's, or no-advice when no rule held."""
    return result.conclusion if result.conclusion is not None else kb.no_advice


def trace_lines(kb: KnowledgeBase, result: Classification) -> tuple[str, ...]:
    """The evaluated path, one line a rule: its line, condition, held or failed, values read."""
    from rdrkit.syntax import format_condition

    out = []
    for step in result.trace:
        read = ", ".join(f"{k}={_shown(v)}" for k, v in step.values)
        mark = "held  " if step.held else "failed"
        out.append(
            f"{kb.source}:{step.node.line or '?'}: IF {format_condition(step.node.condition)}  {mark}  {read}".rstrip()
        )
    return tuple(out)


def _shown(v: float | bool | str) -> str:
    if isinstance(v, str):
        return v  # a category value, by name
    return ("true" if v else "false") if isinstance(v, bool) else f"{v:g}"


def _line(kb: KnowledgeBase, result: Classification) -> int | None:
    node = result.classification_node
    return None if node is None else node.line


def expected_set(expected: str) -> frozenset[str]:
    """The conclusions an ``expected`` cell names (``GO LEFT|DO NOTHING``: two)."""
    return frozenset(part.strip() for part in expected.split("|"))


def _multiple_tests(kb: KnowledgeBase, cases: Iterable[LabelledCase]) -> list[TestOutcome]:
    from rdrkit.multiple import STOP, classify_all

    out: list[TestOutcome] = []
    tests: list[tuple[str, str, str, str, Case, str | None]] = [
        (
            "cornerstone",
            f"{kb.source}:{n.line or '?'}",
            f"cornerstone of line {n.line or '?'}",
            n.conclusion,
            n.cornerstone,
            p,
        )
        for p, n in kb.nodes()
        if n.cornerstone is not None
    ]
    tests += [("case", lc.where, lc.name or lc.where, lc.expected, lc.case, None) for lc in cases]
    for kind, where, name, expected, case, path in tests:
        try:
            result = classify_all(kb, case)
        except MissingFeatureError as err:
            out.append(TestOutcome(kind, where, name, expected, None, None, False, str(err), (), kb.source))
            continue
        got = "|".join(result.conclusions) or kb.no_advice
        line = kb.node_at(result.paths[0]).line if result.paths else None
        detail = ""
        if path is None:
            passed = expected_set(got) == expected_set(expected)
        elif expected == STOP:
            passed = path in result.stopped
            detail = "" if passed else "its stopping rule no longer stops it"
        else:
            passed = path in result.paths
            if not passed:
                detail = (
                    "an exception of its rule holds on it"
                    if path in result.satisfied
                    else "it no longer reaches its own rule"
                )
        out.append(TestOutcome(kind, where, name, expected, got, line, passed, detail, (), kb.source))
    return out


def run_tests(kb: KnowledgeBase, cases: Iterable[LabelledCase] = ()) -> list[TestOutcome]:
    """Every cornerstone test (file order), then every case test (in the order given)."""
    if kb.header.multiple:
        return _multiple_tests(kb, cases)
    out: list[TestOutcome] = []
    for path, node in kb.nodes():
        if node.cornerstone is None:
            continue
        where = f"{kb.source}:{node.line or '?'}"
        name = f"cornerstone of line {node.line or '?'}"
        try:
            result = classify(kb, node.cornerstone)
        except MissingFeatureError as err:
            out.append(
                TestOutcome(
                    "cornerstone", where, name, node.conclusion, None, None, False, str(err), (), kb.source
                )
            )
            continue
        got = conclusion_of(kb, result)
        reached = result.classification_path == path
        detail = "" if reached or got != node.conclusion else "it no longer reaches its own rule"
        out.append(
            TestOutcome(
                "cornerstone",
                where,
                name,
                node.conclusion,
                got,
                _line(kb, result),
                reached and got == node.conclusion,
                detail,
                () if reached else trace_lines(kb, result),
                kb.source,
            )
        )
    for lc in cases:
        try:
            result = classify(kb, lc.case)
        except MissingFeatureError as err:
            out.append(
                TestOutcome(
                    "case",
                    lc.where,
                    lc.name or lc.where,
                    lc.expected,
                    None,
                    None,
                    False,
                    str(err),
                    (),
                    kb.source,
                )
            )
            continue
        got = conclusion_of(kb, result)
        ok = got == lc.expected
        out.append(
            TestOutcome(
                "case",
                lc.where,
                lc.name or lc.where,
                lc.expected,
                got,
                _line(kb, result),
                ok,
                "",
                () if ok else trace_lines(kb, result),
                kb.source,
            )
        )
    return out
