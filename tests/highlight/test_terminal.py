"""``.rdr`` in colour: ``rdrkit show`` on a terminal, the condition editor, and what stays light."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from rich.text import Text

from rdrkit.cli import main
from rdrkit.highlight.rules import Kind
from rdrkit.highlight.terminal import STYLE_OF, highlighted
from rdrkit.tui.highlight import RdrHighlighter

from .reference import ROOT

MC = str(ROOT / "knowledge_bases" / "mc_full.rdr")
ESC = "\x1b["


def _styles(text: Text) -> dict[str, str]:
    return {text.plain[span.start : span.end]: str(span.style) for span in text.spans}


def test_show_colours_conditions_and_conclusions_when_asked(capsys):
    assert main(["show", MC, "--color", "always"]) == 0
    out = capsys.readouterr().out
    assert ESC in out
    line = next(x for x in out.splitlines() if "velocity" in x and "GO RIGHT" in x)
    assert f"{ESC}1;35mIF{ESC}0m" in line  # the keyword in the editor's magenta
    assert f"{ESC}32mvelocity{ESC}0m" in line and f"{ESC}1;34mGO RIGHT{ESC}0m" in line


def test_show_is_plain_when_piped_and_under_no_color(capsys, monkeypatch):
    assert main(["show", MC]) == 0  # capsys is not a terminal
    plain = capsys.readouterr().out
    assert (
        ESC not in plain and "IF velocity > 0 → GO RIGHT" in plain
    ) or "IF velocity > 0 -> GO RIGHT" in plain
    monkeypatch.setenv("NO_COLOR", "1")
    monkeypatch.setattr(sys.stdout, "isatty", lambda: True)
    assert main(["show", MC]) == 0
    assert capsys.readouterr().out == plain
    assert main(["show", MC, "--color", "never"]) == 0
    assert capsys.readouterr().out == plain


def test_show_on_a_terminal_colours_by_default():
    # a real pseudo-terminal: the default is colour when stdout is one
    pty = pytest.importorskip("pty")
    parent, child = pty.openpty()
    env = {k: v for k, v in os.environ.items() if k != "NO_COLOR"}
    done = subprocess.run(
        [sys.executable, "-m", "rdrkit", "show", MC],
        stdout=child,
        stderr=subprocess.PIPE,
        env=env,
        timeout=60,
    )
    os.close(child)
    out = os.read(parent, 65536).decode()
    os.close(parent)
    assert done.returncode == 0 and ESC in out and "EXPLORE" in out


def test_the_cornerstone_line_colours_its_case():
    text = highlighted("velocity=-0.5, left=true", "case")
    styles = _styles(text)
    assert styles["velocity"] == STYLE_OF[Kind.NAME]
    assert styles["-0.5"] == STYLE_OF[Kind.NUMBER] and styles["true"] == STYLE_OF[Kind.CONSTANT]


def test_the_condition_editor_keeps_its_colours():
    text = Text("NOT left AND velocity >= -0.5  # why")
    RdrHighlighter().highlight(text)
    assert _styles(text) == {
        "NOT": "bold magenta",
        "left": "green",
        "AND": "bold magenta",
        "velocity": "green",
        ">=": "bold yellow",
        "-0.5": "cyan",
        "# why": "dim italic",
    }


def test_highlighting_imports_nothing_heavy():
    code = (
        "import sys, rdrkit.highlight.pygments_lexer as p, rdrkit.highlight.terminal, rdrkit.commands.show;"
        "list(p.RdrLexer().get_tokens('IF x > 0: GO\\n'));"
        "print(sorted(m for m in ('numpy', 'gymnasium', 'textual') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"


def test_pygments_finds_the_lexer_by_name_and_file_name():
    from pygments.lexers import get_lexer_by_name, get_lexer_for_filename

    from rdrkit.highlight.pygments_lexer import RdrLexer

    assert isinstance(get_lexer_by_name("rdr"), RdrLexer)
    assert isinstance(get_lexer_for_filename("mc_full.rdr"), RdrLexer)
