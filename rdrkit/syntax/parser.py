"""Parsing ``.rdr`` text: the one lark parser per process, and the public parse functions.

The grammar is read from the installed package (``rdrkit/grammars/rdr.lark``, put there by the
wheel build) or, in a checkout, from the repository's ``grammars/`` folder. lark's cache keeps
the analysed grammar between processes, so a command pays for the analysis once per machine.
"""

from __future__ import annotations

import gc
import sys
import threading
from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

from rdrkit.conditions import Condition, Span
from rdrkit.kb import Case, Header, KnowledgeBase
from rdrkit.syntax.postlex import Postlexer, SourceLines
from rdrkit.syntax.transform import RdrTransformer

if TYPE_CHECKING:
    from lark import Lark

    from rdrkit.syntax.driver import Driver, LarkLoop

__all__ = [
    "parse",
    "parse_file",
    "parse_condition",
    "parse_case",
    "parse_counting_comments",
    "grammar_text",
    "normalise_text",
    "parser_loop",
    "built_lark",
]

_LOCK = threading.RLock()  # re-entrant: explaining an error may parse a piece again
_BUILT: tuple[Lark, Postlexer, RdrTransformer] | None = None
_PARSER: tuple[Lark, Postlexer, RdrTransformer, Driver | LarkLoop] | None = None


def grammar_text() -> str:
    """The text of ``rdr.lark``, from the installed package or from the checkout."""
    try:
        packaged = resources.files("rdrkit").joinpath("grammars", "rdr.lark")
        if packaged.is_file():
            return packaged.read_text(encoding="utf-8")
    except (FileNotFoundError, ModuleNotFoundError, NotADirectoryError):
        pass
    checkout = Path(__file__).resolve().parents[2] / "grammars" / "rdr.lark"
    return checkout.read_text(encoding="utf-8")


def _built() -> tuple[Lark, Postlexer, RdrTransformer]:
    """The one ``Lark`` instance of the process, with its postlexer and transformer."""
    global _BUILT
    if _BUILT is None:
        if "lark" not in sys.modules and "regex" not in sys.modules:
            # lark imports the third-party regex module when it is installed, but uses it only
            # when asked (regex=True); hiding it while lark loads saves a tenth of `rdrkit check`.
            sys.modules["regex"] = None  # type: ignore[assignment]  # None in sys.modules blocks the import, on purpose
            try:
                import lark  # noqa: F401
            finally:
                del sys.modules["regex"]
        from lark import Lark

        from rdrkit.syntax.lexer import RdrLexer

        postlex, transformer = Postlexer(), RdrTransformer()
        made = Lark(
            grammar_text(),
            parser="lalr",
            lexer=RdrLexer,
            postlex=postlex,
            transformer=transformer,
            start=["start", "condition_text", "case_text"],
            maybe_placeholders=True,
            cache=True,
        )
        _BUILT = (made, postlex, transformer)
    return _BUILT


def built_lark() -> Lark:
    """The ``Lark`` instance (its ``terminals`` are the grammar's: see ``rdrkit.syntax.terminals``)."""
    with _LOCK:
        return _built()[0]


def _parser() -> tuple[Lark, Postlexer, RdrTransformer, Driver | LarkLoop]:
    global _PARSER
    if _PARSER is None:
        lark, postlex, transformer = _built()
        from rdrkit.syntax.driver import make_driver

        def probe(parse: Callable[[str, str], Any]) -> tuple[KnowledgeBase, list[Span | None]]:
            kb = _with_parser_state(_PROBE, "<probe>", True, postlex, transformer, parse, "start")
            return kb, [node.span for _, node in kb.nodes()]

        _PARSER = (lark, postlex, transformer, make_driver(lark, probe))
    return _PARSER


# Parsed by both parser loops when the parser is built (see rdrkit.syntax.driver.make_driver):
# a header, a wrapped condition with every operator kind, metadata lines, comments, both slots.
_PROBE = """\
# probe
@feature left bool
IF 1==1: EXPLORE
  IF velocity > 0 AND NOT (left OR position <= -0.5) AND
     TRUE: GO RIGHT  # trailing
    @cornerstone velocity=0.01, left=false, position=0
    @added by=paper note="a probe"
    NO TRUE NODE
    IF -1 < velocity: DO NOTHING

  IF velocity <= 0: GO LEFT
"""


def _with_parser_state(
    text: str,
    source: str,
    whole_file: bool,
    postlex: Postlexer,
    transformer: RdrTransformer,
    parse: Callable[[str, str], Any],
    start: str,
) -> Any:
    """``parse(text, start)`` with the postlexer and transformer set up for ``text``."""
    lines = SourceLines(source, text)
    postlex.lines = transformer.lines = lines
    postlex.whole_file = whole_file
    transformer.tree_kind = None
    transformer._depth.clear()
    transformer._atoms.clear()
    transformer._categories = {}
    try:
        return parse(text, start)
    finally:
        transformer._depth.clear()
        transformer._atoms.clear()


def parser_loop() -> str:
    """Which parser loop parses: "lean" (rdrkit's own), or "lark: <why>" when it fell back."""
    with _LOCK:
        driver = _parser()[3]
    return "lean" if not hasattr(driver, "reason") else f"lark: {driver.reason}"


def _lf_ends(text: str) -> str:
    """``text`` with its CRLF and CR line ends as LF, the only line end the grammar knows."""
    return text.replace("\r\n", "\n").replace("\r", "\n") if "\r" in text else text


def normalise_text(text: str) -> str:
    """``text`` without a byte-order mark, with LF line ends, ending in a line end."""
    if text.startswith("\ufeff"):
        text = text[1:]
    text = _lf_ends(text)
    if not text.endswith("\n"):
        text += "\n"
    return text


def source_lines(text: str) -> list[str]:
    """The lines of ``text`` as the parser numbers them: split at line ends (LF, CRLF, CR) only.

    ``str.splitlines`` also breaks at form feeds, ``\\x1c``-``\\x1e``, ``\\x85``, U+2028 and
    U+2029, which may stand inside a comment or a string: every place that finds a line by
    its number (lint, its fixes, check, the language server) reads lines with this instead.
    """
    lines = _lf_ends(text).split("\n")
    if lines[-1] == "":
        lines.pop()
    return lines


def _canonical(
    text: str, source: str, postlex: Postlexer, transformer: RdrTransformer, driver: Driver | LarkLoop
) -> tuple[KnowledgeBase, int] | None:
    """``text`` read by the fast path (rdrkit.syntax.canonical), with how many comments it
    holds; None when the full parser must read it (a shape the fast path leaves, or an error)."""
    from lark.exceptions import UnexpectedInput

    from rdrkit.errors import RdrkitError
    from rdrkit.syntax.canonical import Bail, read_canonical

    def header(prefix: str) -> tuple[Header, int]:
        try:
            kb = _with_parser_state(prefix, source, True, postlex, transformer, driver.parse, "start")
        except (UnexpectedInput, RdrkitError):
            raise Bail from None
        if kb.root is not None or kb.trailing_comments:
            raise Bail  # pragma: no cover - the prefix ends at a header line
        return kb.header, len(transformer.lines.comment_lines)

    try:
        return read_canonical(text, source, SourceLines(source, text), header)
    except (Bail, RdrkitError, ValueError):
        return None


def _run(
    text: str,
    source: str,
    start: str,
    whole_file: bool,
    counts: list[int] | None = None,
    fast: bool = True,
) -> Any:
    """Parse ``text`` from rule ``start``; a whole file goes through the fast path first,
    unless ``fast`` is False (the full parser only: the tests and benchmarks compare the two)."""
    from lark.exceptions import UnexpectedInput

    from rdrkit.syntax.diagnostics import diagnose

    with _LOCK:
        _lark, postlex, transformer, driver = _parser()
        collect = gc.isenabled()
        gc.disable()  # a parse makes many objects and no cycles: collections would only cost time
        try:
            if fast and whole_file and start == "start":
                got = _canonical(text, source, postlex, transformer, driver)
                if got is not None:
                    if counts is not None:
                        counts.append(got[1])
                    return got[0]
            result = _with_parser_state(text, source, whole_file, postlex, transformer, driver.parse, start)
            if counts is not None:
                counts.append(len(transformer.lines.comment_lines))
            return result
        except UnexpectedInput as err:
            raise diagnose(err, transformer.lines, start) from None
        finally:
            if collect:
                gc.enable()


def parse(text: str, source: str = "<string>") -> KnowledgeBase:
    """The knowledge base written in ``text``; ``RdrSyntaxError`` (located) when it is not valid."""
    kb: KnowledgeBase = _run(normalise_text(text), source, "start", True)
    return kb


def parse_counting_comments(text: str, source: str = "<string>") -> tuple[KnowledgeBase, int]:
    """``parse(text, source)`` and the number of comments in ``text`` (for the checked format run)."""
    counts: list[int] = []
    kb: KnowledgeBase = _run(normalise_text(text), source, "start", True, counts)
    return kb, counts[0]


def parse_file(path: str | Path) -> KnowledgeBase:
    """The knowledge base in the file at ``path`` (bytes decoded by ``rdrkit.fileio.read_source``)."""
    from rdrkit.fileio import read_source

    return parse(read_source(path), str(path))


def parse_condition(text: str, source: str = "<condition>") -> Condition:
    """A condition on its own (``velocity > 0 AND NOT left``), as the TUI and configs write it."""
    condition: Condition = _run(normalise_text(text), source, "condition_text", False)
    return condition


def parse_case(text: str, source: str = "<case>") -> Case:
    """A case written ``k=v, k=v`` (numbers, ``true``/``false``); an empty text is the empty case."""
    if not text.strip():
        return Case()
    case: Case = _run(normalise_text(text), source, "case_text", False)
    return case
