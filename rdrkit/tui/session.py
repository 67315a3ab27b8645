"""The knowledge base being taught: its file, the session's edits, undo/redo and outside edits.

Every change (a rule added, edited or deleted, an undo or a redo) is written to the file at
once (atomically, with provenance), so a crash or a kill loses nothing committed. The
file's SHA-256 is remembered after each read and write and compared before each write and
every second: a same-size edit that keeps the mtime (``cp -p``, rsync) is still an edit.
Every write goes through ``rdrkit.rewrite.write_verified``: the text must read back as the
session's tree, and the file must still have the hash the session last saw.
A save that finds the file changed refuses (``OutsideEditError``); one the OS refuses
(``SaveError``: a read-only file or folder) keeps the change in the session. Either way
the session then counts as unsaved, and the app offers to save it elsewhere.
"""

from __future__ import annotations

import hashlib
from collections.abc import Collection
from dataclasses import dataclass, replace
from datetime import UTC, datetime, timedelta
from pathlib import Path

from rdrkit.conditions import Condition, Truth
from rdrkit.engine import Insertion, add_rule, remove_leaf
from rdrkit.errors import RdrkitError
from rdrkit.kb import Case, Comments, KnowledgeBase, Node, Provenance
from rdrkit.multiple import MultiInsertion
from rdrkit.multiple import add_rule as add_multiple

__all__ = ["ACCEPTED_NOTE", "Change", "OutsideEditError", "SaveError", "TeachSession", "new_kb", "digest_of"]

#: The comment put on a rule whose author accepted that it changes stored cornerstones: the
#: lint rule ``cornerstone-not-excluded`` reads it as a suppression (docs/lint.md).
ACCEPTED_NOTE = " rdrkit: ignore[cornerstone-not-excluded] accepted: changes a stored cornerstone"


class OutsideEditError(RdrkitError, OSError):
    """The KB file changed on disk since the session last read or wrote it."""


class SaveError(RdrkitError, OSError):
    """The OS refused to write the KB file (permissions, a read-only or full disk)."""


@dataclass(frozen=True)
class Change:
    """One step of the undo history: the trees before and after, and what it was."""

    before: KnowledgeBase
    after: KnowledgeBase
    what: str
    path: str


def digest_of(path: Path) -> str | None:
    """The SHA-256 of the file's bytes, or None when it does not exist."""
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except FileNotFoundError:
        return None


def new_kb(env_id: str, *, multiple: bool = False) -> KnowledgeBase:
    """A new knowledge base for ``env_id``: the schema's header and ``IF TRUE: <no advice>``
    (``multiple``: a ``@kind multiple`` one, whose rules all give their conclusions)."""
    from rdrkit.envs.schemas import schema_for

    header = schema_for(env_id).header()
    if multiple:
        header = replace(header, kind="multiple")
    root = Node(
        Truth(True),
        header.no_advice_conclusion,
        provenance=Provenance(by="rdrkit teach", at=now_stamp(), note="new knowledge base"),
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


def now_stamp(taken: Collection[str] = ()) -> str:
    """The time now, to the millisecond (``2026-12-22T08:10:01.123Z``), moved on a millisecond
    at a time past any stamp in ``taken``: a rule's stamp is its anchor in the event log, and
    two rules added within one second (at 1-second resolution) could not be told apart."""
    at = datetime.now(UTC)
    while (text := at.isoformat(timespec="milliseconds").replace("+00:00", "Z")) in taken:
        at += timedelta(milliseconds=1)
    return text


class TeachSession:
    """The KB file and the session's edits to it (an ordinary object: it has state)."""

    def __init__(self, path: Path, kb: KnowledgeBase, *, user: str = "teacher", saved: bool = True) -> None:
        self.path = Path(path)
        self.kb = kb
        self.user = user
        self._undo: list[Change] = []
        self._redo: list[Change] = []
        self.digest = digest_of(self.path) if saved else None
        self.dirty = not saved
        self._mine: set[tuple[object, ...]] = set()  # _stamp of each rule this session added
        self._stamped: set[str] = set()  # each `at` this session gave, kept or undone: never reused
        self.save_error: str | None = None

    @classmethod
    def open(cls, path: Path, *, user: str = "teacher") -> TeachSession:
        from rdrkit.syntax import parse_file

        return cls(path, parse_file(path), user=user)

    @classmethod
    def create(
        cls, path: Path, env_id: str, *, user: str = "teacher", multiple: bool = False
    ) -> TeachSession:
        """A new KB for ``env_id`` at ``path`` (which must not exist), written at once."""
        session = cls(path, new_kb(env_id, multiple=multiple), user=user, saved=False)
        try:
            session.save(new_file=True)
        except SaveError:
            raise SaveError(session.save_error or f"cannot create {path}") from None  # nothing to keep yet
        return session

    # -- edits (each saved at once; the save's own error is raised after the edit) ----------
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
        parent: str = "",
    ) -> Insertion | MultiInsertion:
        """Add the rule and save (the engine's errors raised unchanged, before any change).

        In a ``@kind multiple`` tree the rule goes in as the last child of the rule at
        ``parent`` (``rdrkit.multiple.add_rule``: the rule that gave a wrong conclusion, to
        stop or replace it, or the root or a satisfied rule, to add a missing one); in a
        single-classification tree the engine places it and ``parent`` is not used."""
        taken = self._stamped | {
            n.provenance.at for _, n in self.kb.nodes() if n.provenance and n.provenance.at
        }
        prov = Provenance(by=by or f"user:{self.user}", at=now_stamp(taken), episode=episode, step=step)
        ins: Insertion | MultiInsertion
        if self.kb.header.multiple:
            ins = add_multiple(
                self.kb,
                case,
                condition,
                conclusion,
                parent=parent,
                provenance=prov,
                accept_cornerstone_change=accept_cornerstone_change,
            )
        else:
            ins = add_rule(
                self.kb,
                case,
                condition,
                conclusion,
                provenance=prov,
                accept_cornerstone_change=accept_cornerstone_change,
            )
        kb = ins.kb
        if accept_cornerstone_change:
            kb = kb.replace_node(ins.path, _accepted(kb.node_at(ins.path)))
        self._apply(Change(self.kb, kb, "add", ins.path))
        self._mine.add(_stamp(prov))
        self._stamped.add(prov.at or "")
        self.save()
        if isinstance(ins, MultiInsertion):
            return MultiInsertion(self.kb, ins.path, ins.changes)
        return Insertion(self.kb, ins.path, ins.classification)

    def edit_rule(
        self, path: str, condition: Condition, conclusion: str, *, accept_cornerstone_change: bool = False
    ) -> None:
        """Give the rule at ``path`` a new condition and conclusion (it must hold on its cornerstone)."""
        from rdrkit.conditions import evaluate

        node = self.kb.node_at(path)
        if node.cornerstone is not None and not evaluate(condition, node.cornerstone):
            raise RdrkitError("the new condition does not hold on the rule's own cornerstone case")
        prov = node.provenance or Provenance(by=f"user:{self.user}")
        note = f"edited by user:{self.user} at {now_stamp()}"
        new = replace(node, condition=condition, conclusion=conclusion, provenance=replace(prov, note=note))
        if accept_cornerstone_change:
            new = _accepted(new)
        self._apply(Change(self.kb, self.kb.replace_node(path, new), "edit", path))
        self.save()

    def delete_leaf(self, path: str) -> None:
        """Remove the rule at ``path`` (a leaf: no exceptions below it)."""
        if path == "":
            raise RdrkitError("the root rule cannot be deleted")
        self._apply(Change(self.kb, remove_leaf(self.kb, path), "delete", path))
        self.save()

    def _apply(self, change: Change) -> None:
        self._undo.append(change)
        self._redo.clear()
        self.kb = change.after
        self.dirty = True

    @property
    def can_undo(self) -> bool:
        return bool(self._undo)

    @property
    def committed(self) -> int:
        """How many rules this session added are in the tree now: counted by provenance, so
        an undo, a redo, a reload (an outside edit may keep them or drop them) and a replay
        all leave it right."""
        return sum(1 for _, node in self.kb.nodes() if _stamp(node.provenance) in self._mine)

    @property
    def can_redo(self) -> bool:
        return bool(self._redo)

    def undo(self) -> Change:
        """Take back the last change of this session and save; returns it."""
        if not self._undo:
            raise RdrkitError("nothing to undo: no change was made in this session")
        change = self._undo.pop()
        self._redo.append(change)
        self.kb = change.before
        self.dirty = True
        self.save()
        return change

    def redo(self) -> Change:
        """Make the last undone change again and save; returns it."""
        if not self._redo:
            raise RdrkitError("nothing to redo")
        change = self._redo.pop()
        self._undo.append(change)
        self.kb = change.after
        self.dirty = True
        self.save()
        return change

    # -- the file ---------------------------------------------------------------------
    def changed_on_disk(self) -> bool:
        """Whether the file's content differs from what the session last read or wrote."""
        return digest_of(self.path) != self.digest

    def save(self, *, new_file: bool = False, force: bool = False) -> None:
        """Write the KB atomically; refuses if the file changed outside (unless ``force``)."""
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
        self._write(self.path, text, None if new_file or force else self.digest)
        self.digest = digest_of(self.path)
        self.dirty = False
        self.save_error = None
        self.kb = _with_lines(self.kb, text, self.path)

    def _write(self, path: Path, text: str, digest: str | None = None) -> None:
        """Write through the verified writer: the text must read back as the session's tree,
        and (``digest``) the file must still be the one last read or written."""
        from rdrkit.rewrite import RewriteRefused, write_verified

        try:
            write_verified(path, text, expect=self.kb, expected_sha256=digest)
        except RewriteRefused as err:
            if digest is not None and self.changed_on_disk():
                raise OutsideEditError(
                    f"{self.path} was changed on disk by someone else; not overwriting it"
                ) from None
            self.save_error = f"the save of {path} was refused: {err}"
            raise SaveError(self.save_error + "; the change is kept in the session") from None
        except OSError as err:
            self.save_error = f"cannot write {path}: {err.strerror or err}"
            raise SaveError(
                self.save_error + "; the change is kept in the session (save it elsewhere)"
            ) from None

    def line_of(self, path: str) -> int | None:
        """The line the node at ``path`` stands on in the saved file (None if unknown)."""
        try:
            return self.kb.node_at(path).line
        except KeyError:
            return None

    def anchor_of(self, path: str) -> tuple[object, ...] | None:
        """A stable id of the rule at ``path``: who added it, when and where in training. Its
        line and even its path may change with later edits (an undo frees a path for another
        rule); this does not, and a reload that keeps the rule keeps it."""
        try:
            stamp = _stamp(self.kb.node_at(path).provenance)
        except KeyError:
            return None
        return stamp or None

    def line_of_rule(self, anchor: tuple[object, ...]) -> int | None:
        """The current line of the rule ``anchor_of`` named (None: it is no longer in the tree)."""
        for _, node in self.kb.nodes():
            if _stamp(node.provenance) == anchor:
                return node.line
        return None

    def copy_name(self) -> Path:
        """A name beside the file not taken yet (``KB.teach-1.rdr``)."""
        n = 1
        while True:
            candidate = self.path.with_name(f"{self.path.stem}.teach-{n}{self.path.suffix}")
            if not candidate.exists():
                return candidate
            n += 1

    def save_copy(self, target: Path | None = None) -> Path:
        """Write the session's KB to ``target`` (default: beside the file); returns it."""
        from rdrkit.syntax import format_kb

        target = self.copy_name() if target is None else Path(target)
        self._write(target, format_kb(self.kb))
        return target

    def save_as(self, target: Path) -> None:
        """Write the session's KB to ``target`` and go on teaching that file."""
        self.save_copy(target)
        self.path = Path(target)
        self.digest = digest_of(self.path)
        self.dirty = False
        self.save_error = None

    def reload(self) -> None:
        """Read the file again (the outside edit wins); the undo history is dropped."""
        from rdrkit.syntax import parse_file

        self.kb = parse_file(self.path)
        self.digest = digest_of(self.path)
        self._undo.clear()
        self._redo.clear()
        self.dirty = False


def _stamp(prov: Provenance | None) -> tuple[object, ...]:
    """Who added a rule, when and where in training: what an edit (which adds a note) keeps."""
    return () if prov is None else (prov.by, prov.at, prov.episode, prov.step)


def _accepted(node: Node) -> Node:
    """``node`` marked in the file as accepted to change a stored cornerstone's conclusion."""
    trailing = node.comments.trailing
    if trailing is not None and "cornerstone-not-excluded" in trailing:
        return node
    return replace(node, comments=Comments(node.comments.leading, ACCEPTED_NOTE, node.comments.blank_before))
