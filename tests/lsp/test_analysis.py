"""The language server's answers, without a client: analysis, hover, completion, outline."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from rdrkit.lsp.analysis import analyse, fix_all, formatted
from rdrkit.lsp.language import MAX_NESTING, completions, hover, symbols
from rdrkit.syntax import format_kb, parse

ROOT = Path(__file__).resolve().parents[2]
TAUGHT = """@env rdrkit/MountainCar-v0
IF 1==1 : EXPLORE
  IF velocity > 0: GO RIGHT
    @cornerstone position=-0.5, velocity=0.01
    @added by=user:ann at=2026-12-13T10:00:00Z episode=3 step=12
    NO TRUE NODE
    IF velocity < 0: GO LEFT
      @cornerstone position=-0.5, velocity=-0.01
"""


def test_hover_on_a_rule_gives_its_cornerstone_provenance_and_cornerstones_it_classifies() -> None:
    a = analyse(TAUGHT, "taught.rdr")
    text = hover(a, 5, 1)  # on the @added line: still the rule above it
    assert text is not None and text.startswith("**IF velocity > 0 : GO RIGHT**")
    assert "`position=-0.5, velocity=0.01`" in text and "by user:ann" in text and "episode 3" in text
    assert "Classifies 1 of the knowledge base's 2 cornerstone cases." in text
    assert "Cornerstone: none" in (hover(a, 2, 4) or "")
    assert "Classifies 0 of" in (hover(a, 2, 4) or "")  # each cornerstone reaches its own rule
    assert hover(a, 1, 3) is None  # the @env line is no rule, and 'env' no feature


def test_hover_on_a_feature_gives_its_type_and_range() -> None:
    a = analyse(TAUGHT, "taught.rdr")
    text = hover(a, 3, 8)
    assert text is not None and text.startswith("**velocity**: number, range [-0.07, 0.07]")
    assert "rdrkit/MountainCar-v0 (@env)" in text
    car = analyse("@env rdrkit/SelfDrivingCar-v0\nIF left OR right: TURN LEFT\n", "car.rdr")
    assert (hover(car, 2, 5) or "").startswith("**left**: Boolean")
    assert "values 1, 1.5, 2" in (
        hover(analyse("@env rdrkit/SelfDrivingCar-v0\nIF velocity > 2: ACCELERATE\n", "c"), 2, 5) or ""
    )


def test_completion_works_while_the_rules_do_not_parse() -> None:
    a = analyse("@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE\n  IF velocity > 0 AND p", "typing.rdr")
    assert a.kb is None and a.findings[0].code == "RDR001"
    labels = [c.label for c in completions(a, 3, 24)]
    assert labels[:2] == ["position", "velocity"] and "GO RIGHT" in labels
    assert [c.label for c in completions(a, 2, 11)] == ["GO LEFT", "DO NOTHING", "GO RIGHT", "EXPLORE"]
    headerless = analyse("IF x > 0: UP\n  IF x > 1: DOWN\n", "h.rdr")
    assert [c.label for c in completions(headerless, 2, 14)] == ["UP", "DOWN", "EXPLORE"]


def test_formatting_and_fix_all() -> None:
    messy = "IF 1==1 : EXPLORE\r\n  IF velocity>0:GO RIGHT\r\n"
    assert formatted(messy, "m.rdr") == format_kb(parse(messy)).replace("\n", "\r\n")  # CRLF kept, as fmt
    assert formatted("IF velocity >: X\n", "bad.rdr") is None
    tabs = "@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE\n\tIF velocity > 0: GO RIGHT\n"
    assert fix_all(analyse(tabs, "f.rdr")) == (tabs.replace("\t", "  "), 1)  # RDR401's safe fix
    assert fix_all(analyse(tabs.replace("\t", "  "), "f.rdr")) is None  # nothing left to fix


def test_the_outline_of_a_deep_tree_is_bounded() -> None:
    depth = 300
    kb_text = "".join("  " * i + f"IF x > {i}: C\n" for i in range(depth))
    (root,) = symbols(analyse(kb_text, "deep.rdr"))
    level, node = 0, root
    while node.children:
        level, node = level + 1, node.children[0]
    assert level == MAX_NESTING
    assert sum(1 for _ in _walk(root)) == depth


def _walk(sym):
    stack = [sym]
    while stack:
        s = stack.pop()
        yield s
        stack.extend(s.children)


def test_the_command_names_the_extra_when_pygls_is_missing() -> None:
    code = "import sys; sys.modules['pygls'] = None; from rdrkit.cli import main; sys.exit(main(['lsp']))"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert proc.returncode == 2 and proc.stdout == ""
    assert "needs the extra rdrkit[lsp]" in proc.stderr and "pip install 'rdrkit[lsp]'" in proc.stderr
    assert "Traceback" not in proc.stderr


HOSTILE = [
    "",
    "\x00IF",
    "IF " + "(" * 400 + "x",
    "IF 1==1: A\n" + "  " * 3 + "IF x > 1e999: B\n",
    "@feature x number [1, 0]\nIF x: A\n",
    "\ufeffIF 1==1: A\n\tIF\n",
    "IF é > 0: 😋\n",
]


def test_hostile_documents_get_answers_not_exceptions() -> None:
    for text in HOSTILE:
        a = analyse(text, "hostile.rdr")
        lines = max(len(a.lines), 1)
        for line in range(1, lines + 2):
            hover(a, line, 1)
            completions(a, line, 3)
        symbols(a)
        formatted(text, "hostile.rdr")
        fix_all(a)
        assert a.kb is not None or any(f.code == "RDR001" for f in a.findings)
