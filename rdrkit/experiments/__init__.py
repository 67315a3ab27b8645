"""The paper's experiments: configs, chunked parallel runs with resume, and their outputs.

``load_config`` reads a TOML config into ``ExperimentSpec`` values; ``paper_specs`` is the
paper's list; ``run_experiments`` computes what is missing in an output directory and writes
``summary.json`` (with the paper's claims checked), ``episodes.csv``, ``tables.md`` and ``figures/*.png`` there.
"""

from __future__ import annotations

from .claims import CLAIM_IDS, Claim, check_claims
from .config import ConfigError, ExperimentConfig, QuickSettings, load_config, parse_config
from .paper import FIGURES, GROUPS, PAPER_INTERACTIONS, TABLES, paper_specs
from .pipeline import Outcome, default_jobs, run_experiments, write_outputs
from .store import OutputConflictError, ResultStore

__all__ = [
    "ConfigError",
    "ExperimentConfig",
    "QuickSettings",
    "load_config",
    "parse_config",
    "CLAIM_IDS",
    "Claim",
    "check_claims",
    "FIGURES",
    "GROUPS",
    "PAPER_INTERACTIONS",
    "TABLES",
    "paper_specs",
    "Outcome",
    "default_jobs",
    "run_experiments",
    "write_outputs",
    "OutputConflictError",
    "ResultStore",
]
