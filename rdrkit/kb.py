"""The knowledge-base model: cases, the header schema, nodes and the tree.

All of these are frozen values. A tree is changed only by ``rdrkit.engine.add_rule``, which
returns a new ``KnowledgeBase`` sharing every untouched subtree with the old one.

Nodes are addressed by their *path* from the root: a string of ``"T"`` (TRUE child) and
``"F"`` (FALSE child) steps; the root is ``""``. Adding rules only ever adds leaves, so a
node's path never changes.

Trees may be thousands of levels deep, so nothing here recurses over nodes.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field, replace

from rdrkit.conditions import Condition, Span, Value
from rdrkit.errors import RdrValueError

__all__ = [
    "Value",
    "Case",
    "Provenance",
    "FeatureSpec",
    "ConclusionSpec",
    "Header",
    "Comments",
    "Node",
    "KnowledgeBase",
    "DEFAULT_NO_ADVICE",
    "FEATURE_TYPES",
]

DEFAULT_NO_ADVICE = "EXPLORE"
#: The types a feature may have (``@feature NAME TYPE``).
FEATURE_TYPES = ("number", "bool", "category")


@dataclass(frozen=True, slots=True)
class Case(Mapping[str, Value]):
    """One case (a state seen as named feature values), in a fixed feature order.

    Behaves as a read-only mapping. ``Case.of({"velocity": 0.01})`` or
    ``Case.of(velocity=0.01)`` builds one.
    """

    items_: tuple[tuple[str, Value], ...] = ()

    @classmethod
    def of(cls, values: Mapping[str, Value] | None = None, /, **kw: Value) -> Case:
        merged: dict[str, Value] = dict(values or {})
        merged.update(kw)
        return cls(tuple(merged.items()))

    def __getitem__(self, name: str) -> Value:
        for k, v in self.items_:
            if k == name:
                return v
        raise KeyError(name)

    def __iter__(self) -> Iterator[str]:
        return (k for k, _ in self.items_)

    def __len__(self) -> int:
        return len(self.items_)

    def as_dict(self) -> dict[str, Value]:
        return dict(self.items_)

    def __repr__(self) -> str:
        return "Case(" + ", ".join(f"{k}={v!r}" for k, v in self.items_) + ")"


@dataclass(frozen=True, slots=True)
class Provenance:
    """Who or what added a node, and when.

    ``by`` is a short source tag: ``"paper"``, ``"user:alice"``, ``"sim:MC-FULL"``.
    ``at`` is an ISO-8601 timestamp; ``episode``/``step`` say where in training it was added.
    """

    by: str
    at: str | None = None
    episode: int | None = None
    step: int | None = None
    note: str | None = None


@dataclass(frozen=True, slots=True)
class FeatureSpec:
    """A feature of the schema: its name, type (``"number"``, ``"bool"`` or ``"category"``) and domain.

    A number feature has an optional closed range ``[low, high]`` and optionally a finite set
    of allowed ``values`` (the self-driving car's velocity: 1, 1.5, ..., 5). ``bins`` is how
    many equal-width bins the tabular agents cut its range into (None: their default). A
    category feature has its ``categories``, by name, in order: a value's position is its
    integer code where features are numbers (an environment's Discrete observation, the
    compiled engines' feature vector).
    """

    name: str
    type: str = "number"
    low: float | None = None
    high: float | None = None
    values: tuple[float, ...] | None = None
    description: str | None = None
    span: Span | None = field(default=None, compare=False, repr=False)
    bins: int | None = None
    categories: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        if self.type not in FEATURE_TYPES:
            raise RdrValueError(
                f"feature {self.name!r}: type must be 'number', 'bool' or 'category', not {self.type!r}"
            )
        if (self.type == "category") != (self.categories is not None):
            raise RdrValueError(
                f"feature {self.name!r}: a category feature has categories, and only a category feature"
            )

    def code(self, value: Value) -> float:
        """The number a value of this feature is in a feature vector (a category's position)."""
        if self.categories is not None and isinstance(value, str):
            try:
                return float(self.categories.index(value))
            except ValueError:
                raise RdrValueError(
                    f"{value!r} is not a category of {self.name} ({', '.join(self.categories)})"
                ) from None
        return float(value)  # a str of a non-category: refused by float


@dataclass(frozen=True, slots=True)
class ConclusionSpec:
    """A conclusion the tree may give, and the environment action it means (None: no action)."""

    name: str
    action: int | None = None
    description: str | None = None
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Comments:
    """Comments attached to a piece of syntax: whole lines above it and one at its line end.

    Each string is the comment's text after ``#`` with its original spacing (so ``# x`` is
    ``" x"``). ``blank_before`` records that a blank line separated it from what came before.
    """

    leading: tuple[str, ...] = ()
    trailing: str | None = None
    blank_before: bool = False

    def __bool__(self) -> bool:
        return bool(self.leading) or self.trailing is not None


@dataclass(frozen=True, slots=True)
class Header:
    """The optional file header: schema, environment and description of the knowledge base.

    Every field is optional; the paper's tables have no header at all. ``kind`` is the
    ``@kind`` line (docs/language.md, "Multiple classification"). ``no_advice`` is the
    conclusion that means "no advice" (``EXPLORE`` unless the header names another).
    ``meta`` keeps any other ``key value`` pairs the header carries, in order.
    ``comments`` are the comment lines above the header (the file's opening comments).
    """

    title: str | None = None
    description: str | None = None
    env: str | None = None
    source: str | None = None
    features: tuple[FeatureSpec, ...] = ()
    conclusions: tuple[ConclusionSpec, ...] = ()
    no_advice: str | None = None
    meta: tuple[tuple[str, str], ...] = ()
    comments: Comments = Comments()
    # Comments on or above each header line (those above the first are ``comments``), by key
    # ("title", "feature:velocity", "conclusion:GO LEFT", "meta:author", ...): the formatter
    # writes header lines in a canonical order, and their comments move with them.
    line_comments: tuple[tuple[str, Comments], ...] = ()
    # ``@kind``: "single" (binary SCRDR), "multiple" (MCRDR), None when not written (single).
    kind: str | None = None

    @property
    def multiple(self) -> bool:
        """Whether the tree is a multiple-classification one (``@kind multiple``)."""
        return self.kind == "multiple"

    @property
    def no_advice_conclusion(self) -> str:
        return self.no_advice or DEFAULT_NO_ADVICE

    def feature(self, name: str) -> FeatureSpec | None:
        return next((f for f in self.features if f.name == name), None)

    def conclusion(self, name: str) -> ConclusionSpec | None:
        return next((c for c in self.conclusions if c.name == name), None)

    @property
    def is_empty(self) -> bool:
        return self == Header()


@dataclass(frozen=True, slots=True, eq=False)
class Node:
    """One rule of the tree with its two child slots, its cornerstone case and provenance.

    ``span`` is where the rule stands in its file (None for a node added at run time);
    ``conclusion_span`` where its conclusion does. ``true_comments``/``false_comments`` keep
    comments written on a ``NO TRUE NODE`` / ``NO FALSE NODE`` placeholder line.
    Equality ignores spans and is iterative, so it works on trees of any depth; the hash
    agrees with it.
    """

    condition: Condition
    conclusion: str
    true: Node | None = None
    false: Node | None = None
    cornerstone: Case | None = None
    provenance: Provenance | None = None
    comments: Comments = Comments()
    true_comments: Comments = Comments()
    false_comments: Comments = Comments()
    span: Span | None = None
    conclusion_span: Span | None = None

    def _own(self) -> tuple[object, ...]:
        return (
            self.condition,
            self.conclusion,
            self.cornerstone,
            self.provenance,
            self.comments,
            self.true_comments,
            self.false_comments,
            self.true is None,
            self.false is None,
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Node):
            return NotImplemented
        stack: list[tuple[Node, Node]] = [(self, other)]
        while stack:
            a, b = stack.pop()
            if a is b:
                continue
            if a._own() != b._own():  # equal _own() means b has a child wherever a has one
                return False
            if a.true is not None and b.true is not None:
                stack.append((a.true, b.true))
            if a.false is not None and b.false is not None:
                stack.append((a.false, b.false))
        return True

    def __hash__(self) -> int:
        # This node's own fields and which child slots are filled: equal nodes hash equal,
        # and hashing never walks the subtree (trees can be thousands of nodes deep).
        return hash(self._own())

    @property
    def line(self) -> int | None:
        return self.span.line if self.span else None

    def __repr__(self) -> str:  # the default would recurse through the whole subtree
        return f"Node({self.condition!r}, {self.conclusion!r}, line={self.line})"


@dataclass(frozen=True, slots=True)
class KnowledgeBase:
    """A whole ``.rdr`` file: header, the tree's root (None for an empty tree), trailing comments.

    ``source`` is the file name it was read from, for messages.
    """

    root: Node | None = None
    header: Header = Header()
    trailing_comments: tuple[str, ...] = ()
    source: str = field(default="<kb>", compare=False)

    @property
    def no_advice(self) -> str:
        return self.header.no_advice_conclusion

    def node_at(self, path: str) -> Node:
        """The node at ``path`` ("" is the root); KeyError when there is none."""
        node = self.root
        for step in path:
            if node is None:
                break
            node = node.true if step == "T" else node.false
        if node is None:
            raise KeyError(f"no node at path {path!r}")
        return node

    def nodes(self) -> Iterator[tuple[str, Node]]:
        """Every (path, node) in file order: a node, then its TRUE subtree, then its FALSE one."""
        if self.root is None:
            return
        stack: list[tuple[str, Node]] = [("", self.root)]
        while stack:
            path, node = stack.pop()
            yield path, node
            if node.false is not None:
                stack.append((path + "F", node.false))
            if node.true is not None:
                stack.append((path + "T", node.true))

    def __len__(self) -> int:
        return sum(1 for _ in self.nodes())

    def _repr_html_(self) -> str:  # Jupyter's display (rdrkit/display.py)
        from rdrkit.display import kb_html

        return kb_html(self)

    def depth(self) -> int:
        """How many levels the tree has (its rules' deepest indentation, plus one)."""
        return max((self.level(p) + 1 for p, _ in self.nodes()), default=0)

    def level(self, path: str) -> int:
        """How deep the node at ``path`` is written: one level per step, but under ``@kind
        multiple`` only a TRUE step (to a first child) goes deeper; a FALSE one is to a sibling."""
        return path.count("T") if self.header.multiple else len(path)

    def conclusions(self) -> tuple[str, ...]:
        seen: dict[str, None] = {}
        for _, node in self.nodes():
            seen.setdefault(node.conclusion)
        return tuple(seen)

    def replace_node(self, path: str, new: Node) -> KnowledgeBase:
        """A copy of this tree with the node at ``path`` replaced (its ancestors copied)."""
        chain: list[Node] = []
        node = self.root
        for step in path:
            if node is None:
                raise KeyError(f"no node at path {path!r}")
            chain.append(node)
            node = node.true if step == "T" else node.false
        # ``node`` may be None here: that is how a leaf is added into an empty slot.
        for parent, step in zip(reversed(chain), reversed(path), strict=False):
            new = replace(parent, true=new) if step == "T" else replace(parent, false=new)
        return replace(self, root=new)
