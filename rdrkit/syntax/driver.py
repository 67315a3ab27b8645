"""A lean LALR(1) loop over the parse table and callbacks lark built for ``rdr.lark``.

lark's own loop is general (interactive parsing, error recovery, a rule looked up by hashing
its ``Rule`` object on every reduction); a large knowledge base is hundreds of thousands of
tokens, so this loop works from a table flattened once per process: per state, per
terminal, either the state to shift to, or (the callback, how many values it takes, the
rule's name). The table, the callbacks and so the trees built are exactly lark's.

That reads lark internals no public API promises (``INTERNALS`` names them). ``make_driver``
checks their shape, then parses a probe text with both loops; if anything is not what this
loop expects, it returns ``LarkLoop``, which calls ``Lark.parse``: slower (about 1.6x on a
large file), never wrong. pyproject.toml pins lark to the minor versions tested, and
tests/syntax/test_driver.py checks on any text that both loops give the same tree or the same
located error.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from types import SimpleNamespace
from typing import Any

from lark import Lark, Token
from lark.exceptions import UnexpectedCharacters, UnexpectedToken

__all__ = ["Driver", "LarkLoop", "DriverUnavailable", "make_driver", "INTERNALS"]

# The lark internals this loop reads, for whoever upgrades lark.
INTERNALS = (
    "Lark.parser (ParsingFrontend)",
    "ParsingFrontend.parser.parser (LALR_Parser -> _Parser)",
    "_Parser.parse_table.states / .start_states / .end_states",
    "_Parser.callbacks (keyed by Rule)",
    "lark.parsers.lalr_analysis.Shift",
    "Rule.expansion / Rule.origin.name",
    "ParsingFrontend.lexer.lexer / .lexer.postlexer (PostLexConnector)",
    "Lexer.lex(lexer_state, parser_state) with lexer_state.text.text",
)

# One reduction: (callback, number of values it takes, the rule's name).
Reduce = tuple[Callable[[list[Any]], Any], int, str]


class DriverUnavailable(Exception):
    """lark's internals are not what ``Driver`` expects (a lark version not tested)."""


class Driver:
    """Parses token streams with the tables of one ``Lark`` instance (LALR, inline transformer)."""

    def __init__(self, lark: Lark) -> None:
        try:
            from lark.parsers.lalr_analysis import Shift

            frontend = lark.parser
            inner = frontend.parser.parser  # ParsingFrontend -> LALR_Parser -> _Parser
            table = inner.parse_table
            callbacks = inner.callbacks
            self.start_states: dict[str, int] = dict(table.start_states)
            self.end_states: dict[str, int] = dict(table.end_states)
            self.actions: dict[int, dict[str, int | Reduce]] = {}
            for state, row in table.states.items():
                flat: dict[str, int | Reduce] = {}
                for symbol, (action, arg) in row.items():
                    if action is Shift:
                        if not isinstance(arg, int):
                            raise DriverUnavailable(f"a shift to {arg!r}, not to a state number")
                        flat[symbol] = arg
                    else:
                        flat[symbol] = (callbacks[arg], len(arg.expansion), arg.origin.name)
                self.actions[state] = flat
            self.lexer = frontend.lexer.lexer
            self.postlexer = frontend.lexer.postlexer
            if not callable(self.lexer.lex) or not callable(self.postlexer.process):
                raise DriverUnavailable("the lexer or the postlexer has no lex/process")
        except DriverUnavailable:
            raise
        except (AttributeError, ImportError, KeyError, TypeError, ValueError) as err:
            raise DriverUnavailable(f"{type(err).__name__}: {err}") from err

    def expected(self, state: int) -> set[str]:
        return {s for s in self.actions[state] if s.isupper() or s.startswith("$")}

    def parse(self, text: str, start: str) -> Any:
        lexer_state = SimpleNamespace(text=SimpleNamespace(text=text))
        tokens = _with_end(self.postlexer.process(self.lexer.lex(lexer_state, None)))
        actions = self.actions
        states = [self.start_states[start]]
        values: list[Any] = []
        end_state = self.end_states[start]
        try:
            for token in tokens:
                kind = token.type
                while True:
                    act = actions[states[-1]].get(kind)
                    if act is None or (act.__class__ is int and kind == "$END"):
                        raise UnexpectedToken(token, self.expected(states[-1]))  # type: ignore[no-untyped-call]  # lark's exceptions are not annotated
                    if act.__class__ is int:
                        states.append(act)
                        values.append(token)
                        break
                    callback, size, origin = act  # type: ignore[misc]  # not an int: a reduce (callback, size, origin)
                    if size:
                        args = values[-size:]
                        del values[-size:]
                        del states[-size:]
                    else:
                        args = []
                    values.append(callback(args))
                    states.append(actions[states[-1]][origin])  # type: ignore[arg-type]  # a goto entry is always a state number
                    if kind == "$END" and states[-1] == end_state:
                        return values[-1]
        except UnexpectedCharacters as err:
            err.allowed = self.expected(states[-1])
            raise
        raise AssertionError("the parse table accepted no end of input")  # pragma: no cover


class LarkLoop:
    """The fallback: lark's own parser loop (``Lark.parse``), same tables and callbacks."""

    def __init__(self, lark: Lark, reason: str) -> None:
        self.lark = lark
        self.reason = reason  # why the lean loop is not used, for `rdrkit --version`-style reports

    def parse(self, text: str, start: str) -> Any:
        return self.lark.parse(text, start=start)


def make_driver(lark: Lark, probe: Callable[[Callable[[str, str], Any]], Any]) -> Driver | LarkLoop:
    """The lean ``Driver`` when lark's internals are as expected, else ``LarkLoop``.

    ``probe(parse)`` parses a sample text with the given parse function and returns what it
    built; the driver is used only if it builds the same as lark's loop.
    """
    fallback = LarkLoop(lark, "")
    try:
        driver = Driver(lark)
    except DriverUnavailable as err:
        fallback.reason = str(err)
        return fallback
    expected = probe(fallback.parse)
    try:
        got = probe(driver.parse)
    except Exception as err:  # the lean loop failing on a valid text: lark is not as expected
        fallback.reason = f"the lean loop failed on the probe: {type(err).__name__}: {err}"
        return fallback
    if got != expected:
        fallback.reason = "the lean loop and lark's loop built different trees from the probe"
        return fallback
    return driver


def _with_end(tokens: Iterator[Token]) -> Iterator[Token]:
    """The tokens, then lark's end-of-input token at the last one's place."""
    last = None
    for last in tokens:
        yield last
    yield Token("$END", "", 0, 1, 1) if last is None else Token.new_borrow_pos("$END", "", last)
