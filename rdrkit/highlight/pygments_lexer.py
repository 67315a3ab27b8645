"""The Pygments lexer of ``.rdr``, registered as ``rdr`` (the ``pygments.lexers`` entry point).

So mkdocs, Sphinx, Jupyter and rich highlight a fenced ```` ```rdr ```` block, or a file named
``*.rdr``, with no configuration. It is the highlighting table of ``rdrkit.highlight.rules``
read through Pygments' token types.
"""

from __future__ import annotations

from collections.abc import Iterator

from pygments.lexer import Lexer
from pygments.token import (
    Comment,
    Error,
    Keyword,
    Name,
    Number,
    Operator,
    Punctuation,
    String,
    Whitespace,
    _TokenType,
)

from rdrkit.highlight.rules import Kind, tokenize

__all__ = ["RdrLexer", "TOKEN_OF"]

TOKEN_OF: dict[Kind, _TokenType] = {
    Kind.KEYWORD: Keyword,
    Kind.CONSTANT: Keyword.Constant,
    Kind.NAME: Name.Variable,
    Kind.NUMBER: Number,
    Kind.OPERATOR: Operator,
    Kind.CONCLUSION: Name.Constant,
    Kind.STRING: String,
    Kind.DIRECTIVE: Name.Decorator,
    Kind.ENV: Name.Namespace,
    Kind.PUNCTUATION: Punctuation,
    Kind.COMMENT: Comment.Single,
    Kind.SPACE: Whitespace,
    Kind.ERROR: Error,
}


class RdrLexer(Lexer):
    """Ripple-down rule knowledge bases (``.rdr``), as rdrkit reads them."""

    name = "RDR"
    aliases = ["rdr", "ripple-down-rules"]
    filenames = ["*.rdr"]
    mimetypes = ["text/x-rdr"]
    url = "https://pypi.org/project/rdrkit/"
    version_added = ""

    def get_tokens_unprocessed(self, text: str) -> Iterator[tuple[int, _TokenType, str]]:
        for start, end, kind in tokenize(text):
            yield start, TOKEN_OF[kind], text[start:end]

    @staticmethod
    def analyse_text(text: str) -> float:
        # pygments.lexers.guess_lexer: a line that starts with "IF" and has a conclusion after ":"
        import re

        return 0.6 if re.search(r"^[ \t]*IF\b.*:[ \t]*[A-Z]", text, re.MULTILINE) else 0.0
