"""The teaching session's widgets, one per module."""
