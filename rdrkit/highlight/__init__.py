"""Highlighting of ``.rdr``, made from the grammar: one table of token kinds, read by a Pygments
lexer (``rdr``), by the terminal colours of ``rdrkit show`` and the teaching session, and by the
TextMate grammar of the editor extension.

Importing it imports neither numpy nor gymnasium nor textual (nor Pygments or rich, until the
module that needs one is imported).
"""

from rdrkit.highlight.rules import Kind, tokenize

__all__ = ["Kind", "tokenize"]
