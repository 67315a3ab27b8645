"""The teaching session's screens, one per module."""
