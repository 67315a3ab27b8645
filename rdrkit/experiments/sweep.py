"""``rdrkit sweep``: every setting of a sweep config computed, its claims checked, one sweep.json.

``DIR/results/`` is an ordinary results directory (manifest and chunks, so an interrupted
sweep resumes where it stopped, like ``reproduce``) holding every distinct experiment of the
sweep once (settings that leave an experiment unchanged share its runs);
``DIR/settings/<dir>/summary.json`` is each setting's summary; ``DIR/sweep.json`` holds each setting's params, claims and experiments'
summary numbers and depends only on the config and seeds (times, hosts and the scheduler go
to ``DIR/timings.json``); ``DIR/tables.md`` shows each setting's claims from it
(``rdrkit.experiments.sweep_tables``); ``DIR/figures/`` has the claims x settings heatmap and the
learning curves of each setting. ``DIR/sweep-manifest.json`` names the settings' directories;
everything read back from it is checked before it becomes a path.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import shutil
import sys
import time
from contextlib import closing
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from rdrkit.errors import RdrkitError

from .claims import CLAIM_IDS, check_claims
from .config import MAX_JOBS, check_sizes
from .progress import Progress, make_progress
from .runner import DEFAULT_BATCH_RUNS, DEFAULT_CHUNK_RUNS, DEFAULT_ENGINE, group_tasks, plan_chunks
from .store import ManifestError, OutputConflictError, ResultStore, check_name, inside, write_atomic_text
from .summary import summarise
from .sweep_config import SweepConfig

__all__ = ["SWEEP_MANIFEST", "SweepOutcome", "run_sweep", "sweep_document"]

SWEEP_MANIFEST = "sweep-manifest.json"


@dataclass(frozen=True)
class SweepOutcome:
    """What a sweep produced, and how much was computed or reused."""

    out: Path
    outputs: tuple[Path, ...]
    document: dict[str, Any]
    computed_runs: int
    reused_runs: int
    seconds: float


def _read_manifest(out: Path) -> dict[str, str] | None:
    """Setting directory -> setting name, as the last sweep into ``out`` left them (checked)."""
    path = inside(out, SWEEP_MANIFEST)
    if not path.exists():
        return None
    from rdrkit.fileio import read_text

    text = read_text(path)  # bounded, regular files only: a FIFO here must not hang the sweep
    try:
        data = json.loads(text)
    except ValueError as exc:
        raise ManifestError(
            path, getattr(exc, "lineno", 1), getattr(exc, "colno", 1), f"not valid JSON: {exc}"
        ) from None
    settings = data.get("settings") if isinstance(data, dict) else None
    if not isinstance(settings, dict):
        raise ManifestError(path, 1, 1, 'expected an object with a "settings" object')
    for directory, name in settings.items():
        check_name(directory, path, text)
        if not directory.startswith("s-") or not isinstance(name, str):
            raise ManifestError(path, 1, 1, f"{directory!r} is not a setting directory of rdrkit's")
    return settings


def _claim_out(out: Path, config: SweepConfig, force: bool) -> None:
    """Take ``out`` for this sweep: refuse other results unless ``force``; then drop stale settings."""
    if out.exists() and not out.is_dir():
        raise OutputConflictError(f"{out} exists and is not a directory")
    old = _read_manifest(out) if out.is_dir() else None
    wanted = {s.directory: s.name for s in config.settings}
    if old is None and out.is_dir() and any(out.iterdir()):
        raise OutputConflictError(f"{out} is not empty and holds no rdrkit sweep; choose another --out")
    stale = sorted(set(old or {}) - set(wanted))
    if stale and not force:
        names = ", ".join((old or {})[d] for d in stale)
        raise OutputConflictError(
            f"{out} holds settings of another sweep config ({names}); "
            "re-run with --force to replace them (matching finished runs are kept), or choose another --out"
        )
    for directory in stale:
        path = inside(out, "settings", directory)
        if path.is_dir():
            shutil.rmtree(path)
    out.mkdir(parents=True, exist_ok=True)
    document = {"format": 1, "settings": wanted}
    write_atomic_text(inside(out, SWEEP_MANIFEST), json.dumps(document, indent=1, sort_keys=True) + "\n")


def stored_name(spec: Any) -> str:
    """The name a spec's runs are stored under: its own name and a hash of everything else."""
    fields = {k: v for k, v in dataclasses.asdict(spec).items() if k != "name"}
    digest = hashlib.sha256(json.dumps(fields, sort_keys=True, default=str).encode()).hexdigest()
    return f"{spec.name}-{digest[:10]}"


def _family(spec: Any) -> tuple[str, str]:
    """Runs that may share one engine batch: one environment, rule users of one reading."""
    user = spec.user or ""
    if not user.startswith("rules:"):
        return spec.env, ""
    return spec.env, ("typeset" if "typeset/" in user else "") + user.partition("+")[2]


def _entry_numbers(entry: dict[str, Any]) -> dict[str, Any]:
    steps = entry["mean_steps"]
    head = steps[: max(1, len(steps) // 5)]
    return {
        "mean_interactions": entry["mean_interactions"],
        "interaction_pct": entry["interaction_pct"],
        "steps_all": round(sum(steps) / len(steps), 3),
        "steps_first_fifth": round(sum(head) / len(head), 3),
        "steps_last_tenth": entry["mean_steps_last_10pct"],
        "reward_all": round(sum(entry["mean_reward"]) / len(entry["mean_reward"]), 3),
        "run_mean_steps_se": entry.get("run_mean_steps_se", 0.0),
        "mean_steps": [round(s, 1) for s in steps],
    }


def sweep_document(config: SweepConfig, per_setting: list[dict[str, Any]]) -> dict[str, Any]:
    """The whole sweep.json object: the config, the claim ids, every setting's results."""
    return {"format": 1, "config": config.document(), "claim_ids": list(CLAIM_IDS), "settings": per_setting}


def run_sweep(
    config: SweepConfig,
    out: Path,
    *,
    jobs: int = 1,
    scheduler: str | None = None,
    force: bool = False,
    chunk_runs: int = DEFAULT_CHUNK_RUNS,
    batch_runs: int = DEFAULT_BATCH_RUNS,
    engine: str = DEFAULT_ENGINE,
    progress: Progress | None = None,
    figures: bool = True,
) -> SweepOutcome:
    """Compute what is missing of every setting in ``out``, then write sweep.json, figures, timings."""
    from .executors import run_local, run_on_dask

    began = time.perf_counter()
    out = Path(out)
    if not config.settings:
        raise RdrkitError(f"{config.source}: the sweep has no setting")
    check_sizes(tuple(spec for setting in config.settings for spec in setting.specs))
    if not 1 <= jobs <= MAX_JOBS:
        raise RdrkitError(f"--jobs is from 1 to {MAX_JOBS}, not {jobs}")
    _claim_out(out, config, force)
    progress = progress or make_progress()
    # every distinct spec once, in one store: settings that share an experiment share its runs
    unique: dict[str, Any] = {}
    names: list[dict[str, str]] = []
    for setting in config.settings:
        names.append({})
        for spec in setting.specs:
            key = stored_name(spec)
            unique.setdefault(key, replace(spec, name=key))
            names[-1][spec.name] = key
    store = ResultStore(inside(out, "results"), tuple(unique.values()), engine)
    store.prepare(force=force)
    chunks, reused = plan_chunks(store, chunk_runs)
    computed = sum(len(c.runs) for c in chunks)
    tasks = []
    for family in dict.fromkeys(_family(c.spec) for c in chunks):  # rule users of one reading per batch
        tasks += group_tasks([c for c in chunks if _family(c.spec) == family], jobs, batch_runs)
    tasks.sort(key=lambda task: -task.cost)  # largest first: the workers end together
    progress.begin(tasks, reused, f"the Dask scheduler at {scheduler}" if scheduler else jobs)
    payloads = [(engine, [(c.spec, list(c.runs)) for c in task.chunks]) for task in tasks]
    runner = run_on_dask(payloads, scheduler) if scheduler else run_local(payloads, jobs)
    timings: list[dict[str, Any]] = []
    from .pipeline import _interrupt_on_sigterm

    previous = _interrupt_on_sigterm()  # a killed job cleans up as Ctrl-C does: workers stop
    try:
        with closing(runner) as finished:  # an interruption stops the workers before the count
            for i, (results, timing) in finished:
                task = tasks[i]
                for chunk, result in zip(task.chunks, results, strict=True):
                    store.save(chunk.spec.name, result)
                progress.finished(task, timing["wall_seconds"])
                timings.append({"batch": task.label(), "runs": task.runs, **timing})
    except KeyboardInterrupt:
        progress.close()
        saved = store.reusable_runs()  # what the resume will reuse, counted the same way
        print(
            f"interrupted: {saved} finished runs are saved in {store.out}; run the same command again to resume",
            file=sys.stderr,
        )
        raise
    finally:
        progress.close()
        if previous is not None:
            import signal

            signal.signal(signal.SIGTERM, previous)
    from .summary import summary_document, write_summary

    per_setting, outputs = [], []
    loaded: dict[str, Any] = {}
    for setting, stored in zip(config.settings, names, strict=True):
        entries = {}
        for spec in setting.specs:
            key = stored[spec.name]
            if key not in loaded:
                loaded[key] = store.load(key)
            entries[spec.name] = summarise(spec, loaded[key])
        claims = check_claims(entries)
        write_summary(inside(out, "settings", setting.directory), summary_document(entries, claims))
        per_setting.append(
            {
                "name": setting.name,
                "directory": setting.directory,
                "params": setting.params,
                "claims": [c.record() for c in claims],
                "claims_hold": f"{sum(c.holds for c in claims)} of {len(claims)}",
                "experiments": {name: _entry_numbers(e) for name, e in entries.items()},
            }
        )
    document = sweep_document(config, per_setting)
    path = inside(out, "sweep.json")
    write_atomic_text(path, json.dumps(document, indent=1, allow_nan=False) + "\n")
    outputs.append(path)
    from .sweep_figures import write_sweep_figures
    from .sweep_tables import write_sweep_tables

    outputs.append(write_sweep_tables(out, document))

    if figures:
        outputs += write_sweep_figures(out, document)
    seconds = time.perf_counter() - began
    where = {"scheduler": scheduler} if scheduler else {"jobs": jobs}
    record = {
        **where,
        "source": config.source,
        "wall_seconds": round(seconds, 2),
        "cpu_seconds": round(sum(t["cpu_seconds"] for t in timings), 2),
        "computed_runs": computed,
        "reused_runs": reused,
        "tasks": len(timings),
        "batches": timings,
    }
    write_atomic_text(inside(out, "timings.json"), json.dumps(record, indent=1) + "\n")
    return SweepOutcome(out, tuple(outputs), document, computed, reused, seconds)
