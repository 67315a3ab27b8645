"""A lean LALR(1) loop over the parse table and callbacks lark built for ``rdr.lark``.

lark's own loop is general (interactive parsing, error recovery, a rule looked up by hashing
its ``Rule`` object on every reduction); a large knowledge base is hundreds of thousands of
tokens, so this loop works from a table flattened once per process: per state, per
terminal, either the state to shift to, or (the callback, how many values it takes, the
rule's name). The table, the callbacks and so the trees built are exactly lark's.
"""

from __future__ import annotations

from collections.abc import Iterator

from lark import Token
from lark.exceptions import UnexpectedCharacters, UnexpectedToken

__all__ = ["Driver"]


class Driver:
    """Parses token streams with the tables of one ``Lark`` instance (LALR, inline transformer)."""

    def __init__(self, lark) -> None:
        from lark.parsers.lalr_analysis import Shift

        inner = lark.parser.parser.parser  # ParsingFrontend -> LALR_Parser -> _Parser
        table = inner.parse_table
        callbacks = inner.callbacks
        self.start_states = dict(table.start_states)
        self.end_states = dict(table.end_states)
        self.actions: dict[int, dict[str, object]] = {}
        for state, row in table.states.items():
            flat: dict[str, object] = {}
            for symbol, (action, arg) in row.items():
                if action is Shift:
                    flat[symbol] = arg  # an int: the state to go to
                else:
                    flat[symbol] = (callbacks[arg], len(arg.expansion), arg.origin.name)
            self.actions[state] = flat
        frontend = lark.parser
        self.lexer = frontend.lexer.lexer
        self.postlexer = frontend.lexer.postlexer

    def expected(self, state: int) -> set[str]:
        return {s for s in self.actions[state] if s.isupper() or s.startswith("$")}

    def parse(self, text: str, start: str):
        from types import SimpleNamespace

        tokens = _with_end(
            self.postlexer.process(self.lexer.lex(SimpleNamespace(text=SimpleNamespace(text=text)), None))
        )
        actions = self.actions
        states = [self.start_states[start]]
        values: list = []
        end_state = self.end_states[start]
        try:
            for token in tokens:
                kind = token.type
                while True:
                    act = actions[states[-1]].get(kind)
                    if act is None or (act.__class__ is int and kind == "$END"):
                        raise UnexpectedToken(token, self.expected(states[-1]))
                    if act.__class__ is int:
                        states.append(act)
                        values.append(token)
                        break
                    callback, size, origin = act
                    if size:
                        args = values[-size:]
                        del values[-size:]
                        del states[-size:]
                    else:
                        args = []
                    values.append(callback(args))
                    states.append(actions[states[-1]][origin])
                    if kind == "$END" and states[-1] == end_state:
                        return values[-1]
        except UnexpectedCharacters as err:
            err.allowed = self.expected(states[-1])
            raise
        raise AssertionError("the parse table accepted no end of input")  # pragma: no cover


def _with_end(tokens: Iterator[Token]) -> Iterator[Token]:
    """The tokens, then lark's end-of-input token at the last one's place."""
    last = None
    for last in tokens:
        yield last
    yield Token("$END", "", 0, 1, 1) if last is None else Token.new_borrow_pos("$END", "", last)
