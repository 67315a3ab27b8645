"""The server's stdio loop: bounded message framing, and a JSON-RPC error for every bad message.

pygls's own loop reads a body of whatever ``Content-Length`` says (``99999999999`` kills the
server), skips a header it cannot parse without a word and then loses the framing (after
``Content-Length: abc`` it answers nothing again), and drops a request whose params do not
fit their type without answering it. This loop, used by ``rdrkit lsp``:

- reads header lines of at most ``MAX_HEADER_LINE`` bytes and bodies of at most
  ``message_cap()`` bytes (twice the input limit of ``rdrkit.fileio``, for JSON's escapes);
- answers a header it cannot use (no length, a length that is not a number, one over the
  cap) with a JSON-RPC error of id ``null``, and finds the next message by its
  ``Content-Length`` line, so the server keeps talking;
- answers a body that is not JSON with ``-32700`` (parse error), one that is not a JSON-RPC
  object with ``-32600`` (invalid request), and a request whose params do not fit with
  ``-32602`` (invalid params) and the request's id.
"""

from __future__ import annotations

import json
import logging
import re
import threading
from collections.abc import Awaitable, Callable
from typing import Any

from pygls.exceptions import JsonRpcException, JsonRpcInvalidRequest, JsonRpcParseError
from pygls.protocol import JsonRPCProtocol

__all__ = ["MAX_HEADER_LINE", "message_cap", "serve"]

MAX_HEADER_LINE = 8192
_LENGTH = re.compile(rb"Content-Length:[ \t]*([^\r\n]*)\r?\n\Z", re.IGNORECASE)
logger = logging.getLogger(__name__)


def message_cap() -> int:
    """The largest message body read: twice the input limit (64 MiB unless configured), plus 1 MiB."""
    from rdrkit.fileio import DEFAULT_MAX_INPUT_BYTES, max_input_bytes

    return 2 * (max_input_bytes() or DEFAULT_MAX_INPUT_BYTES) + (1 << 20)


def _error(protocol: JsonRPCProtocol, msg_id: Any, error: JsonRpcException) -> None:
    if msg_id is None:  # JSON-RPC: an error about no request in particular has "id": null
        body = {"jsonrpc": "2.0", "id": None, "error": {"code": error.code, "message": error.message}}
        protocol._send_data(body)
        return
    protocol._send_response(msg_id, None, error.to_response_error())


async def _headers(readline: Callable[[], Awaitable[bytes]], protocol: JsonRPCProtocol) -> int | None:
    """The body length of the next message whose headers are usable (None: end of input)."""
    length: int | None = None
    problem: str | None = None
    while True:
        line = await readline()
        if not line:
            return None
        if line in (b"\r\n", b"\n"):
            if problem is not None:
                _error(protocol, None, JsonRpcInvalidRequest(problem))
                problem = None
            elif length is not None:
                return length
            continue
        found = _LENGTH.search(line)  # at the end of a line: after a lost body, the framing is found again
        if found is None:
            continue  # another header (Content-Type), or bytes of a message that was refused
        value = found.group(1).strip()
        length, problem = None, None
        if not value.isdigit():
            problem = f"Content-Length {value.decode('ascii', 'replace')!r} is not a number of bytes"
        elif int(value) > message_cap():
            problem = f"a message of {int(value)} bytes is over the limit of {message_cap()} (RDRKIT_MAX_INPUT_BYTES)"
        else:
            length = int(value)


def _handle(protocol: JsonRPCProtocol, body: bytes) -> None:
    try:
        data = json.loads(body)
    except ValueError as exc:
        _error(protocol, None, JsonRpcParseError(f"the message is not JSON: {exc}"))
        return
    if not isinstance(data, dict) or data.get("jsonrpc") != JsonRPCProtocol.VERSION:
        _error(protocol, data.get("id") if isinstance(data, dict) else None, JsonRpcInvalidRequest())
        return
    request = "method" in data and "id" in data
    try:
        message = protocol.structure_message(data)
    except JsonRpcException as exc:
        if request or "method" not in data:
            _error(protocol, data.get("id"), exc)
        else:
            logger.warning("a notification with invalid params was ignored: %s", data.get("method"))
        return
    try:
        protocol.handle_message(message)
    except Exception:  # a bug of ours must not take the editor's server down
        logger.exception("unable to handle message")
        if request:
            from pygls.exceptions import JsonRpcInternalError

            _error(protocol, data.get("id"), JsonRpcInternalError("rdrkit: internal error"))


async def serve(
    stop_event: threading.Event,
    readline: Callable[[], Awaitable[bytes]],
    read: Callable[[int], Awaitable[bytes]],
    protocol: JsonRPCProtocol,
) -> None:
    """Read and handle messages until the input ends or ``stop_event`` is set."""
    while not stop_event.is_set():
        length = await _headers(readline, protocol)
        if length is None:
            return
        body = await read(length) if length else b""
        if len(body) < length:
            return  # the input ended inside a body
        _handle(protocol, body)
