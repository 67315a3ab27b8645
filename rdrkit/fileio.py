"""Reading rule files as text (bounded), and writing any file atomically without losing anything.

``read_source`` turns a file's bytes into the text the parser reads: a UTF-8 byte-order mark
is dropped, CRLF becomes LF, and bytes that are not text (invalid UTF-8, a NUL, UTF-16) are a
located ``RdrSyntaxError``, not a crash. Only regular files are read (``/dev/zero``, a FIFO or
a folder is an ``InputRefused`` error before a byte is read), and at most ``max_input_bytes()``
of them: 64 MiB unless ``RDRKIT_MAX_INPUT_BYTES`` says otherwise (a number of bytes, with an
optional ``k``/``M``/``G`` suffix; ``0`` means no limit). Standard input is bounded the same way.

Writing is ``rdrkit.writer`` (the atomic writer, and the refusal of an output that is one
of a command's inputs); its names are re-exported here, so ``rdrkit.fileio`` is the one
module to import for files.
"""

from __future__ import annotations

import os
import stat
import sys
from typing import BinaryIO

from rdrkit.errors import RdrkitError, RdrSyntaxError, SourceLocation

__all__ = [
    "InputRefused",
    "max_input_bytes",
    "read_bytes",
    "read_source",
    "read_text",
    "decode_source",
    "write_atomic",
    "write_atomic_bytes",
    "clean_stale_temporaries",
    "OutputRefused",
    "refuse_overwriting_inputs",
]

_BOM = b"\xef\xbb\xbf"
DEFAULT_MAX_INPUT_BYTES = 64 * 1024 * 1024
_SUFFIXES = {"": 1, "k": 1024, "m": 1024**2, "g": 1024**3}


class InputRefused(RdrkitError, OSError):
    """An input rdrkit will not read: not a regular file, or larger than the size limit."""


def max_input_bytes() -> int | None:
    """The largest input read (None: no limit), from ``RDRKIT_MAX_INPUT_BYTES`` or 64 MiB."""
    raw = os.environ.get("RDRKIT_MAX_INPUT_BYTES", "").strip().lower().removesuffix("b")
    if not raw:
        return DEFAULT_MAX_INPUT_BYTES
    unit = raw[-1] if raw[-1] in _SUFFIXES and not raw[-1].isdigit() else ""
    try:
        value = float(raw[: len(raw) - len(unit)]) * _SUFFIXES[unit]
    except ValueError:
        raise InputRefused(
            f"RDRKIT_MAX_INPUT_BYTES={os.environ['RDRKIT_MAX_INPUT_BYTES']!r} is not a size "
            "(write bytes, e.g. 1000000, 500k, 64M or 0 for no limit)"
        ) from None
    if value < 0 or value != value or value == float("inf"):
        raise InputRefused(
            "RDRKIT_MAX_INPUT_BYTES must be a finite size, 0 (no limit) or more "
            f"(got {os.environ['RDRKIT_MAX_INPUT_BYTES']!r})"
        )
    return None if value == 0 else int(value)


def _too_big(name: str, limit: int) -> InputRefused:
    return InputRefused(
        f"{name}: larger than the input limit of {limit} bytes "
        "(set RDRKIT_MAX_INPUT_BYTES to raise it, 0 for no limit)"
    )


def _read_bounded(f: BinaryIO, name: str, limit: int | None) -> bytes:
    if limit is None:
        return f.read()
    data = f.read(limit + 1)
    if len(data) > limit:
        raise _too_big(name, limit)
    return data


def _inherited_pipe(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` names a descriptor this process was given (``/dev/fd/N``), not a FIFO on disk.

    ``rdrkit diff OLD <(rdrkit fmt - < OLD)``: the shell opened the pipe and started its
    writer. A named FIFO elsewhere may have no writer (read as an empty file) or block.
    """
    text = os.fspath(path)
    return text.startswith(("/dev/fd/", "/proc/self/fd/")) and text.rsplit("/", 1)[-1].isdigit()


def read_bytes(path: str | os.PathLike[str], *, pipes: bool = False, max_bytes: int | None = None) -> bytes:
    """The bytes of the regular file ``path`` (``-``: standard input), within the size limit.

    ``InputRefused`` for a device, FIFO, socket or folder, or a file over the limit; OSError
    when it cannot be read. With ``pipes``, a pipe the shell handed over as ``/dev/fd/N``
    (process substitution) is read too, within the same limit; a named FIFO never is.
    ``max_bytes`` replaces the limit for a file whose largest size the caller knows (the
    result store's chunks).
    """
    limit = max_input_bytes() if max_bytes is None else max_bytes
    if str(path) == "-":
        return _read_bounded(sys.stdin.buffer, "<stdin>", limit)
    # O_NONBLOCK: opening a FIFO must not wait for a writer; the mode check refuses it anyway.
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    try:
        st = os.fstat(fd)
        piped = pipes and stat.S_ISFIFO(st.st_mode) and _inherited_pipe(path)
        if not stat.S_ISREG(st.st_mode) and not piped:
            kind = "a folder" if stat.S_ISDIR(st.st_mode) else "not a regular file"
            raise InputRefused(f"{path}: {kind}; rdrkit reads regular files (or - for standard input)")
        if limit is not None and st.st_size > limit:
            raise _too_big(str(path), limit)
        if hasattr(os, "set_blocking"):
            os.set_blocking(fd, True)
        with os.fdopen(fd, "rb") as f:
            fd = -1
            return _read_bounded(f, str(path), limit)
    finally:
        if fd >= 0:
            os.close(fd)


def read_text(path: str | os.PathLike[str]) -> str:
    """A bounded regular file's UTF-8 text (a manifest, a config); undecodable bytes replaced."""
    return read_bytes(path).decode("utf-8", errors="replace")


def _located(data: bytes, pos: int, source: str, message: str, hint: str | None = None) -> RdrSyntaxError:
    line_start = data.rfind(b"\n", 0, pos) + 1
    line_end = data.find(b"\n", pos)
    raw = data[line_start : line_end if line_end >= 0 else len(data)]
    column = len(data[line_start:pos].decode("utf-8", errors="replace")) + 1
    text = raw.decode("utf-8", errors="replace").replace("\x00", "\ufffd").rstrip("\r")
    location = SourceLocation(source, data.count(b"\n", 0, pos) + 1, column, None, None)
    return RdrSyntaxError(message, location, text, hint)


def decode_source(data: bytes, source: str = "<bytes>", kind: str = "a .rdr file") -> str:
    """The text of a rule file's bytes (see the module docstring); LF line ends, no BOM.

    ``kind`` names the file in the messages (``a case file``).
    """
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise _located(
            data, 0, source, "this file is UTF-16 text; rdrkit reads UTF-8", hint="save the file as UTF-8"
        )
    if data.startswith(_BOM):
        data = data[len(_BOM) :]
    nul = data.find(b"\x00")
    if nul >= 0:
        raise _located(
            data,
            nul,
            source,
            f"the file contains a NUL byte; {kind} is text",
            hint=f"is this a binary file? {kind} is UTF-8 text",
        )
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:
        raise _located(
            data,
            err.start,
            source,
            f"invalid UTF-8: byte 0x{data[err.start]:02x} cannot start a character here",
            hint="save the file as UTF-8",
        ) from None
    if "\r" in text:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    return text


def read_source(path: str | os.PathLike[str]) -> str:
    """The text of the rule file at ``path``; OSError (``InputRefused`` too) when it cannot be read."""
    return decode_source(read_bytes(path), str(path))


# The writer, re-exported (imported last: it needs nothing of this module).
from rdrkit.writer import (  # noqa: E402
    OutputRefused,
    clean_stale_temporaries,
    refuse_overwriting_inputs,
    write_atomic,
    write_atomic_bytes,
)
