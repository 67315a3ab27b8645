"""Sweep configs: the paper's experiments run again in every setting of some axes.

::

    [sweep]
    experiments = ["UQL", "PI-R", "PI-R-NOPPR"]   # the short names; omitted = all 26
    runs = 100
    episodes = 100
    seed = 0
    design = "product"          # or "one-at-a-time": the first value of every axis is the base
    also = ["paper-literal"]    # named settings (NAMED_SETTINGS), each a change from the base

    [axes]
    episodes = [100, 300]
    q_init = [0.0, -10.0]
    user_reading = ["intended", "typeset"]

An axis key is any ``ExperimentSpec`` field (checked against the dataclass, so fields added
to it are sweepable at once) or one of ``KNOBS``, which rewrite the experiments' users. Every
mistake is reported as ``FILE:LINE:COL: message``, all at once, as for experiment configs.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as _MC
from rdrkit.envs.schemas import SELF_DRIVING_CAR_ID as _CAR
from rdrkit.errors import SourceLocation, suggestion

from .config import ConfigError, _accepts, _kind, _type_name, check_sizes, out_of_range, spec_fields
from .locate import Locator, decode_error_location

__all__ = [
    "APPLIES_TO",
    "KNOBS",
    "NAMED_SETTINGS",
    "parse_setting",
    "setting_specs",
    "Setting",
    "SweepConfig",
    "apply_knobs",
    "load_sweep",
    "parse_sweep",
]

#: The sweep's own knobs (not ExperimentSpec fields) and their values.
KNOBS: dict[str, tuple[Any, ...]] = {
    # the MC-HALF/QUARTER/MIDDLE rule users as the paper's text describes them, or as typeset
    "user_reading": ("intended", "typeset"),
    # how a rule user hands a rule to the agent's tree (rdrkit.agents.handoff)
    "handoff": ("path", "scoped", "leaf"),
    # whether a persistent agent's state-based user may advise a state again (and replace)
    "user_repeats": (False, True),
    # "wrong advice accumulates": the user advises again and only wrong advice replaces what
    # the agent kept (the +accumulate user, rdrkit.agents.users)
    "wrong_accumulates": (False, True),
}
#: Named settings (``[sweep] also = [...]``, ``rdrkit reproduce --setting NAME``): the
#: paper's literal environment details, each a change from the base.
NAMED_SETTINGS: dict[str, str] = {
    "paper-literal": "goal_reward=0,mc_start=paper,car_start_velocity=random,goal_position=paper",
}
_SWEEP_KEYS = ("experiments", "runs", "episodes", "seed", "design", "also")
_DESIGNS = ("product", "one-at-a-time")
_FIXED = ("name", "env", "agent", "user", "runs")  # what an experiment is, not a setting of it

_RETAINING = ("pe", "pi", "state", "rdr")
_PERSISTENT_STATE = ("pe", "pi", "pi-noppr", "state")  # persistent agents with a state-based user


def _state_user(spec: Any) -> bool:
    return spec.user is not None and not spec.user.startswith("rules:")


# An axis changes only the experiments it can affect (docs/agents.md, "Knobs"); the others
# keep their base value, so their runs are the base's and are computed once for the sweep.
APPLIES_TO: dict[str, Any] = {
    "mc_start": lambda s: s.env == _MC,
    "goal_reward": lambda s: s.env == _MC,
    "car_start_velocity": lambda s: s.env == _CAR,
    "car_collision": lambda s: s.env == _CAR,
    "ppr_initial": lambda s: s.agent in _RETAINING,
    "ppr_decay": lambda s: s.agent in _RETAINING,
    "ppr_schedule": lambda s: s.agent in _RETAINING,
    "retention": lambda s: s.agent in _RETAINING,
    "reuse_floor": lambda s: s.agent in _RETAINING,
    "retention_bonus": lambda s: s.agent in _RETAINING,
    "goal_position": lambda s: s.env == _MC,
    "bins": lambda s: s.env == _MC,
    "zero_velocity": lambda s: s.env == _MC and _state_user(s),
    "wrong_advice": _state_user,
    "unavailable": lambda s: s.agent in _PERSISTENT_STATE,
    "ppr_clock": lambda s: s.agent in _RETAINING,
    "advice_branch": lambda s: s.agent in (*_RETAINING, "pi-noppr"),
}


@dataclass(frozen=True)
class Setting:
    """One point of the sweep: its name, its axis values, and the specs it runs."""

    name: str  # "base" or "key=value,key=value"
    params: dict[str, Any]
    specs: tuple[Any, ...]

    @property
    def directory(self) -> str:
        """A plain, stable directory name for the setting's results (a hash of what it runs)."""
        text = json.dumps([self.params, [repr(s) for s in self.specs]], sort_keys=True, default=str)
        return "s-" + hashlib.sha256(text.encode()).hexdigest()[:12]


@dataclass(frozen=True)
class SweepConfig:
    """A parsed sweep: where it came from, its base values, axes and settings."""

    source: str
    sweep: dict[str, Any]
    axes: dict[str, list[Any]]
    design: str
    settings: tuple[Setting, ...]

    def document(self) -> dict[str, Any]:
        """The config as data (for sweep.json: no paths)."""
        return {"sweep": self.sweep, "axes": self.axes, "design": self.design}


#: The most settings a sweep builds unless told otherwise (``rdrkit sweep --large``): 6 axes
#: of 10 values are a million settings, which took a minute and 739 MB to build, silently.
MAX_SETTINGS = 10_000


def setting_count(axes: dict[str, list[Any]], design: str) -> int:
    """How many settings ``axes`` make under ``design``, counted without building them."""
    if design == "one-at-a-time":
        return 1 + sum(len(v) - 1 for v in axes.values())
    return math.prod(len(v) for v in axes.values())


def load_sweep(path: str | Path, *, max_settings: int | None = MAX_SETTINGS) -> SweepConfig:
    """Read and check the sweep config at ``path``; raises ``ConfigError`` (located) or ``OSError``."""
    from rdrkit.fileio import read_bytes

    text = read_bytes(path).decode("utf-8-sig", errors="replace")
    return parse_sweep(text, source=str(path), max_settings=max_settings)


def apply_knobs(spec: Any, knobs: dict[str, Any]) -> Any:
    """``spec`` with the sweep's knobs applied to its user."""
    user = spec.user
    if user is None:
        return spec
    if user.startswith("rules:"):
        base, _, option = user.partition("+")
        if knobs.get("user_reading") == "typeset" and base in {
            f"rules:mc_{k}" for k in ("half", "quarter", "middle")
        }:
            base = "rules:typeset/" + base[len("rules:") :]
        handoff = knobs.get("handoff", option or "path")
        user = base if handoff == "path" else f"{base}+{handoff}"
    elif knobs.get("wrong_accumulates") and spec.agent in _PERSISTENT_STATE:
        user = user if user.endswith("+accumulate") else f"{user.partition('+')[0]}+accumulate"
    elif knobs.get("user_repeats") and spec.agent in _PERSISTENT_STATE:
        user = user if user.endswith("+repeat") else f"{user}+repeat"
    return replace(spec, user=user)


def parse_sweep(text: str, source: str = "<sweep>", *, max_settings: int | None = None) -> SweepConfig:
    """Parse sweep ``text``; every problem is collected and raised as one ``ConfigError``."""
    import tomllib

    from rdrkit import tomltext

    try:
        data = tomltext.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError([decode_error_location(exc, source)]) from None
    locator = Locator(text)
    problems: list[tuple[Any, str]] = []

    def problem(path: tuple[str, ...], message: str) -> None:
        problems.append((locator.find(source, *path), message))

    if not data:  # an empty file would silently mean "all 26 experiments, defaults, no axes"
        problem(
            (),
            "the sweep config is empty: give a [sweep] table (experiments, runs, ...) and/or [axes] "
            "(docs/experiments.md, 'Sweeps'); a [sweep] table alone runs its experiments once",
        )
        raise ConfigError(problems)

    from rdrkit.experiments.paper import paper_specs

    paper = {s.name: s for s in paper_specs()}
    fields = spec_fields()
    for key in data:
        if key not in ("sweep", "axes"):
            problem((key,), f"unknown table {key!r}{suggestion(key, ('sweep', 'axes'))}")
    sweep = data.get("sweep", {})
    axes = data.get("axes", {})
    if not isinstance(sweep, dict) or not isinstance(axes, dict):
        problem((), "[sweep] and [axes] must be tables")
        raise ConfigError(problems)
    if "axes" in data and not axes:
        problem(
            ("axes",), "[axes] has no axis: add one (KEY = [VALUES]), or drop [axes] to run the base setting"
        )
    for key, value in sweep.items():
        if key not in _SWEEP_KEYS:
            problem(("sweep", key), f"unknown key {key!r} in [sweep]{suggestion(key, _SWEEP_KEYS)}")
        elif key in ("runs", "episodes", "seed") and not _accepts(int, value):
            problem(("sweep", key), f"{key!r} must be an integer, found {_kind(value)} {value!r}")
        elif key in ("runs", "episodes", "seed") and out_of_range(key, value):
            problem(("sweep", key), str(out_of_range(key, value)))
    names = sweep.get("experiments", list(paper))
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names) or not names:
        problem(
            ("sweep", "experiments"), "'experiments' must be a non-empty array of the paper's short names"
        )
        names = []
    for name in names:
        if name not in paper:
            problem(
                ("sweep", "experiments"),
                f"no paper experiment {name!r}{suggestion(name, tuple(paper), None)}",
            )
    also = sweep.get("also", [])
    if not isinstance(also, list) or not all(isinstance(a, str) and a in NAMED_SETTINGS for a in also):
        problem(("sweep", "also"), f"'also' must be an array of named settings: {', '.join(NAMED_SETTINGS)}")
        also = []
    design = sweep.get("design", "product")
    if design not in _DESIGNS:
        problem(
            ("sweep", "design"),
            f"'design' must be 'product' or 'one-at-a-time', not {design!r}{suggestion(str(design), _DESIGNS, None)}",
        )
    known = tuple(k for k in fields if k not in _FIXED) + tuple(KNOBS)
    good_axes: dict[str, list[Any]] = {}
    for key, values in axes.items():
        where = ("axes", key)
        if key not in known:
            problem(
                where,
                f"unknown axis {key!r}: an axis is an ExperimentSpec field or a knob{suggestion(key, known)}",
            )
            continue
        if not isinstance(values, list) or not values:
            problem(where, f"axis {key!r} must be a non-empty array of values, found {_kind(values)}")
            continue
        if len({json.dumps(v) for v in values}) != len(values):
            problem(where, f"axis {key!r} repeats a value")
            continue
        bad = False
        for value in values:
            if key in KNOBS:
                ok = value in KNOBS[key] and type(value) is type(KNOBS[key][0])
                expected = " or ".join(repr(v) for v in KNOBS[key])
            else:
                ok = _accepts(fields[key], value)
                expected = _type_name(fields[key])
            if not ok:
                problem(where, f"axis {key!r}: each value must be {expected}, found {_kind(value)} {value!r}")
                bad = True
            elif out_of_range(key, value):
                problem(where, f"axis {key!r}: {out_of_range(key, value)}")
                bad = True
        if not bad:
            good_axes[key] = [
                float(v) if key in fields and float in _options(fields[key]) else v for v in values
            ]
    if problems:
        raise ConfigError(sorted(problems, key=lambda p: (p[0].line, p[0].column)))
    base = {k: sweep[k] for k in ("runs", "episodes", "seed") if k in sweep}
    experiments = [replace(paper[n], **base) for n in names]
    count = setting_count(good_axes, design)
    if max_settings is not None and count > max_settings:  # refused before one is built
        runs = count * sum(e.runs for e in experiments)
        raise ConfigError(
            [
                (
                    locator.find(source, "axes"),
                    f"the axes make {count:,} settings ({runs:,} runs): over the limit of "
                    f'{max_settings:,} settings; use design = "one-at-a-time", fewer values, '
                    "or rdrkit sweep --large to build it all the same",
                )
            ]
        )
    settings: list[Setting] = []
    first = _first(good_axes)
    for params in _points(good_axes, design):
        changed = {k: v for k, v in params.items() if design == "product" or v != first[k]}
        label = ",".join(f"{k}={_text(v)}" for k, v in changed.items()) or "base"
        try:
            specs = setting_specs(experiments, params)
            check_sizes(specs)  # runs x episodes, also where an axis sets the episodes
        except (ValueError, TypeError) as exc:
            problem(("axes",), f"setting {label}: {exc}")
            continue
        settings.append(Setting(label, params, specs))
    for name in also:  # a named setting: its changes from the base
        params = {**first, **parse_setting(NAMED_SETTINGS[name])}
        settings.append(Setting(name, params, setting_specs(experiments, params)))
    if problems:
        raise ConfigError(problems)
    document = {"experiments": names, **base, **({"also": also} if also else {})}
    return SweepConfig(source, document, good_axes, design, tuple(settings))


def setting_specs(specs: Sequence[Any], params: dict[str, Any]) -> tuple[Any, ...]:
    """``specs`` in the setting ``params`` (axis values), each changed only where it can be.

    Raises ``ValueError`` (the engine's checks, a user option) for an impossible setting.
    """
    from rdrkit.agents.users import parse_user

    spec_params = {k: v for k, v in params.items() if k not in KNOBS}
    knobs = {k: v for k, v in params.items() if k in KNOBS}
    out = []
    for s in specs:
        changed = {k: v for k, v in spec_params.items() if APPLIES_TO.get(k, _always)(s)}
        s = apply_knobs(replace(s, **changed), knobs)
        if s.user is not None:
            parse_user(s.user)
        out.append(s)
    return tuple(out)


def parse_setting(text: str) -> dict[str, Any]:
    """``"q_init=-10,user_reading=typeset"`` as axis values, checked like a sweep's axes.

    Values are read as TOML (numbers, ``true``/``false``, quoted strings), or else as bare
    strings. Raises ``ConfigError`` located in ``--setting``.
    """
    import tomllib

    from rdrkit import tomltext

    lines = ["[axes]"]
    for part in (p.strip() for p in text.split(",") if p.strip()):
        key, sep, value = part.partition("=")
        if not sep:
            raise ConfigError([(SourceLocation("--setting", 1, 1), f"expected KEY=VALUE, not {part!r}")])
        try:
            tomltext.loads(f"v = {value.strip()}")
            literal = value.strip()
        except tomllib.TOMLDecodeError:
            literal = json.dumps(value.strip())
        lines.append(f"{key.strip()} = [{literal}]")
    config = parse_sweep("\n".join(lines) + "\n", source="--setting")
    return config.settings[0].params


def _always(spec: Any) -> bool:
    return True


def _options(tp: Any) -> tuple[Any, ...]:
    from .config import _options as options

    return options(tp)


def _first(axes: dict[str, list[Any]]) -> dict[str, Any]:
    return {k: v[0] for k, v in axes.items()}


def _points(axes: dict[str, list[Any]], design: str) -> list[dict[str, Any]]:
    """The settings' axis values: the full product, or the base and one change at a time."""
    if design == "product":
        keys = list(axes)
        return [
            dict(zip(keys, values, strict=True)) for values in itertools.product(*(axes[k] for k in keys))
        ]
    base = _first(axes)
    points = [base]
    for key, values in axes.items():
        points += [{**base, key: v} for v in values[1:]]
    return points


def _text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)
