"""How the benchmarks report a target: the figure, the target, met or not met, and the load.

Every line a benchmark gives for one of its targets starts with ``RESULT`` and holds, tab
separated, the benchmark, what was measured, the figure, the target, ``met`` or ``NOT MET``
and the load average (``os.getloadavg()``) when it was printed, so that
``benchmarks/run_issue20.sh`` gathers them into one table. A figure taken on a loaded
machine is printed all the same, with its load: it is not the figure of a quiet machine.
"""

from __future__ import annotations

import os

__all__ = ["line", "load", "result"]


def load() -> str:
    """``os.getloadavg()`` (1, 5 and 15 minutes) and the number of cores."""
    one, five, fifteen = os.getloadavg()
    return f"load average {one:.2f} {five:.2f} {fifteen:.2f} (os.getloadavg) on {os.cpu_count()} cores"


def result(bench: str, what: str, figure: float, unit: str, target: float, at_least: bool) -> bool:
    """Print one target's ``RESULT`` line; whether it is met (``figure >= target`` when
    ``at_least``, else ``figure <= target``)."""
    met = figure >= target if at_least else figure <= target
    sign = ">=" if at_least else "<="
    return line(bench, what, f"{figure:.3g}{unit}", f"{sign} {target:g}{unit}", met)


def line(bench: str, what: str, figure: str, target: str, met: bool) -> bool:
    """Print a ``RESULT`` line of a figure and target given as text; ``met``."""
    one, five, fifteen = os.getloadavg()
    print(
        f"RESULT\t{bench}\t{what}\t{figure}\t{target}\t{'met' if met else 'NOT MET'}\t"
        f"load {one:.2f} {five:.2f} {fifteen:.2f}",
        flush=True,
    )
    return met
