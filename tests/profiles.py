"""Hypothesis profiles for the suite: ``dev`` (the default), ``ci`` and ``campaign``.

Choose one with ``HYPOTHESIS_PROFILE=campaign python -m pytest -m "slow or not slow"``;
under CI (``CI`` set) the default is ``ci``. A test says how many examples it needs
*relative* to the profile with ``examples(scale)``, so one profile scales every test: a
costly test keeps a small share, a cheap fuzz test a large one.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

BASE = {"dev": 50, "ci": 50, "campaign": 5000}  # examples of a test at scale 1
_COMMON = {"deadline": None, "suppress_health_check": [HealthCheck.too_slow]}

settings.register_profile("dev", max_examples=BASE["dev"], **_COMMON)
# CI: the same size, but derandomised, so a CI failure is reproduced by the same run.
settings.register_profile("ci", max_examples=BASE["ci"], derandomize=True, print_blob=True, **_COMMON)
settings.register_profile("campaign", max_examples=BASE["campaign"], **_COMMON)

PROFILE = os.environ.get("HYPOTHESIS_PROFILE") or ("ci" if os.environ.get("CI") else "dev")
if PROFILE not in BASE:
    raise SystemExit(f"HYPOTHESIS_PROFILE={PROFILE!r}: the profiles are {', '.join(BASE)}")
settings.load_profile(PROFILE)


def examples(scale: float = 1.0) -> int:
    """The number of examples for a test ``scale`` times as thorough as the profile's base."""
    return max(1, round(BASE[PROFILE] * scale))
