"""``gymnasium.make`` for the envs rdrkit makes on a user's behalf, without a warning about rdrkit's own alias.

gymnasium dropped ``Taxi-v3``; rdrkit registers it again as ``Taxi-v4`` with the same
defaults (``rdrkit.envs.catalogue.TAXI_ALIASES``), and gymnasium then warns on every make
that "The environment Taxi-v3 is out of date". ``rdrkit experiment`` and ``rdrkit validate``
printed it on stderr once per process. That one warning, for the aliased ids only, is
silenced here; every other warning of a make stays.
"""

from __future__ import annotations

import re
import warnings
from typing import Any

__all__ = ["make"]


def make(env_id: str, **kwargs: Any) -> Any:
    """``gymnasium.make(env_id, **kwargs)``, quiet about the alias when ``env_id`` is one."""
    import gymnasium

    from rdrkit.envs.catalogue import TAXI_ALIASES

    if env_id not in TAXI_ALIASES:
        return gymnasium.make(env_id, **kwargs)
    with warnings.catch_warnings():
        warnings.filterwarnings(
            "ignore",
            message=rf".*The environment {re.escape(env_id)} is out of date",
            category=DeprecationWarning,
        )
        return gymnasium.make(env_id, **kwargs)
