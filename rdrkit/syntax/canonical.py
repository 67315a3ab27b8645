"""The fast path: a knowledge base written in the canonical line shapes, read line by line.

A file that ``rdrkit fmt`` wrote (and most files people and simulated users write) is a
header, then one rule per line (``IF a < 1 AND b: GO LEFT``), its ``@cornerstone`` and
``@added`` lines, placeholders, comments and blank lines. ``read_canonical`` reads that with
one regular expression match a line and builds the model directly: no token, no postlexer,
no LALR step.

It must build exactly what the full parser builds (the same tree, spans and comments), so
it takes only what it is certain of: a condition of comparisons (a category's, ``weather ==
rain``, excepted), bare features and
``TRUE``/``FALSE`` joined by all ``AND`` or all ``OR``; indentation by spaces; lines under
``_MAX_LINE`` characters. On anything else, and on every error, it raises ``Bail``, and the
caller parses the whole text with the full parser, which gives the tree or the located
error. Under ``@kind multiple`` a rule's children (any number) are chained as the full
parser chains them; a placeholder there is an error, handed over too. The header (a dozen lines) is read by the full parser too (``read_header``). The
patterns are made from the grammar's terminals (``rdrkit.syntax.canonical_lines``);
tests/syntax/test_canonical.py checks that both paths agree on generated, bundled and
documentation files.
"""

from __future__ import annotations

import re
import sys
from collections.abc import Callable

from rdrkit.conditions import And, Compare, Condition, Feature, FeatureTest, Member, Number, Or, Symbol, Truth
from rdrkit.kb import Case, Comments, Header, KnowledgeBase, Node, Provenance, Value
from rdrkit.span import line_span
from rdrkit.syntax import terminals
from rdrkit.syntax.build_conditions import NOT_FINITE as _NOT_FINITE
from rdrkit.syntax.canonical_lines import ATOM_GROUPS, ATOMS, PAIRS, Bail, OpenRule, patterns
from rdrkit.syntax.header import categories_of
from rdrkit.syntax.postlex import SourceLines
from rdrkit.syntax.transform import cornerstone_case, provenance_of

__all__ = ["read_canonical", "Bail"]

# Lines longer than this past their indentation go to the full parser: a regular expression
# over a very long line could cost memory per repetition, and no canonical line is that long.
_MAX_LINE = 2000
_NO_COMMENTS = Comments()
_NO_HEADER = Header()
_G = patterns().group
_CONCLUSION, _COMMENT, _CORNERSTONE, _ADDED = _G["conclusion"], _G["comment"], _G["cornerstone"], _G["added"]
_NO_TRUE, _NO_FALSE, _PAIR, _BY = _G["no_true"], _G["no_false"], _G["name1"], _G["by"]
_ATOM = _G["left1"]  # the first atom's groups; each next one ATOM_GROUPS further on, after its connective
_STRIDE = ATOM_GROUPS + 1


def read_canonical(
    text: str, source: str, lines: SourceLines, read_header: Callable[[str], tuple[Header, int]]
) -> tuple[KnowledgeBase, int]:
    """The knowledge base in ``text`` (normalised: LF line ends, a final line end) and how many
    comments it holds; ``Bail`` when the full parser must read it.

    ``read_header(prefix)`` parses the header lines with the full parser (``Bail`` on an
    error); ``lines`` (made for ``text``) locates a metadata line's error.
    """
    return _Reader(text, lines).read(source, read_header)


class _Reader:
    """One read of one text: the rules still open, and the comments not yet given to a line."""

    def __init__(self, text: str, lines: SourceLines) -> None:
        self.text = text
        self.lines = lines
        self.open: list[OpenRule] = []
        self.root: Node | None = None
        self.pending: list[str] = []  # comment lines since the last code line
        self.blank = False  # a blank line since the last code line
        self.previous_code = 0  # the last line that held code (0: none yet)
        self.comments = 0
        self.names: dict[str, str] = {}  # one string per feature name, as the full parser shares
        self.numbers: dict[str, float] = {}
        self.keywords = terminals.lower_keywords()
        self.multiple = False  # @kind multiple: a rule's children are any number of exceptions
        self.categories: dict[str, tuple[str, ...]] = {}  # the header's category features

    def read(
        self, source: str, read_header: Callable[[str], tuple[Header, int]]
    ) -> tuple[KnowledgeBase, int]:
        text = self.text
        pos, line = self._header_end()
        header = _NO_HEADER
        if line:
            header, self.comments = read_header(text[:pos])
            self.multiple = header.kind == "multiple"
            self.previous_code = line
            self.categories = categories_of(header)
        line += 1
        p = patterns()
        line_re, rule_re = p.line.match, p.rule.match
        end = len(text)
        while pos < end:
            nl = text.find("\n", pos)
            if (
                nl - pos > _MAX_LINE
                and nl - pos - (len(text[pos:nl]) - len(text[pos:nl].lstrip(" "))) > _MAX_LINE
            ):
                raise Bail  # long past its indentation (a deep rule's indentation is fine)
            m = line_re(text, pos)
            if m is None:
                m = rule_re(text, pos)
                if m is None:
                    raise Bail
                cond = self._any_condition(line, pos, m.start(2), m.end(2))
                last = m.re.groups  # the conclusion, then the comment
                self._rule(
                    m.end(1) - pos, cond, m.group(last - 1), m.start(last - 1) - pos + 1, m.group(last), line
                )
            else:
                g = m.groups()
                if g[_CONCLUSION] is not None:
                    cond = self._condition(m, g, line, pos)
                    self._rule(
                        m.end(1) - pos,
                        cond,
                        g[_CONCLUSION],
                        m.start(_CONCLUSION + 1) - pos + 1,
                        g[_COMMENT],
                        line,
                    )
                elif (
                    g[_PAIR] is not None
                    or g[_CORNERSTONE] is not None
                    or g[_BY] is not None
                    or g[_ADDED] is not None
                ):
                    self._meta(g, m.end(1) - pos, line)
                elif g[_NO_TRUE] is not None or g[_NO_FALSE] is not None:
                    self._placeholder(g, m.end(1) - pos, line)
                elif g[_COMMENT] is None:
                    self.blank = True
                else:
                    self.pending.append(g[_COMMENT].rstrip())
                    self.comments += 1
            pos, line = nl + 1, line + 1
        while self.open:
            self._pop()
        if self.root is None:
            raise Bail  # no rule: short texts, left to the full parser
        return KnowledgeBase(self.root, header, tuple(self.pending), source), self.comments

    def _header_end(self) -> tuple[int, int]:
        """(the offset after the last header line, its line number), or (0, 0) without a header.

        The header is the lines before the first rule that start with "@" (and the comments
        and blank lines among them).
        """
        text, rest = self.text, patterns().rest.match
        pos, line, found = 0, 1, (0, 0)
        while pos < len(text):
            nl = text.find("\n", pos)
            if text.startswith("@", pos) and not text.startswith(("@cornerstone", "@added"), pos):
                found = (nl + 1, line)
            elif rest(text, pos) is None:
                break
            pos, line = nl + 1, line + 1
        return found

    # ---- lines ------------------------------------------------------------------------

    def _take_comments(self, own: str | None) -> tuple[list[str], str | None, bool]:
        """The pending comment lines, the line's own comment and whether a blank line came
        before it (after a previous code line): a new code line takes them."""
        leading, blank = self.pending, self.blank and self.previous_code > 0
        self.pending, self.blank = [], False
        if own is not None:
            own = own.rstrip()
            self.comments += 1
        return leading, own, blank

    def _rule(
        self, width: int, cond: Condition, word: str, ccol: int, comment: str | None, line: int
    ) -> None:
        if self.open:
            self._under(width).metas_done = True
        elif self.root is not None or width:
            raise Bail  # a second root, or an indented root: errors
        cend = ccol + len(word)
        if " " in word or "\t" in word:
            word = " ".join(word.split())
        rule = OpenRule(
            width, cond, sys.intern(word), line_span(line, width + 1, cend), line_span(line, ccol, cend)
        )
        if self.multiple:
            rule.kids = []
        rule.leading, rule.trailing, rule.blank = self._take_comments(comment)
        self.previous_code = line
        self.open.append(rule)

    def _meta(self, g: tuple[str | None, ...], width: int, line: int) -> None:
        if not self.open:
            raise Bail
        owner = self._under(width)
        if owner.metas_done:
            raise Bail  # a metadata line after a child: an error
        leading, own, _ = self._take_comments(g[_COMMENT])
        owner.leading += leading
        if own is not None:  # a comment after a metadata line leads its rule
            owner.leading.append(own)
        column = width + 1
        if g[_PAIR] is not None or g[_CORNERSTONE] is not None:
            if owner.cornerstone is not None:
                raise Bail  # a second @cornerstone: an error
            line_value = g[_CORNERSTONE]
            if line_value is None:
                owner.cornerstone = self._case(g)
            else:
                owner.cornerstone = cornerstone_case(line_value, line, column, self.lines)
        else:
            if owner.provenance is not None:
                raise Bail  # a second @added: an error
            line_value = g[_ADDED]
            if line_value is None:
                by, at, episode, step, note = g[_BY : _BY + 5]
                owner.provenance = Provenance(
                    by or "",
                    at,
                    None if episode is None else int(episode),
                    None if step is None else int(step),
                    note,
                )
            else:
                owner.provenance = provenance_of(line_value, line, column, self.lines)
        self.previous_code = line

    def _placeholder(self, g: tuple[str | None, ...], width: int, line: int) -> None:
        if not self.open:
            raise Bail
        owner = self._under(width)
        leading, own, blank = self._take_comments(g[_COMMENT])
        comments = (
            Comments(tuple(leading), own, blank) if leading or own is not None or blank else _NO_COMMENTS
        )
        owner.child(None, g[_NO_TRUE] is not None, comments)
        self.previous_code = line

    def _under(self, width: int) -> OpenRule:
        """The open rule whose body a line indented by ``width`` is in (closing those it ends)."""
        while self.open:
            top = self.open[-1]
            if top.body < 0:
                if width > top.width:
                    top.body = width
                    return top
            elif width == top.body:
                return top
            elif width > top.body or width > top.width:
                raise Bail  # an indentation error (or a body under a metadata line)
            self._pop()
        raise Bail  # a second root: an error

    def _pop(self) -> None:
        node = self.open.pop().node()
        if self.open:
            self.open[-1].child(node, None, _NO_COMMENTS)
        else:
            self.root = node

    # ---- conditions -------------------------------------------------------------------

    def _condition(self, m: re.Match[str], g: tuple[str | None, ...], line: int, pos: int) -> Condition:
        """The condition of a rule line of at most ``ATOMS`` atoms, from its groups."""
        b = _ATOM
        parts = [self._atom(m, g, b, line, pos)]
        joiner = g[b + ATOM_GROUPS]
        for _ in range(ATOMS - 1):
            if g[b + ATOM_GROUPS] is None:
                break
            if g[b + ATOM_GROUPS] != joiner:
                raise Bail  # AND and OR mixed: the full parser builds the precedence
            b += _STRIDE
            parts.append(self._atom(m, g, b, line, pos))
        return self._join(parts, joiner, line)

    def _atom(self, m: re.Match[str], g: tuple[str | None, ...], b: int, line: int, pos: int) -> Condition:
        """The atom whose five groups start at ``g[b]``."""
        left = g[b]
        if left is not None:
            col = m.start(b + 1) - pos + 1
            right = g[b + 2] or ""
            rcol = m.start(b + 3) - pos + 1
            return self._compare(left, g[b + 1] or "", right, line, col, rcol)
        member = g[b + 3]
        if member is not None:
            return self._member(member, line, m.start(b + 4) - pos + 1)
        bare = g[b + 4]
        if bare is not None:
            col = m.start(b + 5) - pos + 1
            return FeatureTest(self._name(bare), line_span(line, col, col + len(bare)))
        truth = g[b + 5] or ""
        col = m.start(b + 6) - pos + 1
        return Truth(truth == "TRUE", line_span(line, col, col + len(truth)))

    def _compare(self, left: str, op: str, right: str, line: int, col: int, rcol: int) -> Compare:
        lhs = self._operand(left, line, col)
        rhs: Feature | Number | Symbol = self._operand(right, line, rcol)
        if lhs.__class__ is Feature and rhs.__class__ is Feature and isinstance(rhs, Feature):
            if left in _NOT_FINITE or right in _NOT_FINITE:
                raise Bail  # an error: the full parser's
            if left in self.categories:  # weather == rain: a value of the category
                if op != "==" and op != "!=":
                    raise Bail  # an ordered category: an error the full parser locates
                rhs = Symbol(rhs.name, rhs.span)
        return Compare(lhs, op, rhs, line_span(line, col, rcol + len(right)))

    def _member(self, text: str, line: int, col: int) -> Member:
        """``name in {a, 1}`` (or ``not in``) at column ``col``, as the transformer builds it."""
        p = patterns()
        m = p.member.match(text)
        if m is None:
            raise Bail  # pragma: no cover - the line pattern matched a member here
        feature = Feature(self._name(m.group(1)), line_span(line, col, col + len(m.group(1))))
        items: list[Symbol | Number] = []
        seen: set[str | float] = set()
        at = m.end()
        while True:
            it = p.item.match(text, at)
            if it is None:
                raise Bail  # pragma: no cover - the line pattern matched these items
            word = it.group(1)
            start = col + at
            if "a" <= word[0] <= "z":
                item: Symbol | Number = Symbol(self._name(word), line_span(line, start, start + len(word)))
                key: str | float = word
            else:
                item = self._operand(word, line, start)  # type: ignore[assignment]  # a number
                key = item.value  # type: ignore[union-attr]  # a Number: _operand of a non-word
            if key in seen:
                raise Bail  # a value twice: an error the full parser locates
            seen.add(key)
            items.append(item)
            at = it.end()
            if it.group(2) == "}":
                break
        end = col + text.rindex("}") + 1
        return Member(feature, tuple(items), m.group(2) is not None, line_span(line, col, end))

    def _any_condition(self, line: int, line_start: int, start: int, stop: int) -> Condition:
        """The condition of a rule line of any length, atom by atom (rarer than ``_condition``)."""
        p = patterns()
        parts: list[Condition] = []
        joiner: str | None = None
        at = start
        while True:
            m = p.atom.match(self.text, at)
            if m is None:
                raise Bail  # pragma: no cover - the rule pattern matched these atoms
            parts.append(self._atom(m, m.groups(), 0, line, line_start))
            at = m.end()
            if at >= stop:
                return self._join(parts, joiner, line)
            j = p.joint.match(self.text, at)
            if j is None or (joiner is not None and j.group(1) != joiner):
                raise Bail  # AND and OR mixed (or, never, no connective)
            joiner, at = j.group(1), j.end()

    @staticmethod
    def _join(parts: list[Condition], joiner: str | None, line: int) -> Condition:
        if len(parts) == 1:
            return parts[0]
        first, last = parts[0].span, parts[-1].span
        span = line_span(line, first.column, last.end_column)  # type: ignore[union-attr]  # every part has one
        return And(tuple(parts), span) if joiner == "AND" else Or(tuple(parts), span)

    def _name(self, text: str) -> str:
        shared = self.names.get(text)
        if shared is None:
            if text in self.keywords:
                raise Bail  # a lower-case keyword where a name goes: an error
            shared = self.names[text] = text
        return shared

    def _case(self, g: tuple[str | None, ...]) -> Case:
        """The case of a cornerstone line of at most ``PAIRS`` pairs, from its groups."""
        values: dict[str, Value] = {}
        for k in range(_PAIR, _PAIR + 2 * PAIRS, 2):
            name, raw = g[k], g[k + 1]
            if name is None or raw is None:
                break
            if name in values:
                raise Bail  # a feature given twice: an error
            if raw == "true" or raw == "false":
                values[name] = raw == "true"
            else:
                number = float(raw)
                if number - number != 0:
                    raise Bail  # too large: an error
                values[name] = number
        return Case(tuple(values.items()))

    def _operand(self, text: str, line: int, col: int) -> Feature | Number:
        span = line_span(line, col, col + len(text))
        if "a" <= text[0] <= "z":
            return Feature(self.names.get(text) or self._name(text), span)
        value = self.numbers.get(text)
        if value is None:
            value = float(text)
            if value - value != 0:
                raise Bail  # too large: an error
            self.numbers[text] = value
        return Number(value, text, span)
