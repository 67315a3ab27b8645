"""``rdrkit lsp``: a language server for ``.rdr`` files (the optional extra ``rdrkit[lsp]``).

``rdrkit.lsp.analysis`` and ``rdrkit.lsp.language`` are pure Python over rdrkit's parser,
lint and formatter; ``rdrkit.lsp.server`` wires them to pygls. Only the server module
imports pygls, so the rest can be used (and tested) without it. docs/lsp.md shows how to use
it from VS Code, Neovim and Helix.
"""

__all__: list[str] = []
