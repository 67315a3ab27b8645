"""The paper's environments on gymnasium (placeholder until the environments land)."""


def register_envs() -> None:
    """Register rdrkit's environments with gymnasium (idempotent)."""
