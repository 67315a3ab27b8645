"""The ``rdrkit lsp`` language server: pygls wiring over ``rdrkit.lsp.analysis``/``language``.

Diagnostics are lint's findings (code, severity, the witness case and the help in the
message), published when a document opens and, a moment after the typing stops, when it
changes. Formatting is ``rdrkit fmt``'s; code actions are lint's fixes (one quick fix per
finding, and "fix all" with the safe ones, checked as ``rdrkit lint --fix`` checks them).
Positions are converted between rdrkit's character columns and the client's units (UTF-16
unless it negotiates otherwise) by pygls's position codec.
"""

from __future__ import annotations

import asyncio
from typing import BinaryIO

from lsprotocol import types
from pygls.lsp.server import LanguageServer
from pygls.workspace import TextDocument

from rdrkit.lint.context import LintSchema
from rdrkit.lint.finding import Edit, Finding, Fix
from rdrkit.lsp import language
from rdrkit.lsp.analysis import Analysis, analyse, fix_all, fixes_touching, formatted

__all__ = ["RdrLanguageServer", "make_server", "DEBOUNCE"]

#: Seconds of quiet after a change before the document is linted again.
DEBOUNCE = 0.15

_SEVERITY = {
    "error": types.DiagnosticSeverity.Error,
    "warning": types.DiagnosticSeverity.Warning,
    "info": types.DiagnosticSeverity.Information,
}
_KIND = {
    "feature": types.CompletionItemKind.Field,
    "conclusion": types.CompletionItemKind.EnumMember,
    "keyword": types.CompletionItemKind.Keyword,
    "value": types.CompletionItemKind.Value,
}
_SYMBOL = {
    "rule": types.SymbolKind.Class,
    "header": types.SymbolKind.Namespace,
    "feature": types.SymbolKind.Field,
    "conclusion": types.SymbolKind.EnumMember,
}


class RdrLanguageServer(LanguageServer):
    """A pygls server that keeps each open document's analysis for its current version."""

    def __init__(self, version: str) -> None:
        super().__init__("rdrkit", version)
        self._analyses: dict[str, tuple[int | None, str, Analysis]] = {}
        self._pending: dict[str, asyncio.TimerHandle] = {}

    def start_io(self, stdin: BinaryIO | None = None, stdout: BinaryIO | None = None) -> None:
        """Serve over stdio with rdrkit's bounded framing (``rdrkit.lsp.transport``)."""
        import sys
        import threading

        from pygls.io_ import StdoutWriter

        from rdrkit.lsp.transport import MAX_HEADER_LINE, serve

        source = stdin or sys.stdin.buffer
        stop = self._stop_event = threading.Event()
        self.protocol.set_writer(StdoutWriter(stdout or sys.stdout.buffer))

        async def main() -> None:
            loop = asyncio.get_running_loop()

            def readline() -> asyncio.Future[bytes]:
                return loop.run_in_executor(self.thread_pool, source.readline, MAX_HEADER_LINE)

            def read(n: int) -> asyncio.Future[bytes]:
                return loop.run_in_executor(self.thread_pool, source.read, n)

            await serve(stop, readline, read, self.protocol)

        try:
            asyncio.run(main())
        except (BrokenPipeError, KeyboardInterrupt, SystemExit):
            pass
        finally:
            self.shutdown()

    def document(self, uri: str) -> TextDocument:
        """An opened document, or a bounded regular file on disk; else a JSON-RPC invalid-params error.

        pygls would read a never-opened document from disk whole (``file:///dev/zero``) or
        block on a FIFO; rdrkit reads only what ``rdrkit.fileio`` reads.
        """
        from urllib.parse import unquote

        from pygls.exceptions import JsonRpcInvalidParams
        from pygls.uris import to_fs_path

        from rdrkit.errors import RdrkitError
        from rdrkit.fileio import read_source

        opened = self.workspace.text_documents.get(unquote(uri))
        if opened is not None:
            return opened
        path = to_fs_path(uri) if uri.startswith("file:") else None
        if path is None:
            raise JsonRpcInvalidParams(f"{uri} is not an open document (open it first)")
        try:
            text = read_source(path)
        except (OSError, RdrkitError) as exc:
            raise JsonRpcInvalidParams(f"{uri} is not open and cannot be read: {exc}") from None
        return TextDocument(uri, source=text, position_codec=self.workspace.position_codec)

    def analysis(self, uri: str) -> tuple[TextDocument, Analysis]:
        doc = self.document(uri)
        cached = self._analyses.get(uri)
        if cached is None or cached[0] != doc.version or cached[1] != doc.source:
            try:
                found = analyse(doc.source, doc.path or uri)
            except Exception as exc:  # a bug of ours must not take the editor's server down
                from rdrkit.syntax import source_lines

                self.window_log_message(
                    types.LogMessageParams(types.MessageType.Error, f"rdrkit: internal error: {exc!r}")
                )
                found = Analysis(
                    doc.source, doc.path or uri, None, [], LintSchema(), None, source_lines(doc.source)
                )
            cached = (doc.version, doc.source, found)
            self._analyses[uri] = cached
        return doc, cached[2]

    def publish(self, uri: str) -> None:
        from pygls.exceptions import JsonRpcException

        self._pending.pop(uri, None)
        try:
            doc, found = self.analysis(uri)
        except JsonRpcException as exc:  # a notification for a document it cannot serve: no answer is due
            self.window_log_message(types.LogMessageParams(types.MessageType.Warning, f"rdrkit: {exc}"))
            return
        diagnostics = [_diagnostic(doc, f) for f in found.findings]
        self.text_document_publish_diagnostics(
            types.PublishDiagnosticsParams(uri=uri, diagnostics=diagnostics, version=doc.version)
        )

    def publish_later(self, uri: str) -> None:
        if uri in self._pending:
            self._pending.pop(uri).cancel()
        self._pending[uri] = asyncio.get_running_loop().call_later(DEBOUNCE, self.publish, uri)

    def forget(self, uri: str) -> None:
        if uri in self._pending:
            self._pending.pop(uri).cancel()
        self._analyses.pop(uri, None)
        self.text_document_publish_diagnostics(types.PublishDiagnosticsParams(uri=uri, diagnostics=[]))


def _range(doc: TextDocument, line: int, column: int, end_line: int, end_column: int) -> types.Range:
    """rdrkit's 1-based character span as the client's range."""
    codec, lines = doc.position_codec, doc.lines
    start = types.Position(line=max(line - 1, 0), character=max(column - 1, 0))
    end = types.Position(line=max(end_line - 1, 0), character=max(end_column - 1, 0))
    return types.Range(
        codec.position_to_client_units(lines, start), codec.position_to_client_units(lines, end)
    )


def _whole(doc: TextDocument) -> types.Range:
    lines = doc.lines
    if not lines:
        end = types.Position(line=0, character=0)
    elif lines[-1].endswith("\n"):
        end = types.Position(line=len(lines), character=0)
    else:
        end = types.Position(line=len(lines) - 1, character=doc.position_codec.client_num_units(lines[-1]))
    return types.Range(types.Position(line=0, character=0), end)


def _position(doc: TextDocument, position: types.Position) -> tuple[int, int]:
    """The client's position as rdrkit's (line, column), both 1-based."""
    p = doc.position_codec.position_from_client_units(doc.lines, position)
    return p.line + 1, p.character + 1


def _diagnostic(doc: TextDocument, f: Finding) -> types.Diagnostic:
    from rdrkit.syntax import format_case

    message = [f.message]
    if f.witness is not None:
        message.append(f"witness: {format_case(f.witness) or '(any case)'}")
    message.extend(f"note: {n}" for n in f.notes)
    if f.help:
        message.append(f"help: {f.help}")
    return types.Diagnostic(
        range=_range(doc, f.line, f.column, f.end_line, f.end_column),
        message="\n".join(message),
        severity=_SEVERITY.get(f.severity, types.DiagnosticSeverity.Information),
        code=f.code,
        source="rdrkit",
    )


def _text_edit(doc: TextDocument, e: Edit) -> types.TextEdit:
    return types.TextEdit(
        range=_range(doc, e.line, e.column, e.end_line, e.end_column), new_text=e.replacement
    )


def _quick_fix(doc: TextDocument, f: Finding, fix: Fix) -> types.CodeAction:
    title = f"{fix.description} ({f.code})" + ("" if fix.safe else " [unsafe: check the result]")
    return types.CodeAction(
        title=title,
        kind=types.CodeActionKind.QuickFix,
        diagnostics=[_diagnostic(doc, f)],
        is_preferred=fix.safe,
        edit=types.WorkspaceEdit(changes={doc.uri: [_text_edit(doc, e) for e in fix.edits]}),
    )


def make_server() -> RdrLanguageServer:
    """The server with its features registered (``start_io()`` runs it over stdio)."""
    from rdrkit.cli import version

    server = RdrLanguageServer(version())

    @server.feature(types.TEXT_DOCUMENT_DID_OPEN)
    def did_open(ls: RdrLanguageServer, params: types.DidOpenTextDocumentParams) -> None:
        ls.publish(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
    def did_change(ls: RdrLanguageServer, params: types.DidChangeTextDocumentParams) -> None:
        ls.publish_later(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_SAVE)
    def did_save(ls: RdrLanguageServer, params: types.DidSaveTextDocumentParams) -> None:
        ls.publish(params.text_document.uri)  # a pyproject's settings may apply now

    @server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
    def did_close(ls: RdrLanguageServer, params: types.DidCloseTextDocumentParams) -> None:
        ls.forget(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_FORMATTING)
    def formatting(
        ls: RdrLanguageServer, params: types.DocumentFormattingParams
    ) -> list[types.TextEdit] | None:
        doc, found = ls.analysis(params.text_document.uri)
        text = formatted(found.text, found.file)
        if text is None or text == found.text:
            return None if text is None else []
        return [types.TextEdit(range=_whole(doc), new_text=text)]

    @server.feature(
        types.TEXT_DOCUMENT_CODE_ACTION,
        types.CodeActionOptions(
            code_action_kinds=[types.CodeActionKind.QuickFix, types.CodeActionKind.SourceFixAll]
        ),
    )
    def code_action(ls: RdrLanguageServer, params: types.CodeActionParams) -> list[types.CodeAction]:
        doc, found = ls.analysis(params.text_document.uri)
        only = params.context.only
        start, _ = _position(doc, params.range.start)
        end, _ = _position(doc, params.range.end)
        actions: list[types.CodeAction] = []
        if not only or types.CodeActionKind.QuickFix in only:
            actions += [_quick_fix(doc, f, fix) for f, fix in fixes_touching(found, start, end)]
        if not only or any(str(k).startswith("source") for k in only):
            fixed = fix_all(found)
            if fixed is not None:
                text, n = fixed
                actions.append(
                    types.CodeAction(
                        title=f"Apply rdrkit's safe fixes ({n})",
                        kind=types.CodeActionKind.SourceFixAll,
                        edit=types.WorkspaceEdit(
                            changes={doc.uri: [types.TextEdit(range=_whole(doc), new_text=text)]}
                        ),
                    )
                )
        return actions

    @server.feature(types.TEXT_DOCUMENT_HOVER)
    def hover(ls: RdrLanguageServer, params: types.HoverParams) -> types.Hover | None:
        doc, found = ls.analysis(params.text_document.uri)
        text = language.hover(found, *_position(doc, params.position))
        if text is None:
            return None
        return types.Hover(contents=types.MarkupContent(kind=types.MarkupKind.Markdown, value=text))

    @server.feature(types.TEXT_DOCUMENT_COMPLETION, types.CompletionOptions(trigger_characters=[":"]))
    def completion(ls: RdrLanguageServer, params: types.CompletionParams) -> types.CompletionList:
        doc, found = ls.analysis(params.text_document.uri)
        items = [
            types.CompletionItem(label=c.label, kind=_KIND[c.kind], detail=c.detail or None)
            for c in language.completions(found, *_position(doc, params.position))
        ]
        return types.CompletionList(is_incomplete=False, items=items)

    @server.feature(types.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
    def document_symbol(
        ls: RdrLanguageServer, params: types.DocumentSymbolParams
    ) -> list[types.DocumentSymbol]:
        doc, found = ls.analysis(params.text_document.uri)
        return _symbols(doc, language.symbols(found))

    return server


def _symbols(doc: TextDocument, syms: list[language.Symbol]) -> list[types.DocumentSymbol]:
    # Without recursion (the nesting is bounded by language.MAX_NESTING, the walk need not be).
    out: list[types.DocumentSymbol] = []
    stack: list[tuple[language.Symbol, list[types.DocumentSymbol]]] = [(s, out) for s in reversed(syms)]
    while stack:
        sym, into = stack.pop()
        r = _range(doc, sym.line, sym.column, sym.end_line, sym.end_column)
        made = types.DocumentSymbol(
            name=sym.name,
            kind=_SYMBOL[sym.kind],
            range=r,
            selection_range=r,
            detail=sym.detail or None,
            children=[],
        )
        into.append(made)
        stack.extend((c, made.children) for c in reversed(sym.children))  # type: ignore[misc]  # children=[] above: a list, not None
    return out
