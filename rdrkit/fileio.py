"""Reading rule files as text, and writing any file atomically.

``read_source`` turns a file's bytes into the text the parser reads: a UTF-8 byte-order mark
is dropped, CRLF becomes LF, and bytes that are not text (invalid UTF-8, a NUL, UTF-16) are a
located ``RdrSyntaxError``, not a crash. ``write_atomic`` never leaves a half-written file:
it writes a temporary file beside the target, syncs it, and renames it over the target.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from rdrkit.errors import RdrSyntaxError, SourceLocation

__all__ = ["read_source", "decode_source", "write_atomic"]

_BOM = b"\xef\xbb\xbf"


def _located(data: bytes, pos: int, source: str, message: str, hint: str | None = None) -> RdrSyntaxError:
    line_start = data.rfind(b"\n", 0, pos) + 1
    line_end = data.find(b"\n", pos)
    raw = data[line_start : line_end if line_end >= 0 else len(data)]
    column = len(data[line_start:pos].decode("utf-8", errors="replace")) + 1
    text = raw.decode("utf-8", errors="replace").replace("\x00", "\ufffd").rstrip("\r")
    location = SourceLocation(source, data.count(b"\n", 0, pos) + 1, column, None, None)
    return RdrSyntaxError(message, location, text, hint)


def decode_source(data: bytes, source: str = "<bytes>") -> str:
    """The text of a rule file's bytes (see the module docstring); LF line ends, no BOM."""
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
            "the file contains a NUL byte; a .rdr file is text",
            hint="is this a binary file? rule files are UTF-8 text",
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
    """The text of the rule file at ``path``; OSError when it cannot be read."""
    with open(path, "rb") as f:
        data = f.read()
    return decode_source(data, str(path))


def write_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` (UTF-8, as given) to ``path`` so that readers see the old or the new file.

    The temporary file lives in the target's directory (a rename is atomic only within one
    file system), is synced before the rename, and gets the old file's permission bits (a new
    file gets the usual ones for the umask). A symbolic link is followed, not replaced.
    """
    target = Path(os.path.realpath(path))
    try:
        mode = target.stat().st_mode & 0o7777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, target)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    try:  # make the rename itself durable; not every platform can open a directory
        dir_fd = os.open(target.parent, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dir_fd)
    except OSError:
        pass
    finally:
        os.close(dir_fd)
