"""The language server on a @kind multiple file: outline, hover, completion, diagnostics."""

from __future__ import annotations

from rdrkit.lsp.analysis import analyse
from rdrkit.lsp.language import MAX_NESTING, completions, hover, symbols
from rdrkit.syntax import bundled_text

MC = bundled_text("multiple/mc_multi")


def test_an_mcrdr_file_has_no_findings_and_an_outline_of_exceptions() -> None:
    a = analyse(MC, "mc_multi.rdr")
    assert a.kb is not None and a.findings == []
    _header, root = symbols(a)
    assert [c.name for c in root.children] == [
        "IF velocity > 0 : GO RIGHT",
        "IF velocity < 0 : GO LEFT",
        "IF position < -1.1 : GO RIGHT",
        "IF velocity == 0 : DO NOTHING",
    ]
    assert {c.detail for c in root.children} == {"exception"}
    assert [c.name for c in root.children[0].children] == ["IF position > 0.5 : STOP"]


def test_hover_says_what_a_rule_is_under_kind_multiple() -> None:
    a = analyse(MC, "mc_multi.rdr")
    lines = MC.splitlines()
    right = lines.index("  IF position < -1.1: GO RIGHT") + 1
    text = hover(a, right, 4) or ""
    assert "an exception of its parent; every sibling is tried too" in text
    assert "Classifies 1 of the knowledge base's 6 cornerstone cases." in text
    stop = lines.index("    IF position > 0.5: STOP") + 1
    assert "A stopping rule" in (hover(a, stop, 6) or "")


def test_stop_is_offered_as_a_conclusion_only_under_kind_multiple() -> None:
    a = analyse(MC, "mc_multi.rdr")
    line = MC.splitlines().index("  IF velocity < 0: GO LEFT") + 1
    assert "STOP" in [c.label for c in completions(a, line, 20)]
    single = analyse("@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE\n", "s.rdr")
    assert "STOP" not in [c.label for c in completions(single, 2, 11)]


def test_the_outline_of_a_deep_mcrdr_tree_is_bounded() -> None:
    depth = 120
    text = "@kind multiple\n" + "".join(
        "  " * i + f"IF x > {i}: C\n  {'  ' * i}IF y > {i}: D\n" for i in range(depth)
    )
    (root,) = symbols(analyse(text, "deep.rdr"))
    level, node = 0, root
    while node.children:
        level, node = level + 1, node.children[-1]
    assert level == MAX_NESTING


def test_hover_on_the_kind_line_says_what_it_means() -> None:
    a = analyse("@kind multiple\nIF TRUE: EXPLORE\n", "m.rdr")
    said = hover(a, 1, 8)
    assert said is not None and "every child is an exception" in said
    single = hover(analyse("@kind single\nIF TRUE: EXPLORE\n", "s.rdr"), 1, 8)
    assert single is not None and "binary tree" in single
