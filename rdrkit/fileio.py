"""Reading rule files as text (bounded), and writing any file atomically without losing anything.

``read_source`` turns a file's bytes into the text the parser reads: a UTF-8 byte-order mark
is dropped, CRLF becomes LF, and bytes that are not text (invalid UTF-8, a NUL, UTF-16) are a
located ``RdrSyntaxError``, not a crash. Only regular files are read (``/dev/zero``, a FIFO or
a folder is an ``InputRefused`` error before a byte is read), and at most ``max_input_bytes()``
of them: 64 MiB unless ``RDRKIT_MAX_INPUT_BYTES`` says otherwise (a number of bytes, with an
optional ``k``/``M``/``G`` suffix; ``0`` means no limit). Standard input is bounded the same way.

``write_atomic``/``write_atomic_bytes`` never leave a half-written file: they write a
temporary ``.NAME.<pid>.<random>.tmp`` beside the target, sync it, and rename it over the
target. The new file keeps the old one's owner, group and permission bits where the OS allows
(setuid and setgid are never carried over). A writer killed mid-write leaves its temporary
file; the next write into the same folder removes every such file whose writer is gone (it
holds an ``flock`` on it while it lives). A symbolic link is followed, not replaced. A file
with several hard links gets a new inode: the other names keep the old text.
"""

from __future__ import annotations

import contextlib
import os
import secrets
import stat
import sys
import time
from pathlib import Path
from typing import BinaryIO

from rdrkit.errors import RdrkitError, RdrSyntaxError, SourceLocation

__all__ = [
    "InputRefused",
    "max_input_bytes",
    "read_bytes",
    "read_source",
    "decode_source",
    "write_atomic",
    "write_atomic_bytes",
    "clean_stale_temporaries",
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
    if value < 0 or value != value:
        raise InputRefused("RDRKIT_MAX_INPUT_BYTES must be 0 (no limit) or more")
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


def read_bytes(path: str | os.PathLike[str]) -> bytes:
    """The bytes of the regular file ``path`` (``-``: standard input), within the size limit.

    ``InputRefused`` for a device, FIFO, socket or folder, or a file over the limit; OSError
    when it cannot be read.
    """
    limit = max_input_bytes()
    if str(path) == "-":
        return _read_bounded(sys.stdin.buffer, "<stdin>", limit)
    # O_NONBLOCK: opening a FIFO must not wait for a writer; the mode check refuses it anyway.
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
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
    """The text of the rule file at ``path``; OSError (``InputRefused`` too) when it cannot be read."""
    return decode_source(read_bytes(path), str(path))


def _lock(fd: int, blocking: bool) -> bool:
    try:
        import fcntl
    except ImportError:  # no flock here: stale files are recognised by age alone
        return True
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | (0 if blocking else fcntl.LOCK_NB))
        return True
    except OSError:
        return False


def _alive(rest: str) -> bool:
    """Whether the writer named in a temporary file's name (``<pid>.<random>.tmp``) still runs."""
    try:
        pid = int(rest.split(".", 1)[0])
    except ValueError:
        return True  # not one of ours by name: leave it to age
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True
    return True


def clean_stale_temporaries(target: str | os.PathLike[str], min_age: float = 2.0) -> int:
    """Remove ``.NAME.*.tmp`` files of writers that died (no lock held); returns how many.

    A live writer holds an ``flock`` on its file from just after creating it until it renames
    it; an empty file younger than ``min_age`` seconds whose writer (the pid in its name) still
    runs is left alone, as that writer may be between the two steps.
    """
    target = Path(target)
    removed = 0
    try:
        entries = list(os.scandir(target.parent))
    except OSError:
        return 0
    prefix = f".{target.name}."
    now = time.time()
    for entry in entries:
        if not (entry.name.startswith(prefix) and entry.name.endswith(".tmp")):
            continue
        try:
            st = entry.stat(follow_symlinks=False)
            # An empty, brand-new file may be a live writer's, between creating and locking it:
            # left alone while the process its name gives is alive.
            young = st.st_size == 0 and now - st.st_mtime < min_age
            if not entry.is_file(follow_symlinks=False) or (young and _alive(entry.name[len(prefix) :])):
                continue
            fd = os.open(entry.path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0))
        except OSError:
            continue
        try:
            if _lock(fd, blocking=False):
                os.unlink(entry.path)
                removed += 1
        except OSError:
            pass
        finally:
            os.close(fd)
    return removed


def _keep_owner_and_mode(fd: int, old: os.stat_result | None) -> None:
    if old is None:
        umask = os.umask(0)
        os.umask(umask)
        os.fchmod(fd, 0o666 & ~umask)
        return
    if hasattr(os, "fchown"):
        try:
            os.fchown(fd, old.st_uid, old.st_gid)
        except OSError:
            with contextlib.suppress(OSError):  # cannot give it away: keep the group, if ours
                os.fchown(fd, -1, old.st_gid)
    os.fchmod(fd, stat.S_IMODE(old.st_mode) & ~(stat.S_ISUID | stat.S_ISGID))


def write_atomic_bytes(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` so that readers see the old file or the new one, never a mix.

    See the module docstring for what is kept (owner, group, mode) and cleaned (temporary
    files of killed writers).
    """
    target = Path(os.path.realpath(path))
    try:
        old: os.stat_result | None = target.stat()
    except FileNotFoundError:
        old = None
    clean_stale_temporaries(target)
    tmp = target.parent / f".{target.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp"
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0), 0o600)
    try:
        _lock(fd, blocking=True)  # held until the process ends: a cleaner can tell we live
        with os.fdopen(fd, "wb", closefd=False) as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        _keep_owner_and_mode(fd, old)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
    finally:
        os.close(fd)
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


def write_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` (UTF-8, line ends as given) atomically; see ``write_atomic_bytes``."""
    write_atomic_bytes(path, text.encode("utf-8"))
