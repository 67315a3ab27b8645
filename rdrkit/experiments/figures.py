"""PNG figures in the paper's style: per-episode curves, one per agent, with a band across runs.

The line is the mean over runs of each episode's steps (or reward); the band is the 95%
confidence interval of that mean. Drawn with matplotlib's object API on the Agg canvas, so
no display and no global pyplot state are involved.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

from rdrkit.envs.schemas import SELF_DRIVING_CAR_ID
from rdrkit.envs.schemas import STEP_CAPS as _CAPS

from .paper import FIGURES, FigureSpec
from .store import inside, write_atomic_bytes

__all__ = ["write_figures", "color_of", "preload"]


def preload() -> None:
    """Import matplotlib's parts the figures use, ahead of the first figure
    (``rdrkit.experiments.pipeline`` does it beside the workers)."""
    import matplotlib.backends.backend_agg
    import matplotlib.figure
    import matplotlib.ticker  # noqa: F401


_FIXED = {
    "UQL": "tab:blue",
    "SC-UQL": "tab:blue",
    "PI-R-NOPPR": "tab:red",
    "SC-STATE": "tab:orange",
    "SC-RDR": "tab:green",
}
_SUFFIX = {
    "-O": "tab:green",
    "-R": "tab:orange",
    "-P": "tab:red",
    "-FULL": "tab:green",
    "-HALF": "tab:orange",
    "-QUAR": "tab:purple",
    "-MID": "tab:red",
}
_OTHERS = ("tab:brown", "tab:pink", "tab:gray", "tab:olive", "tab:cyan", "tab:purple")


def color_of(name: str, index: int = 0) -> str:
    """The colour of an experiment's curve: UQL blue as in the paper, users by their level."""
    if name in _FIXED:
        return _FIXED[name]
    for suffix, color in _SUFFIX.items():
        if name.endswith(suffix):
            return color
    return _OTHERS[index % len(_OTHERS)]


def _panel(ax: Any, title: str, metric: str, names: tuple[str, ...], entries: dict[str, Any]) -> None:
    import numpy as np

    drawn = [n for n in names if n in entries]
    for index, name in enumerate(drawn):
        entry = entries[name]
        mean = np.asarray(entry[f"mean_{metric}"])
        low, high = (np.asarray(v) for v in entry[f"{metric}_ci95"])
        if metric == "steps":  # an episode has at least one step: the normal band is cut at 0
            low = np.maximum(low, 0.0)
        episodes = np.arange(1, len(mean) + 1)
        color = color_of(name, index)
        ax.fill_between(episodes, low, high, color=color, alpha=0.18, linewidth=0)
        ax.plot(episodes, mean, color=color, linewidth=1.4, label=name)
    from matplotlib.ticker import MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(integer=True))  # episodes are whole numbers
    ax.set_title(title, fontsize=11, loc="left")
    ax.set_xlabel("Episode")
    ax.set_ylabel("Steps" if metric == "steps" else "Reward")
    if drawn and metric == "steps":
        cap = max(entries[n]["spec"].get("max_steps") or _CAPS.get(entries[n]["env"], 1000) for n in drawn)
        top = max(max(entries[n]["steps_ci95"][1]) for n in drawn)
        ax.set_ylim(0, min(cap, top) * 1.05 + 1)
    if drawn:
        last = max(len(entries[n]["mean_steps"]) for n in drawn)
        ax.set_xlim(1, last) if last > 1 else ax.set_xlim(0.5, 1.5)
        ax.legend(loc="best", fontsize=9, framealpha=0.85)
    ax.grid(True, alpha=0.3, linewidth=0.6)
    ax.spines[["top", "right"]].set_visible(False)


def _draw(figure: FigureSpec, entries: dict[str, Any]) -> bytes:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    columns = figure.columns
    rows = -(-len(figure.panels) // columns)
    fig = Figure(figsize=(figure.width * columns, 3.9 * rows), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(rows, columns, squeeze=False)
    for ax, (title, metric, names) in zip(axes.flat, figure.panels, strict=False):
        _panel(ax, title, metric, names, entries)
    runs = sorted({entries[n]["runs"] for _, _, names in figure.panels for n in names if n in entries})
    fig.suptitle(
        f"{figure.caption}\nmean over {'/'.join(map(str, runs))} runs; band: 95% CI of the mean", fontsize=10
    )
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120)
    return buffer.getvalue()


def _leftovers(entries: dict[str, Any], drawn: list[FigureSpec]) -> FigureSpec | None:
    """A figure for experiments no drawn paper figure shows (custom configs): one panel per env."""
    shown = {n for f in drawn for _, _, names in f.panels for n in names}
    rest = [n for n in entries if n not in shown]
    if not rest:
        return None
    panels = []
    for env in dict.fromkeys(entries[n]["env"] for n in rest):
        names = tuple(n for n in rest if entries[n]["env"] == env)
        panels.append((f"{env}: steps per episode", "steps", names))
        if env == SELF_DRIVING_CAR_ID:
            panels.append((f"{env}: reward per episode", "reward", names))
    return FigureSpec("experiments", "Experiments of this configuration", tuple(panels))


def write_figures(out: Path, entries: dict[str, Any]) -> list[Path]:
    """Draw each paper figure that has at least half of its assisted agents in ``entries``,
    and one more figure for the experiments none of those shows."""
    wanted = []
    for figure in FIGURES:
        assisted = {n for _, _, panel in figure.panels for n in panel if n not in ("UQL", "SC-UQL")}
        if 2 * len(assisted & entries.keys()) >= len(assisted):
            wanted.append(figure)
    extra = _leftovers(entries, wanted)
    if extra is not None:
        wanted.append(extra)
    paths = []
    for figure in wanted:
        path = inside(out, "figures", f"{figure.key}.png")
        write_atomic_bytes(path, _draw(figure, entries))
        paths.append(path)
    return paths
