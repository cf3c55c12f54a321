"""Typed errors of the BT runtime: each says what went wrong and where.

Load-time errors (``TreeError`` and subclasses) carry the XML line, the tree ID and the
node's stable path ("0/1/3"), so a caller (a person, or the language model's retry
loop) can point at the exact element. Run-time errors (``BTRuntimeError``) carry the
path of the node that raised, like BT.CPP's NodeExecutionError.
"""
from __future__ import annotations


class BTError(ValueError):
    """Base of every error raised by llm_mars.bt."""


class TreeError(BTError):
    """A problem in a tree document, located by line, tree and node path."""

    def __init__(self, message: str, line: int | None = None, tree: str | None = None,
                 path: str | None = None, suggestion: str | None = None) -> None:
        self.message = message
        self.line = line
        self.tree = tree
        self.path = path
        self.suggestion = suggestion
        super().__init__(self._format())

    def _format(self) -> str:
        text = self.message
        if self.line is not None:
            text += f" at line {self.line}"
        if self.suggestion:
            text += f", did you mean '{self.suggestion}'?"
        where = []
        if self.tree is not None:
            where.append(f"tree '{self.tree}'")
        if self.path is not None:
            where.append(f"node {self.path}")
        if where:
            text += f" [{', '.join(where)}]"
        return text


class XMLSyntaxError(TreeError):
    """The text is not well-formed XML."""


class UnsafeXMLError(TreeError):
    """DOCTYPE, entities, or a document too large or too deep: refused before parsing further."""


class DocumentError(TreeError):
    """The document's structure is wrong: root tag, BehaviorTree IDs, main tree, one child per tree."""


class UnknownNodeError(TreeError):
    """A tag (or explicit ID) that is neither a built-in nor a registered node."""


class ChildCountError(TreeError):
    """Control with no child, decorator without exactly one, leaf with children."""


class PortError(TreeError):
    """Base of port problems."""


class UnknownPortError(PortError):
    """An attribute that is not a port of the node."""


class MissingPortError(PortError):
    """A required port (no default) is not given."""


class PortValueError(PortError):
    """A literal that does not parse as the port's type or is not one of its choices."""


class ScriptSyntaxError(PortError):
    """A Script/ScriptCondition/Precondition/_skipIf... code that does not parse."""


class SubTreeError(TreeError):
    """A SubTree reference to a missing tree, or a recursive SubTree."""


class ModelMismatchError(TreeError):
    """The document's <TreeNodesModel> disagrees with the library."""


class BTRuntimeError(BTError):
    """A node failed at tick time (BT.CPP LogicError/RuntimeError), with the node's path."""

    def __init__(self, message: str, path: str | None = None) -> None:
        self.message = message
        self.path = path
        super().__init__(message if path is None else f"{message} [node {path}]")


class BlackboardError(BTRuntimeError):
    """Reading a blackboard entry that does not exist, or assigning with '=' to a missing one."""
