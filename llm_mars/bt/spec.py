"""Node and port declarations: what a node type is called, its kind, its ports.

These are the facts a parser validates against, the TreeNodesModel (Groot2 palette)
is written from, and the grammar for constrained decoding is built from.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

NodeKind = Literal["Action", "Condition", "Control", "Decorator", "SubTree"]
PortType = Literal["std::string", "int", "double", "bool", "unsigned", "any"]
PortDirection = Literal["input", "output", "inout"]


@dataclass(frozen=True)
class PortSpec:
    name: str
    type: PortType = "std::string"
    direction: PortDirection = "input"
    required: bool = True
    default: str | None = None
    description: str = ""
    choices: tuple[str, ...] = ()  # closed vocabulary, when the port takes one (places, colours)


@dataclass(frozen=True)
class NodeSpec:
    name: str
    kind: NodeKind
    ports: tuple[PortSpec, ...] = ()
    description: str = ""
    min_children: int = 0
    max_children: int | None = 0  # None: unbounded

    def port(self, name: str) -> PortSpec | None:
        for p in self.ports:
            if p.name == name:
                return p
        return None


@dataclass(frozen=True)
class Library:
    """A set of node specs by name."""

    nodes: dict[str, NodeSpec] = field(default_factory=dict)

    def __contains__(self, name: str) -> bool:
        return name in self.nodes

    def __getitem__(self, name: str) -> NodeSpec:
        return self.nodes[name]

    def merged(self, *specs: NodeSpec) -> Library:
        nodes = dict(self.nodes)
        for s in specs:
            nodes[s.name] = s
        return Library(nodes)
