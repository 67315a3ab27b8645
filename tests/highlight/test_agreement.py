"""The three readers of ``.rdr`` agree: the parser, the Pygments lexer and the TextMate grammar.

Every bundled knowledge base, every docs example and a file with every terminal are cut by
each, and the class of every character that is not a space must be the same.
"""

from __future__ import annotations

import json
import shutil
import subprocess

import pytest

from rdrkit.highlight.pygments_lexer import TOKEN_OF, RdrLexer
from rdrkit.highlight.rules import Kind, tokenize
from rdrkit.highlight.textmate import SCOPE_OF, grammar_json
from rdrkit.syntax.parser import built_lark

from .reference import ROOT, parser_kinds, parser_tokens, samples

SAMPLES = samples()
VSCODE = ROOT / "editors" / "vscode"


def _differences(text: str, kinds: list[Kind]) -> list[str]:
    expected = parser_kinds(text)
    assert len(kinds) == len(expected)
    bad = []
    for i, (got, want) in enumerate(zip(kinds, expected, strict=True)):
        if not text[i].isspace() and got != want:
            line = text.count("\n", 0, i) + 1
            col = i - (text.rfind("\n", 0, i) + 1) + 1
            bad.append(f"{line}:{col} {text[i]!r}: {got.value}, the parser says {want.value}")
    return bad


def _per_char(text: str, pieces) -> list[Kind]:
    kinds = [Kind.SPACE] * len(text)
    for start, end, kind in pieces:
        kinds[start:end] = [kind] * (end - start)
    return kinds


def test_the_samples_include_docs_examples_and_every_terminal():
    assert any(".md#" in name for name in SAMPLES) and any("knowledge_bases/" in n for n in SAMPLES)
    seen = {terminal for text in SAMPLES.values() for terminal, _, _ in parser_tokens(text)}
    every = {t.name for t in built_lark().terminals} - {"WS"}
    assert every - seen == set(), "every_terminal.rdr no longer has every terminal of rdr.lark"


@pytest.mark.parametrize("name", sorted(SAMPLES))
def test_the_pygments_lexer_agrees_with_the_parser(name):
    text = SAMPLES[name]
    kind_of = {token: kind for kind, token in TOKEN_OF.items()}
    pieces, at = [], 0
    for start, token, value in RdrLexer().get_tokens_unprocessed(text):
        assert start == at, "the lexer skipped text"
        pieces.append((start, start + len(value), kind_of[token]))
        at = start + len(value)
    assert at == len(text)
    assert _differences(text, _per_char(text, pieces)) == []


def test_the_highlighter_colours_broken_text_without_failing():
    text = 'IF velocity >> 0 AND @bogus "unclosed\n  @cornerstone x=1, y=maybe\n  IF ~ : GO\n'
    pieces = list(tokenize(text))
    assert "".join(text[a:b] for a, b, _ in pieces) == text
    assert Kind.ERROR in {k for _, _, k in pieces}
    assert [k for a, b, k in pieces if text[a:b] == "velocity"] == [Kind.NAME]


def test_the_committed_textmate_grammar_is_generated_from_the_grammar():
    committed = (VSCODE / "syntaxes" / "rdr.tmLanguage.json").read_text(encoding="utf-8")
    assert committed == grammar_json(), "run: python -m rdrkit.highlight.textmate"


def _textmate_kinds(text: str, lines: list[list[list]]) -> list[Kind]:
    kind_of = {scope: kind for kind, scope in SCOPE_OF.items()}
    kinds: list[Kind] = []
    for source_line, tokens in zip(text.split("\n"), lines, strict=True):
        line_kinds = [Kind.SPACE] * len(source_line)
        for start, stop, scopes in tokens:
            end = min(stop, len(source_line))  # the engine's last token may cover the line end
            named = [kind_of[s] for s in scopes if s in kind_of]
            kind = named[-1] if named else Kind.SPACE if source_line[start:end].isspace() else Kind.ERROR
            line_kinds[start:end] = [kind] * (end - start)
        kinds += [*line_kinds, Kind.SPACE]
    return kinds[: len(text)]


@pytest.mark.skipif(shutil.which("node") is None, reason="needs node (the TextMate engine is VS Code's)")
def test_the_textmate_grammar_agrees_with_the_parser(tmp_path):
    if not (VSCODE / "node_modules" / "vscode-textmate").is_dir():
        pytest.skip("needs `npm ci` in editors/vscode (.ci/run does it when npm is present)")
    names = sorted(SAMPLES)
    files = []
    for i, name in enumerate(names):
        path = tmp_path / f"{i}.rdr"
        path.write_text(SAMPLES[name], encoding="utf-8")
        files.append(str(path))
    grammar = VSCODE / "syntaxes" / "rdr.tmLanguage.json"
    done = subprocess.run(
        ["node", str(VSCODE / "tokenize.js"), str(grammar), *files],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=VSCODE,
    )
    assert done.returncode == 0, done.stderr
    results = json.loads(done.stdout)
    bad = {
        name: diff
        for name, lines in zip(names, results, strict=True)
        if (diff := _differences(SAMPLES[name], _textmate_kinds(SAMPLES[name], lines)))
    }
    assert bad == {}
