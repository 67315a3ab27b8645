"""The knowledge base being taught: its file, the rules committed, undo and outside edits.

Every committed rule is written to the file at once (atomically, with provenance), so a
crash or a kill loses nothing committed. The file's mtime, size and hash are remembered
after each read and write; a save that finds them changed refuses (``OutsideEditError``)
rather than overwrite someone else's edit, and the session then counts as unsaved.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

from rdrkit.conditions import Condition, Truth
from rdrkit.engine import Insertion, add_rule
from rdrkit.errors import RdrkitError
from rdrkit.kb import Case, KnowledgeBase, Node, Provenance

__all__ = ["FileStamp", "OutsideEditError", "TeachSession", "new_kb", "stamp_of"]


class OutsideEditError(RdrkitError, OSError):
    """The KB file changed on disk since the session last read or wrote it."""


@dataclass(frozen=True)
class FileStamp:
    """What the session knows of the file on disk: enough to notice any outside change."""

    mtime_ns: int
    size: int
    sha256: str


def stamp_of(path: Path) -> FileStamp | None:
    """The file's current stamp, or None when it does not exist."""
    try:
        data = path.read_bytes()
        st = path.stat()
    except FileNotFoundError:
        return None
    return FileStamp(st.st_mtime_ns, st.st_size, hashlib.sha256(data).hexdigest())


def new_kb(env_id: str) -> KnowledgeBase:
    """A new knowledge base for ``env_id``: the schema's header and ``IF TRUE : <no advice>``."""
    from rdrkit.envs.schemas import schema_for

    schema = schema_for(env_id)
    header = schema.header()
    root = Node(
        Truth(True),
        header.no_advice_conclusion,
        provenance=Provenance(by="rdrkit teach", at=_now(), note="new knowledge base"),
    )
    return KnowledgeBase(root=root, header=header)


def _with_lines(kb: KnowledgeBase, text: str, path: Path) -> KnowledgeBase:
    """The same tree read back from the text written, so every node knows its line."""
    from rdrkit.syntax import parse

    try:
        again = parse(text, source=str(path))
    except RdrkitError:
        return kb
    return again if again == kb else kb


def _now() -> str:
    return datetime.now(UTC).replace(microsecond=0).isoformat().replace("+00:00", "Z")


class TeachSession:
    """The KB file and the session's edits to it (an ordinary object: it has state)."""

    def __init__(self, path: Path, kb: KnowledgeBase, *, user: str = "teacher", saved: bool = True) -> None:
        self.path = Path(path)
        self.kb = kb
        self.user = user
        self._undo: list[tuple[KnowledgeBase, str]] = []  # (tree before, path of the rule added)
        self.stamp = stamp_of(self.path) if saved else None
        self.dirty = not saved
        self.committed = 0

    @classmethod
    def open(cls, path: Path, *, user: str = "teacher") -> TeachSession:
        from rdrkit.syntax import parse_file

        return cls(path, parse_file(path), user=user)

    @classmethod
    def create(cls, path: Path, env_id: str, *, user: str = "teacher") -> TeachSession:
        """A new KB for ``env_id`` at ``path`` (which must not exist), written at once."""
        session = cls(path, new_kb(env_id), user=user, saved=False)
        session.save(new_file=True)
        return session

    # -- edits ------------------------------------------------------------------------
    def add_rule(
        self,
        case: Case,
        condition: Condition,
        conclusion: str,
        *,
        episode: int | None = None,
        step: int | None = None,
        by: str | None = None,
        accept_cornerstone_change: bool = False,
    ) -> Insertion:
        """Add and save the rule (raises the engine's errors unchanged; saves even if not)."""
        prov = Provenance(by=by or f"user:{self.user}", at=_now(), episode=episode, step=step)
        ins = add_rule(
            self.kb,
            case,
            condition,
            conclusion,
            provenance=prov,
            accept_cornerstone_change=accept_cornerstone_change,
        )
        self._undo.append((self.kb, ins.path))
        self.kb = ins.kb
        self.committed += 1
        self.dirty = True
        self.save()
        return ins

    @property
    def can_undo(self) -> bool:
        return bool(self._undo)

    def undo(self) -> str:
        """Remove the last rule this session added and save; returns its path."""
        if not self._undo:
            raise RdrkitError("nothing to undo: no rule was added in this session")
        self.kb, path = self._undo.pop()
        self.committed -= 1
        self.dirty = True
        self.save()
        return path

    # -- the file ---------------------------------------------------------------------
    def changed_on_disk(self) -> bool:
        """Whether the file differs from what the session last read or wrote (mtime, then hash)."""
        if self.stamp is None:
            return self.path.exists()
        try:
            st = self.path.stat()
        except FileNotFoundError:
            return True
        if st.st_mtime_ns == self.stamp.mtime_ns and st.st_size == self.stamp.size:
            return False
        current = stamp_of(self.path)
        if current is not None and current.sha256 == self.stamp.sha256:
            self.stamp = current  # touched, not changed
            return False
        return True

    def save(self, *, new_file: bool = False, force: bool = False) -> None:
        """Write the KB atomically; refuses if the file changed outside (unless ``force``)."""
        from rdrkit.fileio import write_atomic
        from rdrkit.syntax import format_kb

        if not force:
            if new_file and self.path.exists():
                raise OutsideEditError(f"{self.path} appeared on disk meanwhile; not overwriting it")
            if not new_file and self.changed_on_disk():
                raise OutsideEditError(
                    f"{self.path} was changed on disk by someone else; your rules are kept in the "
                    "session but not written (reload, or save a copy)"
                )
        text = format_kb(self.kb)
        write_atomic(self.path, text)
        self.stamp = stamp_of(self.path)
        self.dirty = False
        self.kb = _with_lines(self.kb, text, self.path)

    def line_of(self, path: str) -> int | None:
        """The line the node at ``path`` stands on in the saved file (None if unknown)."""
        try:
            return self.kb.node_at(path).line
        except KeyError:
            return None

    def save_copy(self) -> Path:
        """Write the session's KB beside the file, under a name not taken; returns it."""
        from rdrkit.fileio import write_atomic
        from rdrkit.syntax import format_kb

        n = 1
        while True:
            candidate = self.path.with_name(f"{self.path.stem}.teach-{n}{self.path.suffix}")
            if not candidate.exists():
                break
            n += 1
        write_atomic(candidate, format_kb(self.kb))
        return candidate

    def reload(self) -> None:
        """Read the file again (the outside edit wins); the undo history is dropped."""
        from rdrkit.syntax import parse_file

        self.kb = parse_file(self.path)
        self.stamp = stamp_of(self.path)
        self._undo.clear()
        self.dirty = False
