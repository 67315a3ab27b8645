"""Schemas from gymnasium spaces: one feature per observation component, one conclusion per action.

A ``Box`` observation gives one number feature per component, ranged by the space's bounds;
an infinite bound gets a working range (``DEFAULT_WORKING_RANGE`` unless a names file or the
catalogue gives one), because rules and the tabular bins need a finite one. A ``Discrete``
observation is one integer feature, or several decoded mixed-radix when the catalogue or a
names file gives their sizes (Taxi's row, column, passenger, destination). The action space
must be ``Discrete``. Names come from a names file, else the catalogue, else ``x0..xn`` and
``ACTION-0..n``.

A names file is TOML::

    features = ["x", "v"]           # one per observation component (or decoded feature)
    actions = ["LEFT", "RIGHT"]     # one per action
    [ranges]                        # working ranges, for unbounded components or to narrow any
    v = [-2, 2]
    [bins]                          # the tabular agents' bins per feature
    x = 6
    [sizes]                         # a Discrete observation decoded into several features
    [descriptions]
    x = "the cart's position"
    [categories]                    # a Discrete component's values by name (value i is the i-th)
    colour = ["red", "green", "blue"]

A ``Tuple`` of ``Discrete`` spaces, or a ``MultiDiscrete`` one, gives one feature per
component (Blackjack's player sum, dealer card and usable ace). A component whose values the
catalogue or the names file names is a category feature; a two-valued one the catalogue calls
Boolean is a bool.
"""

from __future__ import annotations

import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rdrkit import tomltext
from rdrkit.envs.catalogue import CATALOGUE, TAXI_ALIASES
from rdrkit.envs.schemas import EnvSchema
from rdrkit.errors import RdrValueError
from rdrkit.fileio import read_bytes
from rdrkit.kb import ConclusionSpec, FeatureSpec

__all__ = ["DEFAULT_WORKING_RANGE", "Names", "gym_schema", "load_names", "schema_from_env"]

#: The range given to a component whose space bound is infinite, when nothing else gives one.
DEFAULT_WORKING_RANGE = (-10.0, 10.0)
# A Discrete observation with at most this many values gets a {...} set; larger ones a range.
_MAX_VALUE_SET = 16
_FEATURE = re.compile(r"^[a-z][a-z0-9_]*(?:-[a-z0-9_]+)*$")
_CONCLUSION = re.compile(r"^[A-Z][A-Z0-9_]*(?:-[A-Z0-9_]+)*(?: [A-Z][A-Z0-9_]*(?:-[A-Z0-9_]+)*)*$")
_KEYWORDS = {"IF", "AND", "OR", "NOT", "TRUE", "FALSE"}


@dataclass(frozen=True)
class Names:
    """What a names file says (every part optional)."""

    features: tuple[str, ...] | None = None
    actions: tuple[str, ...] | None = None
    ranges: dict[str, tuple[float, float]] = field(default_factory=dict)
    bins: dict[str, int] = field(default_factory=dict)
    sizes: dict[str, int] = field(default_factory=dict)
    descriptions: dict[str, str] = field(default_factory=dict)
    categories: dict[str, tuple[str, ...]] = field(default_factory=dict)


def load_names(path: str | Path) -> Names:
    """Read and check a names file; mistakes are ``RdrValueError`` naming the file and the key."""
    where = str(path)
    try:
        data = tomltext.loads(read_bytes(path).decode("utf-8"))
    except UnicodeDecodeError:
        raise RdrValueError(f"{where}: not UTF-8 text (save the names file as UTF-8)") from None
    except tomllib.TOMLDecodeError as exc:
        raise RdrValueError(f"{where}: not valid TOML: {exc}") from None
    unknown = set(data) - {"features", "actions", "ranges", "bins", "sizes", "descriptions", "categories"}
    if unknown:
        raise RdrValueError(
            f"{where}: unknown key {sorted(unknown)[0]!r} "
            "(known: features, actions, ranges, bins, sizes, descriptions, categories)"
        )

    def names(key: str, pattern: re.Pattern[str], what: str) -> tuple[str, ...] | None:
        value = data.get(key)
        if value is None:
            return None
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise RdrValueError(f"{where}: {key!r} must be a list of strings")
        for v in value:
            if not pattern.match(v) or v in _KEYWORDS:
                raise RdrValueError(f"{where}: {key}: {v!r} is not {what}")
        if len(set(value)) != len(value):
            raise RdrValueError(f"{where}: {key!r} names something twice")
        return tuple(value)

    def table(key: str, check: Any, what: str) -> dict:
        value = data.get(key, {})
        if not isinstance(value, dict):
            raise RdrValueError(f"{where}: [{key}] must be a table")
        for k, v in value.items():
            if not check(v):
                raise RdrValueError(f"{where}: {key}.{k} must be {what}, not {v!r}")
        return value

    def is_range(v: Any) -> bool:
        ok = isinstance(v, list) and len(v) == 2 and all(_real(x) for x in v)
        return ok and v[0] < v[1]

    return Names(
        names("features", _FEATURE, "a feature name (lower case, digits, '_', '-' inside)"),
        names("actions", _CONCLUSION, "a conclusion (upper-case words such as PUSH LEFT)"),
        {k: (float(v[0]), float(v[1])) for k, v in table("ranges", is_range, "[low, high]").items()},
        table("bins", lambda v: _whole(v), "a whole number >= 1"),
        table("sizes", lambda v: _whole(v), "a whole number >= 1"),
        table("descriptions", lambda v: isinstance(v, str), "a string"),
        {
            k: tuple(v)
            for k, v in table(
                "categories",
                _category_names,
                "a list of distinct category names (lower case, not true/false)",
            ).items()
        },
    )


def _category_names(v: Any) -> bool:
    return (
        isinstance(v, list)
        and len(v) >= 1
        and all(isinstance(x, str) and _FEATURE.match(x) and x not in ("true", "false") for x in v)
        and len(set(v)) == len(v)
    )


def _real(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def _whole(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool) and v >= 1


def _bound(value: float, dtype: Any) -> float:
    """A space bound as the shortest decimal that is still that bound in the space's dtype."""
    import numpy as np

    if np.dtype(dtype) == np.float32:
        return float(np.format_float_positional(np.float32(value), unique=True, trim="-"))
    return float(value)


def _make(env_id: str) -> Any:
    from rdrkit.envs import register_envs
    from rdrkit.envs.modules import import_for
    from rdrkit.gym_make import make

    register_envs()
    import_for(env_id)  # refuses a module nobody named on the command line
    return make(env_id)


def registered_spec(env_id: str) -> Any:
    """gymnasium's ``EnvSpec`` for ``env_id`` (None: not registered).

    ``module:Id`` imports ``module`` first, as ``gymnasium.make`` does, for an env of one's
    own that registers itself when imported (docs/environments.md), but only when the user
    named it on the command line (``rdrkit.envs.modules``): a rule file's ``@env`` never runs code.
    """
    import gymnasium

    from rdrkit.envs import register_envs
    from rdrkit.envs.modules import import_for

    register_envs()
    return gymnasium.registry.get(import_for(env_id))


def gym_schema(env_id: str) -> EnvSchema | None:
    """The schema of a registered gymnasium id from its spaces (None: gymnasium has no such id)."""
    if registered_spec(env_id) is None:
        return None
    return schema_from_env(env_id)


def schema_from_env(env_id: str, names: Names | None = None) -> EnvSchema:
    """The schema of ``env_id`` from its live spaces, named by ``names`` or the catalogue."""
    import gymnasium

    try:
        env = _make(env_id)
    except (gymnasium.error.Error, ImportError) as exc:
        raise RdrValueError(f"gymnasium cannot make {env_id!r}: {exc}") from None
    try:
        return schema_from_spaces(env_id, env.observation_space, env.action_space, names)
    finally:
        env.close()


def schema_from_spaces(
    env_id: str, obs_space: Any, action_space: Any, names: Names | None = None
) -> EnvSchema:
    """The schema for these spaces (see the module docstring)."""
    from gymnasium import spaces

    names = names or Names()
    entry = CATALOGUE.get(env_id) or CATALOGUE.get(TAXI_ALIASES.get(env_id, ""))
    if not isinstance(action_space, spaces.Discrete):
        raise RdrValueError(f"{env_id}: the action space is {action_space}; rules need a Discrete one")
    if int(action_space.start) != 0:
        raise RdrValueError(
            f"{env_id}: the actions start at {action_space.start}; rdrkit needs them to start at 0"
        )
    if isinstance(obs_space, spaces.Box) and len(obs_space.shape) == 1:
        features = _box_features(env_id, obs_space, names, entry)
    elif isinstance(obs_space, spaces.Discrete):
        features = _discrete_features(env_id, obs_space, names, entry)
    elif _components(obs_space) is not None:
        features = _component_features(env_id, _components(obs_space) or [], names, entry)
    else:
        raise RdrValueError(
            f"{env_id}: the observation space is {obs_space}; rdrkit reads a flat Box, a Discrete "
            "one, a MultiDiscrete one or a Tuple of Discrete ones"
        )
    n = int(action_space.n)
    # ACTION-0, not ACTION 0: a conclusion's words start with a letter (docs/language.md)
    default_actions = (
        tuple(c.name for c in entry.conclusions) if entry else tuple(f"ACTION-{i}" for i in range(n))
    )
    actions = names.actions or default_actions
    if len(actions) != n:
        raise RdrValueError(f"{env_id} has {n} actions, but {len(actions)} action names were given")
    texts = {c.name: c.description for c in entry.conclusions} if entry and not names.actions else {}
    conclusions = tuple(ConclusionSpec(a, i, texts.get(a)) for i, a in enumerate(actions))
    description = entry.description if entry else None
    return EnvSchema(env_id, features, conclusions, description=description)


def _named(
    env_id: str, count: int, names: Names, entry: Any
) -> tuple[tuple[str, ...], dict[str, FeatureSpec]]:
    known = {f.name: f for f in entry.features} if entry else {}
    chosen = names.features or (tuple(known) if entry else tuple(f"x{i}" for i in range(count)))
    if len(chosen) != count:
        raise RdrValueError(
            f"{env_id}: the observation has {count} components, but {len(chosen)} feature names were given"
        )
    for table in (names.ranges, names.bins, names.sizes, names.descriptions, names.categories):
        for key in table:
            if key not in chosen:
                raise RdrValueError(f"{env_id}: the names file sets {key!r}, which is not a feature")
    return chosen, known


def _box_features(env_id: str, space: Any, names: Names, entry: Any) -> tuple[FeatureSpec, ...]:
    chosen, known = _named(env_id, space.shape[0], names, entry)
    out = []
    for i, name in enumerate(chosen):
        base = known.get(name)
        low, high = float(space.low[i]), float(space.high[i])
        if name in names.ranges:
            low, high = names.ranges[name]
        else:
            # The catalogue's range for an unbounded side (its number features all have both
            # bounds; a side it leaves open gets the default working range's).
            low_fallback, high_fallback = DEFAULT_WORKING_RANGE
            if base is not None and base.low is not None:
                low_fallback = base.low
            if base is not None and base.high is not None:
                high_fallback = base.high
            low = _bound(low, space.dtype) if math.isfinite(low) else float(low_fallback)
            high = _bound(high, space.dtype) if math.isfinite(high) else float(high_fallback)
        text = names.descriptions.get(name, base.description if base else None)
        bins = names.bins.get(name, base.bins if base else None)
        out.append(FeatureSpec(name, "number", low, high, None, text, None, bins))
    return tuple(out)


def _discrete_features(env_id: str, space: Any, names: Names, entry: Any) -> tuple[FeatureSpec, ...]:
    n, start = int(space.n), int(space.start)
    count = len(names.features) if names.features else (len(entry.features) if entry else 1)
    chosen, known = _named(env_id, count, names, entry)
    if count == 1:
        name = chosen[0]
        if name in names.categories or (name in known and known[name].categories is not None):
            return (_integer_feature(env_id, name, n, start, names, known.get(name)),)
        text = names.descriptions.get(name, known[name].description if name in known else None)
        if n <= _MAX_VALUE_SET:
            values = tuple(float(start + i) for i in range(n))
            return (FeatureSpec(name, "number", float(start), float(start + n - 1), values, text),)
        return (FeatureSpec(name, "number", float(start), float(start + n - 1), None, text, None, n),)
    sizes = []
    for name in chosen:
        base = known.get(name)
        named = names.categories.get(name) or (base.categories if base is not None else None)
        size = (
            names.sizes.get(name) or len(named or ()) or (len(base.values or ()) if base is not None else 0)
        )
        if not size:
            raise RdrValueError(f"{env_id}: give [sizes] {name} = N to decode the integer observation")
        sizes.append(size)
    if math.prod(sizes) != n or start != 0:
        raise RdrValueError(
            f"{env_id}: the sizes {' x '.join(map(str, sizes))} = {math.prod(sizes)} do not decode "
            f"Discrete({n}{f', start={start}' if start else ''})"
        )
    return tuple(
        _integer_feature(env_id, name, size, 0, names, known.get(name))
        if name in names.categories or (name in known and known[name].categories is not None)
        else FeatureSpec(
            name,
            "number",
            0.0,
            float(size - 1),
            tuple(float(v) for v in range(size)),
            names.descriptions.get(name, known[name].description if name in known else None),
        )
        for name, size in zip(chosen, sizes, strict=True)
    )


def _components(space: Any) -> list[tuple[int, int]] | None:
    """(n, start) of each component of a MultiDiscrete or a Tuple of Discrete spaces, else None."""
    from gymnasium import spaces

    if isinstance(space, spaces.MultiDiscrete) and len(space.nvec.shape) == 1:
        starts = getattr(space, "start", None)
        return [(int(n), int(starts[i]) if starts is not None else 0) for i, n in enumerate(space.nvec)]
    if isinstance(space, spaces.Tuple) and all(isinstance(s, spaces.Discrete) for s in space.spaces):
        return [(int(s.n), int(s.start)) for s in space.spaces]  # type: ignore[attr-defined]  # each a Discrete
    return None


def _component_features(
    env_id: str, parts: list[tuple[int, int]], names: Names, entry: Any
) -> tuple[FeatureSpec, ...]:
    chosen, known = _named(env_id, len(parts), names, entry)
    out = []
    for name, (n, start) in zip(chosen, parts, strict=True):
        out.append(_integer_feature(env_id, name, n, start, names, known.get(name)))
    return tuple(out)


def _integer_feature(env_id: str, name: str, n: int, start: int, names: Names, base: Any) -> FeatureSpec:
    """One integer component of ``n`` values from ``start``: a category where its values are
    named, a bool where the catalogue says so, else a number with its values (or a range)."""
    text = names.descriptions.get(name, base.description if base is not None else None)
    categories = names.categories.get(name) or (base.categories if base is not None else None)
    if categories is not None:
        if len(categories) != n or start != 0:
            raise RdrValueError(
                f"{env_id}: {name} takes {n} values from {start}, but {len(categories)} category names were given"
            )
        return FeatureSpec(name, "category", description=text, categories=tuple(categories))
    if base is not None and base.type == "bool" and n == 2 and start == 0:
        return FeatureSpec(name, "bool", description=text)
    if n <= _MAX_VALUE_SET:
        values = tuple(float(start + i) for i in range(n))
        return FeatureSpec(name, "number", float(start), float(start + n - 1), values, text)
    listed = tuple(float(start + i) for i in range(n)) if base is not None and base.values else None
    return FeatureSpec(
        name, "number", float(start), float(start + n - 1), listed, text, None, None if listed else n
    )


def learning_params(env_id: str) -> Any:
    """The tabular agents' ``GymParams`` for a generic env (None: rdrkit knows no such env).

    The catalogue's, else defaults with the gymnasium registration's step cap.
    """
    from rdrkit.envs.catalogue import CATALOGUE as known
    from rdrkit.envs.catalogue import gym_params
    from rdrkit.envs.schemas import PAPER_ENV_IDS, registered_schema

    if env_id in PAPER_ENV_IDS:
        return None
    if env_id in known:
        return gym_params(env_id)
    spec = registered_spec(env_id)
    if spec is not None:
        return gym_params(env_id, spec.max_episode_steps)
    if registered_schema(env_id) is not None:
        return gym_params(env_id)
    return None
