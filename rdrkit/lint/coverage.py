"""How a knowledge base behaves on states an environment really reaches (``validate --env``).

Rolls the live gymnasium environment out with a seeded uniformly random policy, classifies
every visited state, and counts per rule how often it was evaluated, fired (its condition
held) and gave the answer; the distribution of conclusions; and the share of states that get
advice. Also compares the environment's observation space with the schema the rules are
checked against. Imports gymnasium (and so numpy): only ``validate`` comes here.

The states are classified together by the batch classifier (``rdrkit.classifier``), whose
walk yields the per-rule counts. A tree that reads a feature the environment lacks goes
through ``rdrkit.engine.classify`` state by state instead: which states such a rule makes
unclassifiable depends on what the engine reads before it stops, and the engine is the
reference for that.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from rdrkit.conditions import features_read
from rdrkit.errors import MissingFeatureError
from rdrkit.kb import Case, KnowledgeBase

if TYPE_CHECKING:
    import numpy as np

    from rdrkit.envs.schemas import EnvSchema

__all__ = [
    "RuleCoverage",
    "Coverage",
    "sample_states",
    "sample_observations",
    "live_mismatches",
    "coverage",
    "render_coverage",
]


@dataclass(frozen=True)
class RuleCoverage:
    """One rule's counts over the sample: evaluated, fired (held), answered (classification node)."""

    path: str
    line: int | None
    conclusion: str
    evaluated: int
    fired: int
    answered: int


@dataclass(frozen=True)
class Coverage:
    """The coverage report of one knowledge base on one environment."""

    env_id: str
    seed: int
    states: int
    rules: tuple[RuleCoverage, ...]
    conclusions: tuple[tuple[str, int], ...]
    advised: int
    failed: int = 0
    failure: str | None = None
    live: tuple[str, ...] = field(default=())

    @property
    def advice_share(self) -> float:
        return self.advised / self.states if self.states else 0.0

    def to_dict(self) -> dict[str, Any]:
        return {
            "env": self.env_id,
            "seed": self.seed,
            "states": self.states,
            "policy": "uniform random",
            "advised": self.advised,
            "advice_share": self.advice_share,
            "unclassifiable": self.failed,
            "unclassifiable_reason": self.failure,
            "conclusions": dict(self.conclusions),
            "rules": [r.__dict__ for r in self.rules],
            "observation_space_mismatches": list(self.live),
        }


def _make(env_id: str) -> Any:
    import rdrkit  # noqa: F401  (registers rdrkit's environments when gymnasium loads)
    from rdrkit.envs import register_envs
    from rdrkit.envs.modules import import_for
    from rdrkit.gym_make import make

    register_envs()
    import_for(env_id)  # refuses a module nobody named on the command line
    return make(env_id)


def sample_observations(env_id: str, n: int, seed: int = 0) -> np.ndarray:
    """``n`` observations (rows) visited by a uniformly random policy, seeded.

    Each row is the schema's feature values (a Discrete observation decoded, as rules see it).
    """
    import numpy as np

    from rdrkit.envs.schemas import schema_for

    schema = schema_for(env_id)
    env = _make(env_id)
    try:
        env.action_space.seed(seed)
        obs, _ = env.reset(seed=seed)
        out: list[list[float]] = []
        while len(out) < n:
            out.append(schema.observation_values(obs))
            obs, _, terminated, truncated, _ = env.step(env.action_space.sample())
            if terminated or truncated:
                obs, _ = env.reset()
        return np.array(out, dtype=np.float64).reshape(n, len(out[0]) if out else len(schema.features))
    finally:
        env.close()


def sample_states(env_id: str, n: int, seed: int = 0) -> list[Case]:
    """``n`` states visited by a uniformly random policy, seeded (the same seed, the same states)."""
    from rdrkit.envs.schemas import schema_for

    schema = schema_for(env_id)
    return [schema.case_from_observation(row) for row in sample_observations(env_id, n, seed).tolist()]


def live_mismatches(env_id: str) -> tuple[str, ...]:
    """Where the live observation space disagrees with the schema's features and ranges."""
    from rdrkit.envs.schemas import schema_for

    schema = schema_for(env_id)
    env = _make(env_id)
    try:
        space = env.observation_space
        if not hasattr(space, "low"):
            return ()  # a Discrete observation: decoded by the schema, no bounds to compare
        low, high = [float(x) for x in space.low.ravel()], [float(x) for x in space.high.ravel()]
    finally:
        env.close()
    if len(low) != len(schema.features):
        return (f"the observation has {len(low)} values, the schema {len(schema.features)} features",)
    out = []
    for spec, lo, hi in zip(schema.features, low, high, strict=False):
        want = (0.0, 1.0) if spec.type == "bool" else (spec.low, spec.high)
        if not (math.isfinite(lo) and math.isfinite(hi)):
            continue  # an unbounded component: the schema's range is a working range by design
        if (
            want[0] is not None
            and want[1] is not None
            and (abs(want[0] - lo) > 1e-6 or abs(want[1] - hi) > 1e-6)
        ):
            out.append(f"{spec.name}: observation space [{lo:g}, {hi:g}], schema [{want[0]:g}, {want[1]:g}]")
    return tuple(out)


@dataclass
class _Counts:
    """Per-path counts and the conclusions' distribution, as the two classifiers fill them."""

    evaluated: Counter[str] = field(default_factory=Counter)
    fired: Counter[str] = field(default_factory=Counter)
    answered: Counter[str] = field(default_factory=Counter)
    conclusions: Counter[str] = field(default_factory=Counter)
    advised: int = 0
    failed: int = 0
    failure: str | None = None


def coverage(kb: KnowledgeBase, env_id: str, states: int = 2000, seed: int = 0) -> Coverage:
    """The coverage report of ``kb`` on ``states`` sampled states of ``env_id``."""
    from rdrkit.envs.schemas import schema_for
    from rdrkit.multiple import require_single

    require_single(kb, "the coverage report")

    schema = schema_for(env_id)
    obs = sample_observations(env_id, states, seed)
    if obs.shape[1] != len(schema.features):
        schema.case_from_observation(obs[0])  # raises the schema's own, clear error
    reads = {f for _, node in kb.nodes() for f in features_read(node.condition)}
    if reads <= set(schema.feature_names):
        counts = _by_batch(kb, schema, obs)
    else:
        counts = _by_engine(kb, [schema.case_from_observation(row) for row in obs.tolist()])
    rules = tuple(
        RuleCoverage(
            path,
            node.line,
            node.conclusion,
            counts.evaluated[path],
            counts.fired[path],
            counts.answered[path],
        )
        for path, node in kb.nodes()
    )
    return Coverage(
        env_id,
        seed,
        states,
        rules,
        tuple(counts.conclusions.most_common()),
        counts.advised,
        counts.failed,
        counts.failure,
        live_mismatches(env_id),
    )


def _by_batch(kb: KnowledgeBase, schema: EnvSchema, obs: np.ndarray) -> _Counts:
    import numpy as np

    from rdrkit.classifier import BatchClassifier, feature_columns

    batch = BatchClassifier(kb, schema.feature_names, categories=schema.categories)
    routing = batch.route(feature_columns(schema.features, obs))
    counts = _Counts()
    answered = routing.answered
    for i, path in enumerate(batch.paths):
        counts.evaluated[path] = int(routing.evaluated[i])
        counts.fired[path] = int(routing.fired[i])
        if answered[i]:
            counts.answered[path] = int(answered[i])
    labels = [kb.node_at(p).conclusion for p in batch.paths] + ["(no rule held)"]
    # In order of first appearance, as counting state by state would list ties.
    kinds, first, n = np.unique(routing.node, return_index=True, return_counts=True)
    for k, _, m in sorted(zip(kinds.tolist(), first.tolist(), n.tolist(), strict=True), key=lambda t: t[1]):
        counts.conclusions[labels[k]] += m
        if k >= 0 and labels[k] != kb.no_advice:
            counts.advised += m
    return counts


def _by_engine(kb: KnowledgeBase, cases: list[Case]) -> _Counts:
    from rdrkit.engine import classify

    counts = _Counts()
    for case in cases:
        try:
            result = classify(kb, case)
        except MissingFeatureError as exc:
            counts.failed += 1
            counts.failure = counts.failure or str(exc)
            continue
        for step in result.trace:
            counts.evaluated[step.path] += 1
            counts.fired[step.path] += step.held
        if result.classification_path is not None:
            counts.answered[result.classification_path] += 1
        counts.conclusions[result.conclusion or "(no rule held)"] += 1
        counts.advised += result.advice is not None
    return counts


def render_coverage(cov: Coverage, file: str) -> str:
    """The coverage report as a few aligned text tables."""
    n = cov.states or 1
    lines = [
        f"coverage of {file} on {cov.env_id}: {cov.states} states, uniform random policy, seed {cov.seed}"
    ]
    for problem in cov.live:
        lines.append(f"  observation space differs from the schema: {problem}")
    lines.append(f"  states with advice: {cov.advised} ({100 * cov.advised / n:.1f}%)")
    if cov.failed:
        lines.append(f"  states that could not be classified: {cov.failed} ({cov.failure})")
    lines.append("  conclusions:")
    for name, count in cov.conclusions:
        lines.append(f"    {name:<16} {count:>7}  {100 * count / n:5.1f}%")
    lines.append("  rules:        line  conclusion        evaluated     fired  answered")
    for r in cov.rules:
        flag = "  never fired" if r.fired == 0 else ""
        lines.append(
            f"    {r.path or '(root)':<10} {r.line or '-':>4}  {r.conclusion:<16} {r.evaluated:>9} "
            f"{r.fired:>9} {r.answered:>9}{flag}"
        )
    return "\n".join(lines) + "\n"
