"""The canonical line shapes the fast path reads (rdrkit.syntax.canonical): their patterns,
made from the grammar's terminals, and the record of a rule whose body is still being read.
"""

from __future__ import annotations

import re
from dataclasses import replace
from functools import cache

from rdrkit.conditions import Condition
from rdrkit.kb import Case, Comments, Node, Provenance
from rdrkit.span import Span
from rdrkit.syntax import terminals
from rdrkit.syntax.lexer import possessive

__all__ = ["Bail", "Patterns", "patterns", "OpenRule", "ATOMS", "ATOM_GROUPS", "PAIRS"]

# Groups per atom in the line pattern: left, op, right, member, bare, truth (then its connective).
ATOM_GROUPS = 6
# How many atoms a condition, and pairs a cornerstone, may have to be read from the line
# pattern's own groups; longer ones are read by ``Patterns.rule`` and the transformer's reader.
ATOMS = 3
PAIRS = 4
_NO_COMMENTS = Comments()


class Bail(Exception):
    """The text is not (certainly) in the canonical shapes: the full parser must read it."""


class Patterns:
    """The regular expressions of the canonical lines.

    Each piece is the grammar's own terminal (``NAME``, ``COMPARISON``'s parts,
    ``CONCLUSION``, ``CORNERSTONE_LINE`` ...), with the lookaheads that make the lexer end a
    token where it does; between pieces only the spaces and tabs the lexer skips.
    ``group[name]`` is where a named part is in a match's ``groups()``.
    """

    def __init__(self) -> None:
        t = terminals.regexp
        name, number, op = possessive(t("NAME")), t("NUMBER"), t("COMPARE_OP")
        operand = f"(?:{number}|{name})"
        # weather in {rain, snow}: MEMBER's parts (the whole set is one group; canonical.py
        # reads its items with ``Patterns.member``).
        member = rf"{name}[ \t]+{t('IN_OP')}[ \t]*\{{[ \t]*{operand}(?:[ \t]*,[ \t]*{operand})*+[ \t]*\}}"

        def atom(k: str) -> str:  # k: the atom's number, or "" for no groups
            def g(part: str) -> str:
                return f"(?P<{part}{k}>" if k else "(?:"

            return (
                rf"(?:{g('left')}{operand})[ \t]*{g('op')}{op})[ \t]*{g('right')}{operand})(?![A-Za-z0-9_.-])"
                rf"|{g('member')}{member})"
                rf"|{g('bare')}{name})(?![A-Za-z0-9_.-])|{g('truth')}TRUE|FALSE)(?![A-Za-z0-9_-]))"
            )

        colon = r"(?:[ \t]*:[ \t]*|[ \t]+)"
        conclusion = possessive(t("CONCLUSION"))
        rest = r"[ \t]*(?:#(?P<comment>[^\n]*))?\n"  # the end of a line: a comment or nothing
        atoms = atom(str(ATOMS))
        for k in range(ATOMS - 1, 0, -1):
            atoms = rf"{atom(str(k))}(?:[ \t]+(?P<joint{k}>AND|OR)[ \t]+{atoms})?"
        # A cornerstone of up to PAIRS pairs (CORNERSTONE_LINE's CASE_PAIRs), and the canonical
        # @added line (the keys in the formatter's order, no quoted value).
        value = rf"(?:{number}|false|true)(?![A-Za-z0-9_.-])"
        pairs = rf"(?P<name{PAIRS}>{name})[ \t]*=[ \t]*(?P<value{PAIRS}>{value})"
        for k in range(PAIRS - 1, 0, -1):
            pairs = rf"(?P<name{k}>{name})[ \t]*=[ \t]*(?P<value{k}>{value})(?:[ \t]*,[ \t]*{pairs})?"
        bare = r'[^\s"#=]+'
        added = (
            rf"@added[ \t]+by=(?P<by>{bare})(?:[ \t]+at=(?P<at>{bare}))?(?:[ \t]+episode=(?P<episode>[0-9]+))?"
            rf"(?:[ \t]+step=(?P<step>[0-9]+))?(?:[ \t]+note=(?P<note>{bare}))?(?![^\s#])"
        )
        # A rule of up to ATOMS atoms, a metadata line, a placeholder, or nothing; then the
        # line's end. One match a line.
        self.line = re.compile(
            rf"(?P<indent> *)(?:IF[ \t]+{atoms}{colon}(?P<conclusion>{conclusion})"
            rf"|@cornerstone[ \t]+{pairs}(?![^\s#])|(?P<cornerstone>{possessive(t('CORNERSTONE_LINE'))})"
            rf"|{added}|(?P<added>{possessive(t('PROVENANCE_LINE'))})"
            rf"|(?P<no_true>{t('NO_TRUE_NODE')})|(?P<no_false>{t('NO_FALSE_NODE')})|){rest}"
        )
        self.group = {key: number - 1 for key, number in self.line.groupindex.items()}
        # A rule line of any number of atoms (groups: indentation, condition, conclusion,
        # comment), and the pieces its condition is read with.
        # (No group inside the repeat: Python 3.11's re can fail on groups in a possessive one.)
        any_atoms = rf"(?:{atom('')}[ \t]+(?:AND|OR)[ \t]+)*+{atom('')}"
        self.rule = re.compile(rf"( *)IF[ \t]+({any_atoms}){colon}({conclusion}){rest}")
        self.atom = re.compile(atom("1"))
        self.member = re.compile(rf"({name})[ \t]+(not[ \t]+)?in[ \t]*\{{[ \t]*")
        self.item = re.compile(rf"({number}|{name})[ \t]*([,}}])[ \t]*")
        self.joint = re.compile(r"[ \t]+(AND|OR)[ \t]+")
        self.rest = re.compile(rest)


@cache
def patterns() -> Patterns:
    return Patterns()


class OpenRule:
    """A rule read whose body may still grow: its own parts, then what its body's lines gave."""

    __slots__ = (
        "blank",
        "body",
        "children",
        "conclusion",
        "conclusion_span",
        "condition",
        "cornerstone",
        "kids",
        "leading",
        "metas_done",
        "provenance",
        "slot_comments",
        "slots",
        "span",
        "trailing",
        "width",
    )

    def __init__(self, width: int, condition: Condition, conclusion: str, span: Span, cspan: Span) -> None:
        self.width = width
        self.body = -1  # the indentation of its body's lines, once one is read
        self.condition = condition
        self.conclusion = conclusion
        self.span = span
        self.conclusion_span = cspan
        self.leading: list[str] = []
        self.trailing: str | None = None
        self.blank = False
        self.cornerstone: Case | None = None
        self.provenance: Provenance | None = None
        self.metas_done = False  # a child was read: no metadata line may follow
        self.slots: list[Node | None] = [None, None]
        self.slot_comments = [_NO_COMMENTS, _NO_COMMENTS]
        self.children = 0
        self.kids: list[Node] | None = None  # under @kind multiple: every child, in order

    def node(self) -> Node:
        comments = (
            Comments(tuple(self.leading), self.trailing, self.blank)
            if self.leading or self.trailing is not None or self.blank
            else _NO_COMMENTS
        )
        if self.kids:  # @kind multiple: the children as the parser chains them (first TRUE, then FALSE)
            chain: Node | None = None
            for kid in reversed(self.kids):
                chain = kid if chain is None else replace(kid, false=chain)
            self.slots[0] = chain
        return Node(
            self.condition,
            self.conclusion,
            self.slots[0],
            self.slots[1],
            self.cornerstone,
            self.provenance,
            comments,
            self.slot_comments[0],
            self.slot_comments[1],
            self.span,
            self.conclusion_span,
        )

    def child(self, node: Node | None, placeholder_true: bool | None, comments: Comments) -> None:
        """Fill the next child slot: a rule (``node``), or a placeholder (``placeholder_true``:
        whether it is NO TRUE NODE) with its comments."""
        if self.kids is not None:  # @kind multiple: any number of children, no placeholder
            if node is None:
                raise Bail  # a placeholder there: an error the full parser locates
            self.kids.append(node)
            self.metas_done = True
            return
        i = self.children
        if i >= 2:
            raise Bail  # a third child: an error the full parser locates
        if placeholder_true is None:
            self.slots[i] = node
        elif placeholder_true != (i == 0):
            raise Bail  # NO TRUE NODE in the FALSE place, or the other way round
        else:
            self.slot_comments[i] = comments
        self.children = i + 1
        self.metas_done = True
