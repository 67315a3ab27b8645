"""Experiment configs: TOML files read into ``ExperimentSpec`` values, with located errors.

A config names one or more experiments, each a table under ``[experiments.NAME]``, with
shared values in ``[defaults]`` and optional smaller ``runs``/``episodes`` in ``[quick]``::

    title = "Probabilistic policy reuse"
    [defaults]
    env = "rdrkit/MountainCar-v0"
    runs = 100
    [quick]
    runs = 10
    episodes = 40
    [experiments.UQL]
    agent = "q"

Every mistake (a TOML syntax error, an unknown key, a value of the wrong type or out of
range) is reported as ``FILE:LINE:COL: message``, all of them at once, never a traceback.
"""

from __future__ import annotations

import dataclasses
import math
import re
import types
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rdrkit.envs.schemas import PAPER_ENV_IDS as KNOWN_ENVS
from rdrkit.errors import RdrkitError, RdrValueError, SourceLocation, suggestion

from .locate import Locator, decode_error_location

__all__ = [
    "ConfigError",
    "ExperimentConfig",
    "QuickSettings",
    "load_config",
    "parse_config",
    "spec_fields",
    "check_sizes",
    "out_of_range",
    "MAX_RUNS",
    "MAX_EPISODES",
    "MAX_STEPS",
    "MAX_SEED",
    "MAX_RUN_EPISODES",
    "MAX_JOBS",
    "KNOWN_ENVS",
    "KNOWN_AGENTS",
    "KNOWN_USERS",
]


KNOWN_AGENTS = ("q", "npe", "pe", "npi", "pi", "pi-noppr", "state", "rdr")
KNOWN_USERS = (
    *(
        f"{kind}-{level}"
        for kind in ("evaluative", "informative")
        for level in ("optimistic", "realistic", "pessimistic")
    ),
    *(f"state:{limit}" for limit in ("MC-FULL", "MC-HALF", "MC-QUARTER", "MC-MIDDLE", "SC-AVOID")),
    *(f"rules:{kb}" for kb in ("mc_full", "mc_half", "mc_quarter", "mc_middle", "sc_avoid")),
    *(f"rules:typeset/{kb}" for kb in ("mc_half", "mc_quarter", "mc_middle")),
)
_TOP_KEYS = ("title", "defaults", "quick", "experiments")
_QUICK_KEYS = ("runs", "episodes")
# The name becomes a directory under DIR/runs/, so it must be a plain file name.
_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")
# The largest sizes rdrkit accepts (docs/experiments.md, "Limits"): a run's index has five
# digits in its chunk's file name, and summarising holds every episode of an experiment in memory.
MAX_RUNS = 99_999
MAX_EPISODES = 100_000
MAX_STEPS = 1_000_000
MAX_SEED = 2**63 - 1  # TOML's largest integer
MAX_RUN_EPISODES = 10_000_000  # runs x episodes of one experiment: ~240 MB of arrays
MAX_JOBS = 1024
# Ranges that make sense whatever the engine accepts: (low, high, low inclusive).
_RANGES: dict[str, tuple[float, float | None, bool]] = {
    "runs": (1, MAX_RUNS, True),
    "episodes": (1, MAX_EPISODES, True),
    "seed": (0, MAX_SEED, True),
    "max_steps": (1, MAX_STEPS, True),
    "alpha": (0, 1, False),
    "gamma": (0, 1, True),
    "epsilon": (0, 1, True),
    "ppr_initial": (0, 1, True),
    "ppr_decay": (0, 1, True),
}
_CHOICES: dict[str, tuple[str, ...]] = {"env": KNOWN_ENVS, "agent": KNOWN_AGENTS, "user": KNOWN_USERS}


class ConfigError(RdrkitError, ValueError):
    """One or more mistakes in an experiment config, each located as ``FILE:LINE:COL``."""

    def __init__(self, problems: list[tuple[SourceLocation, str]]) -> None:
        self.problems = tuple(problems)
        super().__init__(str(self))

    def __str__(self) -> str:
        return "\n".join(f"{loc}: {msg}" for loc, msg in self.problems)


@dataclass(frozen=True)
class QuickSettings:
    """The smaller run and episode counts a config uses under ``--quick``."""

    runs: int | None = None
    episodes: int | None = None


@dataclass(frozen=True)
class ExperimentConfig:
    """A parsed config: where it came from, its title, its experiments in file order."""

    source: str
    title: str
    specs: tuple[Any, ...]  # rdrkit.agents.ExperimentSpec
    quick: QuickSettings = QuickSettings()


def out_of_range(key: str, value: Any) -> str | None:
    """Why ``value`` is outside the range of field ``key`` (None when it is inside, or unranged)."""
    if key not in _RANGES:
        return None
    low, high, inclusive = _RANGES[key]
    if value < low or (value == low and not inclusive) or (high is not None and value > high):
        bound = f"{'>=' if inclusive else '>'} {low}" + (f" and <= {high}" if high is not None else "")
        return f"{key!r} must be {bound}, found {value!r}"
    return None


def check_sizes(specs: tuple[Any, ...]) -> None:
    """Refuse a spec beyond the documented limits (``--runs`` and ``--episodes`` bypass the config's checks)."""
    for spec in specs:
        for field, high in (("runs", MAX_RUNS), ("episodes", MAX_EPISODES), ("seed", MAX_SEED)):
            if getattr(spec, field) > high:
                raise RdrValueError(
                    f"{spec.name}: {field} is at most {high} (docs/experiments.md), not {getattr(spec, field)}"
                )
        if spec.max_steps is not None and spec.max_steps > MAX_STEPS:
            raise RdrValueError(f"{spec.name}: max_steps is at most {MAX_STEPS}, not {spec.max_steps}")
        if spec.runs * spec.episodes > MAX_RUN_EPISODES:
            raise RdrValueError(
                f"{spec.name}: {spec.runs} runs x {spec.episodes} episodes is more than the "
                f"{MAX_RUN_EPISODES:,} episodes one experiment may hold (docs/experiments.md); "
                "use fewer runs or episodes, or split it into several experiments"
            )


def spec_fields() -> dict[str, Any]:
    """``ExperimentSpec``'s settable fields (all but ``name``) and their resolved types."""
    from rdrkit.agents import ExperimentSpec

    hints = typing.get_type_hints(ExperimentSpec)
    return {f.name: hints[f.name] for f in dataclasses.fields(ExperimentSpec) if f.name != "name"}


def load_config(path: str | Path) -> ExperimentConfig:
    """Read and check the config at ``path``; raises ``ConfigError`` (located) or ``OSError``."""
    from rdrkit.fileio import read_bytes

    text = read_bytes(path).decode("utf-8-sig", errors="replace")
    return parse_config(text, source=str(path))


def parse_config(text: str, source: str = "<config>") -> ExperimentConfig:
    """Parse config ``text``; every problem is collected and raised as one ``ConfigError``."""
    import tomllib

    from rdrkit import tomltext

    try:
        data = tomltext.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError([decode_error_location(exc, source)]) from None
    checker = _Checker(source, Locator(text))
    config = checker.config(data)
    if checker.problems:
        raise ConfigError(sorted(checker.problems, key=lambda p: (p[0].line, p[0].column)))
    return config


class _Checker:
    """Walks the decoded TOML, building specs and collecting located problems."""

    def __init__(self, source: str, locator: Locator) -> None:
        self.source = source
        self.locator = locator
        self.problems: list[tuple[SourceLocation, str]] = []
        self.fields = spec_fields()
        self.resolved: dict[tuple[str, ...], str] = {}  # key path -> value made absolute

    def problem(self, path: tuple[str, ...], message: str) -> None:
        self.problems.append((self.locator.find(self.source, *path), message))

    def unknown(self, path: tuple[str, ...], key: str, known: tuple[str, ...], where: str) -> None:
        self.problem(path + (key,), f"unknown key {key!r} in {where}{suggestion(key, known)}")

    def table(self, data: dict, path: tuple[str, ...], what: str) -> dict:
        value = data.get(path[-1], {})
        if not isinstance(value, dict):
            self.problem(path, f"{what} must be a table, found {_kind(value)}")
            return {}
        return value

    def config(self, data: dict) -> ExperimentConfig:
        for key in data:
            if key not in _TOP_KEYS:
                self.unknown((), key, _TOP_KEYS, "the config's top level")
        title = data.get("title", "")
        if not isinstance(title, str):
            self.problem(("title",), f"'title' must be a string, found {_kind(title)}")
            title = ""
        default_table = self.table(data, ("defaults",), "[defaults]")
        defaults = self.values(default_table, ("defaults",))
        defaults_bad = len(defaults) != len(default_table)
        quick = self.quick(self.table(data, ("quick",), "[quick]"))
        experiments = self.table(data, ("experiments",), "[experiments]")
        if not experiments and "experiments" not in data:
            self.problem(
                (), 'the config defines no experiment; add a table such as [experiments.UQL] with agent = "q"'
            )
        specs = []
        for name, body in experiments.items():
            path = ("experiments", name)
            if not _NAME.match(name):
                self.problem(
                    path,
                    f"experiment name {name!r} must be letters, digits, '.', '_' "
                    "or '-' (it names a directory of results)",
                )
            if not isinstance(body, dict):
                self.problem(path, f"experiment {name!r} must be a table, found {_kind(body)}")
                continue
            values = self.values(body, path)
            present = {*default_table, *body}
            missing = [key for key in ("env", "agent") if key not in present]
            for key in missing:
                self.problem(path, f"experiment {name!r} needs {key!r} (in its table or in [defaults])")
            if missing or defaults_bad or len(values) != len(body):
                continue  # already reported; a spec built from the rest would only add noise
            spec = self.spec(name, {**defaults, **values}, path)
            if spec is not None:
                specs.append(spec)
        return ExperimentConfig(self.source, title, tuple(specs), quick)

    def quick(self, body: dict) -> QuickSettings:
        values = {}
        for key, value in body.items():
            if key not in _QUICK_KEYS:
                self.unknown(("quick",), key, _QUICK_KEYS, "[quick]")
            elif self.check(("quick", key), key, int, value):
                values[key] = value
        return QuickSettings(**values)

    def values(self, body: dict, path: tuple[str, ...]) -> dict:
        where = "[" + ".".join(path) + "]"
        good = {}
        for key, value in body.items():
            if key not in self.fields:
                known = tuple(self.fields) + (("name",) if path[0] == "experiments" else ())
                self.unknown(path, key, known, where)
            elif self.check(path + (key,), key, self.fields[key], value):
                good[key] = self.resolved.get(path + (key,), value)
        return good

    def check(self, path: tuple[str, ...], key: str, tp: Any, value: Any) -> bool:
        """Whether ``value`` has the type and range ``key`` needs; records a problem if not."""
        if not _accepts(tp, value):
            self.problem(path, f"{key!r} must be {_type_name(tp)}, found {_kind(value)} {value!r}")
            return False
        if key == "user":
            from rdrkit.agents.users import parse_user

            try:
                base, options = parse_user(value)
            except ValueError as exc:
                self.problem(path, str(exc))
                return False
            if base.startswith("rules:") and base.endswith(".rdr"):
                if not self.kb_path(path, base):
                    return False
                self.resolved[path] = "+".join((self.resolved[path], *options))
                return True
            value = base
        if key == "env" and value not in KNOWN_ENVS:
            why = _env_problem(value)
            if why is None:
                return True  # any other gymnasium env rdrkit has a schema for (docs/environments.md)
            if not why.startswith("unknown environment"):
                self.problem(path, why)  # known, but not usable: its action space, a module, ...
                return False
            from rdrkit.envs.schemas import KNOWN_ENV_IDS

            tail = suggestion(value, KNOWN_ENV_IDS)
            tail = tail if tail.startswith(";") else f"{tail[:-1]}, or any gymnasium id)"
            self.problem(path, f"unknown env {value!r}{tail}")
            return False
        if key in _CHOICES and value not in _CHOICES[key]:
            self.problem(path, f"unknown {key} {value!r}{suggestion(value, _CHOICES[key])}")
            return False
        wrong = out_of_range(key, value)
        if wrong:
            self.problem(path, wrong)
            return False
        return True

    def kb_path(self, path: tuple[str, ...], value: str) -> bool:
        """A user's own knowledge base, ``rules:FILE.rdr``: relative to the config, must exist."""
        file = Path(value[len("rules:") :]).expanduser()
        if not file.is_absolute():
            file = Path(self.source).parent / file
        if not file.is_file():
            self.problem(path, f"user {value!r}: no knowledge base at {file}")
            return False
        self.resolved[path] = f"rules:{file.resolve()}"
        return True

    def spec(self, name: str, values: dict, path: tuple[str, ...]) -> Any:
        from rdrkit.agents import ExperimentSpec

        values = {k: float(v) if float in _options(self.fields[k]) else v for k, v in values.items()}
        try:
            spec = ExperimentSpec(name=name, **values)
            check_sizes((spec,))
        except (ValueError, TypeError) as exc:  # the engine's own checks, located at the table
            message = str(exc)
            self.problem(path, message if message.startswith(f"{name}:") else f"{name}: {message}")
            return None
        wrong = rules_user_problem(spec.user, spec.env)
        if wrong is not None:  # found now, located, before any run or manifest
            self.problem(path + ("user",) if "user" in values else path, f"{name}: {wrong}")
            return None
        return spec


def rules_user_problem(user: str | None, env: str) -> str | None:
    """Why the rule-based user ``user`` cannot advise in ``env`` (None: it can, or is no rules user).

    Its knowledge base must be for that environment (its ``@env``) and read only the
    environment's features and conclude only its conclusions.
    """
    if not user or not user.startswith("rules:"):
        return None
    from rdrkit.conditions import features_read
    from rdrkit.envs.schemas import schema_for
    from rdrkit.errors import RdrkitError

    name = user[len("rules:") :].split("+", 1)[0]
    try:
        if name.endswith(".rdr"):
            from rdrkit.fileio import read_source
            from rdrkit.syntax import parse

            kb = parse(read_source(name), name)
        else:
            from rdrkit.syntax import bundled_kb

            kb = bundled_kb(name)
        schema = schema_for(env)
    except (RdrkitError, OSError, KeyError, ValueError) as exc:
        return f"user {user!r}: {exc}"
    if kb.header.env and kb.header.env != env:
        return f"user {user!r} is a knowledge base for {kb.header.env}, not {env}"
    unknown = sorted(
        {f for _, n in kb.nodes() for f in features_read(n.condition)} - set(schema.feature_names)
    )
    if unknown:
        return f"user {user!r} reads {', '.join(unknown)}, which {env} does not have ({', '.join(schema.feature_names)})"
    foreign = sorted({n.conclusion for _, n in kb.nodes()} - {*schema.conclusion_names, kb.no_advice})
    if foreign:
        return f"user {user!r} concludes {', '.join(foreign)}, which is no action of {env}"
    return None


def _env_problem(env_id: str) -> str | None:
    """Why rdrkit has no schema for ``env_id`` (None: it has one, a gymnasium env beyond the paper's)."""
    from rdrkit.envs.schemas import schema_for

    try:
        schema_for(env_id)
    except (ValueError, ImportError) as exc:
        return str(exc)
    return None


def _options(tp: Any) -> tuple[Any, ...]:
    union = isinstance(tp, types.UnionType) or typing.get_origin(tp) is typing.Union
    return typing.get_args(tp) if union else (tp,)


def _accepts(tp: Any, value: Any) -> bool:
    for option in _options(tp):
        if option is type(None):
            continue
        if option is bool and isinstance(value, bool):
            return True
        if option is int and isinstance(value, int) and not isinstance(value, bool):
            return True
        if option is float and isinstance(value, (int, float)) and not isinstance(value, bool):
            return math.isfinite(value)  # TOML's nan and inf would reach the engine and the JSON
        if option is str and isinstance(value, str):
            return True
    return False


def _type_name(tp: Any) -> str:
    names = {int: "an integer", float: "a finite number", str: "a string", bool: "true or false"}
    return " or ".join(
        names.get(o, getattr(o, "__name__", str(o))) for o in _options(tp) if o is not type(None)
    )


def _kind(value: Any) -> str:
    kinds = {
        bool: "a boolean",
        int: "an integer",
        float: "a number",
        str: "a string",
        dict: "a table",
        list: "an array",
    }
    return kinds.get(type(value), type(value).__name__)
