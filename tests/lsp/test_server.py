"""``rdrkit lsp`` end to end: a client (pytest-lsp) drives the real server process over stdio."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
import pytest_lsp
from lsprotocol import types
from pytest_lsp import ClientServerConfig, LanguageClient, client_capabilities

from rdrkit.syntax import format_kb, parse

pytestmark = pytest.mark.asyncio(loop_scope="module")

ROOT = Path(__file__).resolve().parents[2]
MC_FULL = (ROOT / "knowledge_bases" / "mc_full.rdr").read_text(encoding="utf-8")
# An exception that concludes what its rule does (RDR104, with a witness case).
REDUNDANT = """@env rdrkit/MountainCar-v0
IF 1==1 : EXPLORE
  IF position < -0.53: GO RIGHT
    IF velocity >= 0: GO RIGHT
"""
# Unformatted, with a misspelt feature (a did-you-mean fix) and a rule that can never fire.
MESSY = """@env rdrkit/MountainCar-v0
IF 1==1 : EXPLORE
  IF velocty>0:GO RIGHT
  IF velocity > 0.5: GO LEFT
"""


@pytest_lsp.fixture(
    config=ClientServerConfig(server_command=[sys.executable, "-m", "rdrkit", "lsp", "--stdio"]),
    scope="module",
)
async def client(lsp_client: LanguageClient):
    result = await lsp_client.initialize_session(
        types.InitializeParams(capabilities=client_capabilities("visual-studio-code"))
    )
    assert result.server_info is not None and result.server_info.name == "rdrkit"
    yield
    await lsp_client.shutdown_session()


async def _open(client: LanguageClient, uri: str, text: str) -> list[types.Diagnostic]:
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            types.TextDocumentItem(uri=uri, language_id="rdr", version=1, text=text)
        )
    )
    await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    return list(client.diagnostics[uri])


async def test_diagnostics_on_open_and_as_you_type(client: LanguageClient, tmp_path: Path) -> None:
    uri = (tmp_path / "messy.rdr").as_uri()
    found = await _open(client, uri, MESSY)
    by_code = {d.code: d for d in found}
    unknown = by_code["RDR201"]  # unknown-feature, on the misspelt name, with its did-you-mean
    assert unknown.severity == types.DiagnosticSeverity.Error and unknown.source == "rdrkit"
    assert (unknown.range.start.line, unknown.range.start.character) == (2, 5)
    assert "did you mean 'velocity'" in unknown.message
    (redundant,) = await _open(client, (tmp_path / "redundant.rdr").as_uri(), REDUNDANT)
    assert redundant.code == "RDR104" and redundant.severity == types.DiagnosticSeverity.Warning
    assert "witness: position=-1, velocity=0" in redundant.message  # the case that shows it
    fixed = MESSY.replace("velocty", "velocity").replace("0.5", "0.05")
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=2),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text=fixed)],
        )
    )
    await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    assert "RDR201" not in {d.code for d in client.diagnostics[uri]}


async def test_formatting_is_fmt(client: LanguageClient, tmp_path: Path) -> None:
    uri = (tmp_path / "fmt.rdr").as_uri()
    text = MESSY.replace("velocty", "velocity")
    await _open(client, uri, text)
    edits = await client.text_document_formatting_async(
        types.DocumentFormattingParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            options=types.FormattingOptions(tab_size=2, insert_spaces=True),
        )
    )
    assert edits is not None and len(edits) == 1
    assert edits[0].new_text == format_kb(parse(text)) and edits[0].range.start == types.Position(0, 0)
    broken = (tmp_path / "broken.rdr").as_uri()
    await _open(client, broken, "IF velocity > : GO\n")
    assert not await client.text_document_formatting_async(
        types.DocumentFormattingParams(
            text_document=types.TextDocumentIdentifier(uri=broken),
            options=types.FormattingOptions(tab_size=2, insert_spaces=True),
        )
    )


async def test_code_actions_are_lint_fixes(client: LanguageClient, tmp_path: Path) -> None:
    uri = (tmp_path / "fix.rdr").as_uri()
    await _open(client, uri, MESSY)
    actions = await client.text_document_code_action_async(
        types.CodeActionParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            range=types.Range(types.Position(2, 0), types.Position(2, 10)),
            context=types.CodeActionContext(diagnostics=[]),
        )
    )
    assert actions
    rename = next(a for a in actions if a.diagnostics and a.diagnostics[0].code == "RDR201")
    (edit,) = rename.edit.changes[uri]
    assert edit.new_text == "velocity" and edit.range.start == types.Position(2, 5)


async def test_hover_on_a_rule_and_on_a_feature(client: LanguageClient, tmp_path: Path) -> None:
    uri = (tmp_path / "mc_full.rdr").as_uri()
    await _open(client, uri, MC_FULL)
    lines = MC_FULL.splitlines()
    rule = next(i for i, t in enumerate(lines) if "GO RIGHT" in t and t.lstrip().startswith("IF"))
    hover = await client.text_document_hover_async(
        types.HoverParams(types.TextDocumentIdentifier(uri=uri), types.Position(rule, 2))
    )
    assert hover is not None and "Cornerstone" in hover.contents.value
    assert "cornerstone case" in hover.contents.value  # how many of the KB's cornerstones it classifies
    column = lines[rule].index("velocity") + 2
    hover = await client.text_document_hover_async(
        types.HoverParams(types.TextDocumentIdentifier(uri=uri), types.Position(rule, column))
    )
    assert hover is not None and "**velocity**: number, range [-0.07, 0.07]" in hover.contents.value


async def test_completion_and_symbols(client: LanguageClient, tmp_path: Path) -> None:
    uri = (tmp_path / "complete.rdr").as_uri()
    text = "@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE\n  IF \n"
    await _open(client, uri, text)
    items = await client.text_document_completion_async(
        types.CompletionParams(types.TextDocumentIdentifier(uri=uri), types.Position(2, 5))
    )
    labels = {i.label for i in items.items}
    assert {"position", "velocity", "GO LEFT", "AND"} <= labels
    items = await client.text_document_completion_async(
        types.CompletionParams(types.TextDocumentIdentifier(uri=uri), types.Position(1, 10))
    )
    assert {i.label for i in items.items} == {"GO LEFT", "DO NOTHING", "GO RIGHT", "EXPLORE"}
    uri = (tmp_path / "outline.rdr").as_uri()
    await _open(client, uri, MC_FULL)
    symbols = await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(types.TextDocumentIdentifier(uri=uri))
    )
    root = next(s for s in symbols if s.name.startswith("IF"))
    assert root.detail == "root" and [c.detail for c in root.children] == ["TRUE child"]
    assert root.children[0].children[0].name == "IF velocity <= 0 : GO LEFT"
