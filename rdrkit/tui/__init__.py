"""The Textual teaching session (``rdrkit teach``): a person trains an agent with exception rules.

Importing this package imports Textual; nothing on the fast command paths imports it.
"""

from __future__ import annotations

__all__ = ["TeachApp", "TeachSession"]


def __getattr__(name: str):
    if name == "TeachApp":
        from rdrkit.tui.app import TeachApp

        return TeachApp
    if name == "TeachSession":
        from rdrkit.tui.session import TeachSession

        return TeachSession
    raise AttributeError(f"module 'rdrkit.tui' has no attribute {name!r}")
