"""The sweep's figures: which claims hold in which setting, and each setting's learning curves.

``figures/claims.png`` is a grid of claims (rows) by settings (columns): green where the
claim holds, red where it does not, grey where the setting lacks its experiments.
``figures/curves-<dir>.png`` draws, per setting, the mean steps per episode of its
experiments, one panel per figure of the paper that it has experiments of.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

from .figures import color_of
from .paper import FIGURES
from .store import inside, write_atomic_bytes

__all__ = ["write_sweep_figures"]


def _png(fig: Any, dpi: int = 110) -> bytes:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    return buffer.getvalue()


def _heatmap(document: dict[str, Any]) -> bytes:
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.colors import ListedColormap
    from matplotlib.figure import Figure

    settings = document["settings"]
    ids = [i for i in document["claim_ids"] if any(i in {c["id"] for c in s["claims"]} for s in settings)]
    grid = np.full((len(ids), len(settings)), 0.5)
    for col, setting in enumerate(settings):
        for claim in setting["claims"]:
            if claim["id"] in ids:
                grid[ids.index(claim["id"]), col] = 1.0 if claim["holds"] else 0.0
    fig = Figure(figsize=(max(7.0, 2.6 + 0.42 * len(settings)), 1.6 + 0.32 * len(ids)), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    ax.imshow(grid, cmap=ListedColormap(["#d9534f", "#cccccc", "#5cb85c"]), vmin=0, vmax=1, aspect="auto")
    ax.set_yticks(range(len(ids)), ids, fontsize=8)
    ax.set_xticks(range(len(settings)), [s["name"] for s in settings], rotation=60, ha="right", fontsize=7)
    ax.set_xticks(np.arange(-0.5, len(settings)), minor=True)
    ax.set_yticks(np.arange(-0.5, len(ids)), minor=True)
    ax.grid(which="minor", color="white", linewidth=1.2)
    ax.tick_params(which="minor", length=0)
    held = [f"{s['claims_hold']}" for s in settings]
    ax.set_title("The paper's claims by setting (green: holds, red: does not, grey: not run)", fontsize=9)
    top = ax.secondary_xaxis("top")
    top.set_xticks(range(len(settings)), held, fontsize=6)
    return _png(fig)


def _curves(name: str, experiments: dict[str, Any]) -> bytes:
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    panels = []
    for figure in FIGURES:
        for title, metric, names in figure.panels:
            drawn = [n for n in names if n in experiments]
            if metric == "steps" and drawn and len(drawn) > (1 if "UQL" in drawn[0] else 0):
                panels.append((f"{figure.caption.split(':')[0]} {title}".strip(), drawn))
    if not panels:
        panels = [("steps per episode", list(experiments))]
    columns = min(3, len(panels))
    rows = -(-len(panels) // columns)
    fig = Figure(figsize=(5.0 * columns, 3.3 * rows), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(rows, columns, squeeze=False)
    for ax in axes.flat[len(panels) :]:
        ax.set_visible(False)
    for ax, (title, drawn) in zip(axes.flat, panels, strict=False):
        for index, n in enumerate(drawn):
            steps = np.asarray(experiments[n]["mean_steps"])
            ax.plot(np.arange(1, len(steps) + 1), steps, color=color_of(n, index), linewidth=1.2, label=n)
        ax.set_title(title, fontsize=9, loc="left")
        ax.set_xlabel("Episode", fontsize=8)
        ax.set_ylabel("Steps", fontsize=8)
        ax.legend(fontsize=7, framealpha=0.85)
        ax.grid(True, alpha=0.3, linewidth=0.6)
    fig.suptitle(f"setting: {name} (mean steps per episode over runs)", fontsize=10)
    return _png(fig, dpi=72)  # one per setting: kept small


def write_sweep_figures(out: Path, document: dict[str, Any]) -> list[Path]:
    """Write the heatmap and every setting's curves; returns their paths."""
    paths = [inside(out, "figures", "claims.png")]
    write_atomic_bytes(paths[0], _heatmap(document))
    for setting in document["settings"]:
        path = inside(out, "figures", f"curves-{setting['directory']}.png")
        write_atomic_bytes(path, _curves(setting["name"], setting["experiments"]))
        paths.append(path)
    return paths
