"""Raw bytes on the language server's standard input: broken framing is answered, never fatal."""

from __future__ import annotations

import json
import queue
import subprocess
import sys
import threading
import time

import pytest

SERVER = [sys.executable, "-m", "rdrkit", "lsp", "--stdio"]


def _frame(payload: dict) -> bytes:
    body = json.dumps(payload).encode()
    return b"Content-Length: %d\r\n\r\n" % len(body) + body


def _responses(proc: subprocess.Popen) -> queue.Queue:
    """The server's responses (notifications left out), read by a thread as they come."""
    found: queue.Queue = queue.Queue()
    stream = proc.stdout
    assert stream is not None

    def read() -> None:
        while True:
            length = None
            while True:
                line = stream.readline()
                if not line:
                    return
                if line == b"\r\n":
                    break
                if line.lower().startswith(b"content-length:"):
                    length = int(line.split(b":")[1])
            message = json.loads(stream.read(length or 0))
            if "id" in message:
                found.put(message)

    threading.Thread(target=read, daemon=True).start()
    return found


def _read_messages(proc: subprocess.Popen, n: int, timeout: float = 30) -> list[dict]:
    """``n`` responses from the server (fails when they do not come within ``timeout`` seconds)."""
    found = _responses(proc)
    out: list[dict] = []
    deadline = time.monotonic() + timeout
    while len(out) < n:
        try:
            out.append(found.get(timeout=max(0.1, deadline - time.monotonic())))
        except queue.Empty:
            raise AssertionError(f"the server answered {len(out)} of {n} messages: {out}") from None
    return out


HOVER = {
    "jsonrpc": "2.0",
    "id": 7,
    "method": "textDocument/documentSymbol",
    "params": {"textDocument": {"uri": "file:///dev/null"}},
}


@pytest.mark.parametrize(
    "garbage, code",
    [
        (b"Content-Length: 99999999999\r\n\r\n{}", -32600),  # over the cap: not read, not fatal
        (
            b'Content-Length: abc\r\n\r\n{"jsonrpc": "2.0"}',
            -32600,
        ),  # not a number: the framing is found again
        (b"Content-Length: 5\r\n\r\n{oops", -32700),  # not JSON
        (_frame({"jsonrpc": "2.0", "id": 3, "method": "textDocument/hover", "params": 5}), -32602),
        (
            _frame(
                {"jsonrpc": "2.0", "id": 4, "method": "textDocument/hover", "params": {"textDocument": 3}}
            ),
            -32602,
        ),
        (_frame([1, 2, 3]), -32600),  # JSON, but not a JSON-RPC message
        (b"X" * 100_000 + b"\r\n", None),  # a header line far over the limit, then a message
    ],
    ids=["huge-length", "length-abc", "not-json", "params-5", "params-bad-uri", "not-an-object", "long-line"],
)
def test_malformed_framing_gets_an_error_and_the_server_keeps_answering(garbage, code):
    proc = subprocess.Popen(SERVER, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    try:
        assert proc.stdin is not None
        init = {"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"capabilities": {}}}
        proc.stdin.write(_frame(init))
        proc.stdin.write(garbage)
        proc.stdin.write(_frame(HOVER))
        proc.stdin.flush()
        messages = _read_messages(proc, 3 if code is not None else 2)
        assert messages[0]["id"] == 1 and "capabilities" in messages[0]["result"]
        if code is not None:
            assert messages[1]["error"]["code"] == code
        last = messages[-1]
        assert last["id"] == 7 and last["error"]["code"] == -32602  # /dev/null: answered, not read
        assert proc.poll() is None  # still alive
    finally:
        proc.kill()
        proc.wait()
