"""A hostile client: never-opened documents, devices, FIFOs, bad params and broken framing.

The server must serve only opened documents (or bounded regular files), cap what it reads,
and answer every bad request with a JSON-RPC error, then keep serving.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest
import pytest_lsp
from lsprotocol import types
from pygls.exceptions import JsonRpcException
from pytest_lsp import ClientServerConfig, LanguageClient, client_capabilities

pytestmark = pytest.mark.asyncio(loop_scope="module")

SERVER = [sys.executable, "-m", "rdrkit", "lsp", "--stdio"]
TEXT = "@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE\n  IF velocity < 0: GO LEFT\n"


@pytest_lsp.fixture(config=ClientServerConfig(server_command=SERVER), scope="module")
async def client(lsp_client: LanguageClient):
    await lsp_client.initialize_session(
        types.InitializeParams(capabilities=client_capabilities("visual-studio-code"))
    )
    yield
    await lsp_client.shutdown_session()


def _symbols(uri: str) -> types.DocumentSymbolParams:
    return types.DocumentSymbolParams(text_document=types.TextDocumentIdentifier(uri=uri))


async def test_a_never_opened_device_is_an_error_not_a_read(client: LanguageClient) -> None:
    with pytest.raises(JsonRpcException) as caught:
        await client.text_document_document_symbol_async(_symbols("file:///dev/zero"))
    assert caught.value.code == -32602 and "not a regular file" in caught.value.message


async def test_hover_on_a_never_opened_fifo_is_an_error_not_a_hang(
    client: LanguageClient, tmp_path: Path
) -> None:
    fifo = tmp_path / "pipe.rdr"
    os.mkfifo(fifo)
    with pytest.raises(JsonRpcException) as caught:
        await client.text_document_hover_async(
            types.HoverParams(types.TextDocumentIdentifier(fifo.as_uri()), types.Position(0, 0))
        )
    assert caught.value.code == -32602


async def test_a_never_opened_regular_file_is_read_within_the_limit(
    client: LanguageClient, tmp_path: Path
) -> None:
    path = tmp_path / "disk.rdr"
    path.write_text(TEXT)
    symbols = await client.text_document_document_symbol_async(_symbols(path.as_uri()))
    assert symbols and any("GO LEFT" in s.name or "GO LEFT" in (s.detail or "") for s in _walk(symbols))


def _walk(symbols):
    for s in symbols:
        yield s
        yield from _walk(s.children or [])


async def test_a_non_file_uri_is_an_error(client: LanguageClient) -> None:
    with pytest.raises(JsonRpcException) as caught:
        await client.text_document_document_symbol_async(_symbols("untitled:Untitled-1"))
    assert caught.value.code == -32602 and "not an open document" in caught.value.message
