"""``RulePolicy``: a ``.rdr`` knowledge base as advice for raw gymnasium observations.

For code outside rdrkit's own agents (a Stable-Baselines loop, a notebook): ``policy(obs)`` is
the advised action for one observation (None where the tree gives the no-advice conclusion or
no rule holds), ``policy.batch(obs_array)`` the actions for many at once (-1 for no advice),
on the NumPy batch classifier. The schema that turns observations into cases comes from the
knowledge base's header (its ``@feature`` and ``@conclusion`` lines), or is given.

A ``@kind multiple`` knowledge base advises a set of acceptable actions: ``policy.actions(obs)``
gives them (in the file order of the rules that concluded them), and ``policy(obs, q)``
chooses among them by the agent's Q-values for that observation (the highest; ties: the first),
or, without ``q``, takes the first. ``batch`` gives each row that first action, on the
MCRDR batch classifier (``rdrkit.classifier.MultiBatchClassifier``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rdrkit.engine import classify
from rdrkit.envs.schemas import PAPER_ENV_IDS, EnvSchema, schema_for, schema_from_header
from rdrkit.errors import RdrValueError
from rdrkit.kb import KnowledgeBase
from rdrkit.multiple import STOP, classify_all

__all__ = ["NO_ADVICE", "RulePolicy", "load_kb", "schema_of_kb"]

#: What ``RulePolicy.batch`` gives for an observation without advice.
NO_ADVICE = -1


def load_kb(kb: KnowledgeBase | str | Path) -> KnowledgeBase:
    """A knowledge base given as a value or a ``.rdr`` path (syntax errors are located)."""
    if isinstance(kb, KnowledgeBase):
        return kb
    from rdrkit.syntax import parse_file

    return parse_file(Path(kb))


def schema_of_kb(kb: KnowledgeBase, env_id: str | None = None) -> EnvSchema:
    """The schema a knowledge base is read with.

    The paper's environments have built-in schemas; any other environment's is the header's
    own (``@feature``/``@conclusion`` lines), else the one rdrkit knows for its ``@env``.
    """
    header = kb.header
    env = env_id or header.env
    if env in PAPER_ENV_IDS or (env is not None and not header.features):
        return schema_for(env)
    if header.features:
        return schema_from_header(header, env or "<header>")
    raise RdrValueError(
        f"{kb.source}: the header names no environment and declares no features; "
        "give a schema, or start the file with the header `rdrkit schema --env ID` prints"
    )


class RulePolicy:
    """The advice of ``kb`` for observations of the environment ``schema`` describes."""

    def __init__(self, kb: KnowledgeBase | str | Path, schema: EnvSchema | None = None) -> None:
        self.kb = load_kb(kb)
        self.schema = schema or schema_of_kb(self.kb)
        stop = STOP if self.kb.header.multiple else None
        unknown = [c for c in self.kb.conclusions() if c not in self.schema.conclusion_names and c != stop]
        if unknown:
            raise RdrValueError(
                f"{self.kb.source}: conclusion {unknown[0]!r} is not one of {self.schema.env_id}'s "
                f"({', '.join(self.schema.conclusion_names)})"
            )
        self._batch: Any = None

    def __call__(self, obs: Any, q: Any = None) -> int | None:
        """The advised action for one observation; None for no advice.

        ``q`` (the Q-values of the observation's state, one per action) chooses among a
        ``@kind multiple`` knowledge base's acceptable actions; a single one has one at most.
        """
        return self.advise(obs, q)[0]

    def actions(self, obs: Any) -> tuple[int, ...]:
        """Every acceptable action for one observation (one at most for single classification)."""
        if not self.kb.header.multiple:
            action = self.advise(obs)[0]
            return () if action is None else (action,)
        result = classify_all(self.kb, self.schema.case_from_observation(obs))
        return tuple(dict.fromkeys(a for c in result.advice if (a := self.schema.action_of(c)) is not None))

    def advise(self, obs: Any, q: Any = None) -> tuple[int | None, int | None]:
        """(advised action or None, the line of the rule that concluded, or None)."""
        if self.kb.header.multiple:
            return self._advise_multiple(obs, q)
        result = classify(self.kb, self.schema.case_from_observation(obs))
        node = result.classification_node
        line = node.line if node is not None else None
        if result.advice is None:
            return None, line
        return self.schema.action_of(result.advice), line

    def _advise_multiple(self, obs: Any, q: Any) -> tuple[int | None, int | None]:
        result = classify_all(self.kb, self.schema.case_from_observation(obs))
        acceptable = [(c, a) for c in result.advice if (a := self.schema.action_of(c)) is not None]
        if not acceptable:
            return None, None
        best = 0 if q is None else max(range(len(acceptable)), key=lambda i: (float(q[acceptable[i][1]]), -i))
        conclusion, action = acceptable[best]
        return action, self.kb.node_at(result.by_conclusion()[conclusion][0]).line

    def batch(self, obs: Any) -> Any:
        """The advised actions for a batch of observations (``NO_ADVICE`` where there is none).

        ``obs`` is ``(n, n_features)`` for a Box space, ``(n,)`` integers for a Discrete one.
        """
        import numpy as np

        from rdrkit.classifier import BatchClassifier

        arr = np.asarray(obs)
        if arr.ndim == 1:  # integers of a Discrete space: decode each one
            arr = np.array([self.schema.observation_values(int(v)) for v in arr], dtype=np.float64)
            arr = arr.reshape(len(obs), len(self.schema.features))
        if self.kb.header.multiple:
            return self._batch_multiple(arr)
        if self._batch is None:
            classifier = BatchClassifier(
                self.kb, self.schema.feature_names, categories=self.schema.categories
            )
            table = [
                NO_ADVICE if c == self.schema.no_advice else self.schema.action_of(c)
                for c in classifier.conclusions
            ]
            self._batch = (classifier, np.array(table + [NO_ADVICE], dtype=np.int64))
        classifier, actions = self._batch
        return actions[classifier.classify(arr.astype(np.float64))]

    def _batch_multiple(self, arr: Any) -> Any:
        """Each row's first acceptable action (as ``policy(obs)`` without Q-values): that of the
        first rule, in file order, that gives the row a conclusion meaning an action."""
        import numpy as np

        from rdrkit.classifier import MultiBatchClassifier

        if self._batch is None:
            classifier = MultiBatchClassifier(
                self.kb, self.schema.feature_names, categories=self.schema.categories
            )
            table = [
                NO_ADVICE if c in (STOP, self.schema.no_advice) else self.schema.action_of(c)
                for c in classifier.conclusions
            ]
            actions = np.array([NO_ADVICE if a is None else a for a in table] + [NO_ADVICE], dtype=np.int64)
            self._batch = (classifier, actions)
        classifier, actions = self._batch
        return actions[classifier.first(arr.astype(np.float64), actions[:-1] >= 0)]
