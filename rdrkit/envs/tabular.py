"""The tabular agents' state index for any schema, from the header's ranges, values and bins.

Each feature is cut into bins and the index is mixed-radix, the first feature most
significant (``rdrkit.envs.Discretiser``): a number feature with ``bins=N`` gets ``N``
equal-width bins over its range; one with a ``{...}`` set of evenly spaced values and no
``bins`` one bin per value; any other number feature ``DEFAULT_BINS``; a Boolean two; a
category one per value (its code). A
single integer observation (a ``Discrete`` space) is decoded into the features first, so
Taxi's 500 states keep their own numbering.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from rdrkit.envs.discretisers import Discretiser
from rdrkit.envs.schemas import EnvSchema
from rdrkit.errors import RdrValueError
from rdrkit.kb import FeatureSpec

__all__ = ["DEFAULT_BINS", "SchemaDiscretiser", "schema_discretiser"]

#: The bins of a number feature whose header gives neither ``bins=N`` nor a set of values.
DEFAULT_BINS = 10
# More states than this make a Q-table too large to be worth training (x actions, float64).
_MAX_STATES = 10_000_000


@dataclass(frozen=True)
class SchemaDiscretiser(Discretiser):
    """A ``Discretiser`` that also takes one integer observation, decoded by the schema."""

    schema: EnvSchema | None = None

    def index(self, obs: np.ndarray) -> np.ndarray | int:
        if np.ndim(obs) == 0 and self.schema is not None:
            obs = np.array(self.schema.observation_values(int(obs)))
        return super().index(obs)


def _cut(env_id: str, f: FeatureSpec) -> tuple[int, float, float]:
    """(radix, low, width) of one feature."""
    if f.type == "bool":
        return 2, -0.5, 1.0
    if f.categories is not None:  # the codes 0, 1, ... of its values, one bin each
        return len(f.categories), -0.5, 1.0
    if f.bins is None and f.values:
        values = sorted(f.values)
        if len(values) == 1:
            return 1, values[0] - 0.5, 1.0
        step = values[1] - values[0]
        if any(abs((b - a) - step) > 1e-9 * max(1.0, abs(step)) for a, b in itertools.pairwise(values)):
            raise RdrValueError(
                f"{env_id}: the values of {f.name!r} are not evenly spaced; give it bins=N for the tabular agents"
            )
        return len(values), values[0] - step / 2, step
    if f.low is None or f.high is None:
        raise RdrValueError(
            f"{env_id}: {f.name!r} has no range; the tabular agents need one ([low, high] on its @feature line)"
        )
    bins = f.bins or DEFAULT_BINS
    width = (f.high - f.low) / bins if f.high > f.low else 1.0
    return bins, f.low, width


def schema_discretiser(schema: EnvSchema) -> SchemaDiscretiser:
    """The discretiser the header's features give (see the module docstring)."""
    cuts = [_cut(schema.env_id, f) for f in schema.features]
    radices = tuple(c[0] for c in cuts)
    states = int(np.prod(radices, dtype=object))
    if states > _MAX_STATES:
        raise RdrValueError(
            f"{schema.env_id}: {' x '.join(map(str, radices))} = {states:,} states is too many for a Q-table; "
            "give fewer bins (bins=N on the @feature lines)"
        )
    return SchemaDiscretiser(
        schema.env_id,
        radices,
        tuple(c[1] for c in cuts),
        tuple(c[2] for c in cuts),
        schema.n_actions,
        schema,
    )
