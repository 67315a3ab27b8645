"""Lint never fails with an internal error, whatever the text, and agrees with classification."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from rdrkit.engine import classify
from rdrkit.lint.config import LintConfig
from rdrkit.lint.runner import lint_text
from rdrkit.syntax import parse
from tests.profiles import examples

ALL = LintConfig(select=("ALL",))
TOKENS = [
    "IF ",
    "velocity",
    "position",
    "front",
    " > ",
    " <= ",
    " == ",
    " != ",
    "0",
    "-0.5",
    "1e-3",
    " AND ",
    " OR ",
    "NOT ",
    "(",
    ")",
    ":",
    " GO LEFT",
    " GO RIGHT",
    " EXPLORE",
    "NO TRUE NODE",
    "NO FALSE NODE",
    "\n",
    "\n  ",
    "\n    ",
    "\n\t",
    "# rdrkit: ignore[RDR1]",
    "@cornerstone velocity=0",
    "@env rdrkit/MountainCar-v0",
    "@feature velocity number [-0.07, 0.07]",
    "TRUE",
    "FALSE",
    "1==1",
    "\r\n",
    "\ufeff",
    "x",
]


@settings(max_examples=examples(3))
@given(st.lists(st.sampled_from(TOKENS), max_size=40))
def test_any_text_gives_findings_not_exceptions(tokens):
    for f in lint_text("".join(tokens), "fuzz.rdr", config=ALL):
        assert f.line >= 1 and f.column >= 1 and f.code.startswith("RDR")


LEAVES = [
    "velocity > 0",
    "velocity <= 0",
    "position < -0.5",
    "position >= -0.5",
    "velocity > 0.01",
    "velocity < 0 AND position > 0",
    "1==1",
    "NOT velocity > 0",
    "position < -0.5 OR velocity > 0",
]
CONCLUSIONS = ["GO LEFT", "GO RIGHT", "DO NOTHING", "EXPLORE"]


@st.composite
def trees(draw):
    """Random small trees as text: each rule gets at most two children (TRUE, then FALSE)."""
    lines = ["IF 1==1 : EXPLORE"]
    open_nodes = [[0, 0]]  # [depth, children so far] along the last rule's path
    for _ in range(draw(st.integers(1, 7))):
        choices = [i for i, (_, kids) in enumerate(open_nodes) if kids < 2]
        if not choices:
            break
        i = draw(st.sampled_from(choices))
        depth = open_nodes[i][0] + 1
        open_nodes[i][1] += 1
        lines.append(
            "  " * depth + f"IF {draw(st.sampled_from(LEAVES))} : {draw(st.sampled_from(CONCLUSIONS))}"
        )
        open_nodes = open_nodes[: i + 1] + [[depth, 0]]
    return "\n".join(lines) + "\n"


GRID = [
    {"position": p, "velocity": v}
    for p in (-1.2, -0.6, -0.5, -0.4, 0.0, 0.3)
    for v in (-0.07, -0.01, 0.0, 0.005, 0.01, 0.02)
]


@settings(max_examples=examples(3))
@given(trees())
def test_logic_findings_agree_with_classifying_cases(text):
    """A node reported unreachable is never reached-and-fired; a dead conclusion is never the answer."""
    kb = parse(text)
    findings = lint_text(text, "t.rdr", config=LintConfig(select=("RDR102", "RDR103", "RDR104")))
    nodes = {n.line: (p, n) for p, n in kb.nodes()}
    results = [classify(kb, case) for case in GRID]
    for f in findings:
        path, _node = nodes[f.line]
        if f.code == "RDR102":
            assert not any(s.path == path and s.held for r in results for s in r.trace)
        elif f.code == "RDR103":
            assert all(r.classification_path != path for r in results)
        if f.witness is not None and f.code in ("RDR103", "RDR104"):
            r = classify(kb, f.witness)
            assert any(s.path == path and s.held for s in r.trace)  # the witness makes the rule fire


# Characters ``str.splitlines`` breaks a line at but the language does not: they may stand in
# a comment (or a string), and every line number lint gives or edits must be the parser's.
_NOT_LINE_ENDS = ("\x0b", "\x0c", "\x1c", "\x1d", "\x1e", "\x85", "\u2028", "\u2029")


def test_lines_are_split_where_the_parser_splits_them():
    from rdrkit.syntax import source_lines

    for ch in _NOT_LINE_ENDS:
        text = f"IF 1==1 : EXPLORE  # a{ch}b\n  IF x > 0 : GO  # c\n"
        assert source_lines(text) == [f"IF 1==1 : EXPLORE  # a{ch}b", "  IF x > 0 : GO  # c"]
    assert source_lines("a\r\nb\rc\n") == ["a", "b", "c"]
    assert source_lines("a\n\n") == ["a", ""] and source_lines("") == [] and source_lines("a") == ["a"]


def test_a_fix_keeps_a_comment_that_holds_a_character_splitlines_breaks_at():
    from rdrkit.lint.fixes import apply_fixes
    from rdrkit.lint.runner import context_for
    from rdrkit.rewrite import comments_of, verify

    for ch in _NOT_LINE_ENDS:
        text = f"IF 1==1 : EXPLORE\n  IF v : EXPLORE  # why{ch}so\n  IF w : GO\n"
        ctx = context_for(text, "t.rdr")
        (finding,) = [f for f in lint_text(text, "t.rdr") if f.code == "RDR104"]
        new, applied = apply_fixes(text, [finding.fix])
        assert applied and f"# why{ch}so" in new
        kb = verify(new, "t.rdr", same_answers_as=ctx.kb, domain=ctx.domain)
        assert comments_of(kb) == comments_of(ctx.kb)
