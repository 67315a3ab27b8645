"""The one atomic writer, and the refusal of an output that is one of a command's inputs.

``write_atomic``/``write_atomic_bytes`` never leave a half-written file: they write a
temporary ``.NAME.<pid>.<8 hex>.tmp`` beside the target, sync it, and rename it over the
target. The new file keeps the old one's owner, group and permission bits where the OS allows
(setuid and setgid are never carried over). A target nobody may write (``chmod 444``) is
refused with ``PermissionError``, as the OS refuses an immutable one (``chattr +i``): the
rename would replace it although its mode says no. A writer killed mid-write leaves its
temporary file; the next write into the same folder removes every file of exactly that
pattern whose writer is gone (a live writer holds an ``flock`` on it), and nothing else. A
symbolic link is followed, not replaced. A file with several hard links gets a new inode: the
other names keep the old text. An error names the file it was writing (a full disk too).

``refuse_overwriting_inputs(output, inputs)`` is the check every command with an output
option runs before it reads anything: an output that is the same file as one of the inputs
(same device and inode, so through symbolic and hard links) is an ``OutputRefused`` error.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import secrets
import stat
import time
from collections.abc import Iterable
from pathlib import Path

from rdrkit.errors import RdrkitError

__all__ = [
    "OutputRefused",
    "refuse_overwriting_inputs",
    "write_atomic",
    "write_atomic_bytes",
    "clean_stale_temporaries",
    "clean_stale_folder",
]

Pathish = str | os.PathLike[str]


class OutputRefused(RdrkitError, ValueError):
    """An output that would overwrite one of the command's own inputs; nothing was written."""


def _identity(path: Pathish) -> tuple[int, int] | None:
    try:
        st = os.stat(path)  # follows symbolic links: a link to an input is that input
    except (OSError, ValueError):
        return None
    return st.st_dev, st.st_ino


def refuse_overwriting_inputs(
    output: Pathish | None, inputs: Iterable[Pathish | None], option: str = "--output"
) -> None:
    """``OutputRefused`` when ``output`` is the same file as one of ``inputs`` (``-`` and None skipped)."""
    if output is None or str(output) == "-":
        return
    out = _identity(output)
    for given in inputs:
        if given is None or str(given) == "-":
            continue
        same = out is not None and out == _identity(given)
        if same or (out is None and os.path.realpath(output) == os.path.realpath(given)):
            raise OutputRefused(
                f"{option} {output} is {given}, one of this command's inputs: "
                "writing it would destroy the input; choose another file"
            )


def _lock(fd: int, blocking: bool) -> bool:
    try:
        import fcntl
    except ImportError:  # no flock: no lock can prove a writer dead, so nothing is removed
        return False
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | (0 if blocking else fcntl.LOCK_NB))
        return True
    except OSError:
        return False


def _alive(pid: int) -> bool:
    """Whether the writer ``pid`` (from a temporary file's name) still runs."""
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True
    return True


def _temporary_pattern(name: str | None) -> re.Pattern[str]:
    stem = re.escape(f".{name}.") if name is not None else r"\..+\."
    return re.compile(stem + r"(\d+)\.[0-9a-f]{8}\.tmp")


def clean_stale_temporaries(target: Pathish, min_age: float = 2.0) -> int:
    """Remove this writer's ``.NAME.<pid>.<8 hex>.tmp`` files whose writer died; returns how many.

    A live writer holds an ``flock`` on its file from just after creating it until it renames
    it; an empty file younger than ``min_age`` seconds whose writer (the pid in its name) still
    runs is left alone, as that writer may be between the two steps. A file of another name
    (``.kb.rdr.notes.tmp``, an editor's) is never touched.
    """
    target = Path(target)
    return _clean(target.parent, _temporary_pattern(target.name), min_age)


def clean_stale_folder(folder: Pathish, min_age: float = 2.0) -> int:
    """``clean_stale_temporaries`` for the writer's temporary files of every name in ``folder``.

    For a folder whose files a killed run left half-written under names a resume may not
    write again (the result store's chunks).
    """
    return _clean(Path(folder), _temporary_pattern(None), min_age)


def _clean(folder: Path, ours: re.Pattern[str], min_age: float) -> int:
    removed = 0
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return 0
    now = time.time()
    for entry in entries:
        match = ours.fullmatch(entry.name)
        if match is None:
            continue
        try:
            st = entry.stat(follow_symlinks=False)
            young = st.st_size == 0 and now - st.st_mtime < min_age
            if not entry.is_file(follow_symlinks=False) or (young and _alive(int(match.group(1)))):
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


def _refuse_read_only(target: Path, old: os.stat_result) -> None:
    # os.access is true for root whatever the mode: no write bit at all is read-only for everyone.
    if stat.S_IMODE(old.st_mode) & 0o222 == 0 or not os.access(target, os.W_OK):
        raise PermissionError(
            errno.EACCES,
            "the file is read-only; rdrkit does not replace it (make it writable to save)",
            str(target),
        )


def _write(target: Path, data: bytes, old: os.stat_result | None) -> None:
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


def write_atomic_bytes(path: Pathish, data: bytes) -> None:
    """Write ``data`` to ``path`` so that readers see the old file or the new one, never a mix.

    See the module docstring for what is kept (owner, group, mode), refused (a read-only
    target) and cleaned (temporary files of killed writers).
    """
    target = Path(os.path.realpath(path))
    try:
        old: os.stat_result | None = target.stat()
    except FileNotFoundError:
        old = None
    try:
        if old is not None:
            _refuse_read_only(target, old)
        clean_stale_temporaries(target)
        _write(target, data, old)
    except OSError as exc:
        if exc.filename is None:  # a full disk or a failed sync: say which file
            raise type(exc)(exc.errno, exc.strerror or str(exc), str(path)) from exc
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


def write_atomic(path: Pathish, text: str) -> None:
    """Write ``text`` (UTF-8, line ends as given) atomically; see ``write_atomic_bytes``."""
    write_atomic_bytes(path, text.encode("utf-8"))
