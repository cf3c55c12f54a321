"""Check a parsed Document against a node Library: names, child counts, ports, SubTrees, model.

``validate_document`` returns every problem found (a model's retry loop wants them all);
``check_document`` raises the first; ``load_document`` parses and checks in one call.
"""
from __future__ import annotations

import difflib
import re
from typing import Iterable

from .builtins import POST_CONDITIONS, PRE_CONDITIONS, RESERVED_ATTRIBUTES, V3_NODE_RENAMES, builtin_library
from .errors import ChildCountError, DocumentError, MissingPortError, ModelMismatchError, PortValueError, \
    ScriptSyntaxError, SubTreeError, TreeError, UnknownNodeError, UnknownPortError
from .script import compile_script
from .spec import Library, NodeSpec, PortSpec
from .xml import Document, NodeDef, TreeDef, normalize_port_type, parse_document

_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_KEY = re.compile(r"^@?[A-Za-z_][A-Za-z0-9_]*$")
_INT = re.compile(r"^[-+]?(?:0x[0-9a-fA-F]+|\d+)$")
_BOOL_LITERALS = ("true", "false", "True", "False", "TRUE", "FALSE", "1", "0")
SCRIPT_PORTS: dict[str, tuple[str, ...]] = {"Script": ("code",), "ScriptCondition": ("code",),
                                            "Precondition": ("if",)}


def is_blackboard_pointer(value: str) -> bool:
    return len(value) >= 2 and value[0] == "{" and value[-1] == "}"


def pointer_key(value: str, port_name: str) -> str:
    """'{key}' -> 'key'; '{=}' -> the port's own name."""
    key = value[1:-1].strip()
    return port_name if key == "=" else key


def suggest(name: str, candidates: Iterable[str]) -> str | None:
    matches = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return matches[0] if matches else None


def full_library(library: Library | None) -> Library:
    """Built-ins plus the given library (robot nodes, user nodes)."""
    lib = builtin_library()
    return lib if library is None else lib.merged(*library.nodes.values())


def literal_error(port: PortSpec, value: str) -> str | None:
    """Why a literal is not a valid value of the port, or None when it is."""
    t = port.type
    if t in ("int", "unsigned"):
        if not _INT.match(value.strip()):
            return f"'{value}' is not an integer"
        if t == "unsigned" and int(value.strip(), 0) < 0:
            return f"'{value}' is negative"
    elif t == "double":
        try:
            float(value)
        except ValueError:
            return f"'{value}' is not a number"
    elif t == "bool":
        if value.strip() not in _BOOL_LITERALS:
            return f"'{value}' is not a boolean (true/false)"
    if port.choices and value not in port.choices:
        return f"'{value}' is not one of the choices"
    return None


class _Checker:
    def __init__(self, doc: Document, library: Library) -> None:
        self.doc = doc
        self.lib = library
        self.errors: list[TreeError] = []

    def add(self, err: TreeError) -> None:
        self.errors.append(err)

    def run(self) -> list[TreeError]:
        for tid, tree in self.doc.trees.items():
            if tid in self.lib:
                self.add(DocumentError(f"tree ID '{tid}' clashes with a node name", tree.line, tid))
            if not _NAME.match(tid):
                self.add(DocumentError(f"tree ID '{tid}' is not a valid name", tree.line, tid))
            self.node(tree, tree.root)
        self.cycles()
        if self.doc.model is not None:
            self.model()
        return self.errors

    def node(self, tree: TreeDef, n: NodeDef) -> None:
        spec = self.lib.nodes.get(n.type_name)
        if spec is None:
            sugg = V3_NODE_RENAMES.get(n.type_name) or suggest(n.type_name, self.lib.nodes)
            self.add(UnknownNodeError(f"unknown node '{n.type_name}'", n.line, tree.id, n.path, sugg))
        else:
            if n.explicit_kind is not None and n.explicit_kind != spec.kind:
                self.add(DocumentError(f"'{n.type_name}' is a {spec.kind}, written as <{n.explicit_kind}>",
                                       n.line, tree.id, n.path))
            self.children(tree, n, spec)
            if n.type_name == "SubTree":
                self.subtree(tree, n)
            else:
                self.ports(tree, n, spec)
        self.conditions(tree, n)
        for c in n.children:
            self.node(tree, c)

    def children(self, tree: TreeDef, n: NodeDef, spec: NodeSpec) -> None:
        k = len(n.children)
        lo, hi = spec.min_children, spec.max_children
        if k >= lo and (hi is None or k <= hi):
            return
        if hi == 0:
            want = "no children"
        elif hi == lo:
            want = f"exactly {lo} child" + ("ren" if lo != 1 else "")
        elif hi is None:
            want = f"at least {lo} child" + ("ren" if lo != 1 else "")
        else:
            want = f"{lo} to {hi} children"
        self.add(ChildCountError(f"{spec.kind.lower()} '{n.type_name}' takes {want}, it has {k}",
                                 n.line, tree.id, n.path))

    def ports(self, tree: TreeDef, n: NodeDef, spec: NodeSpec) -> None:
        names = [p.name for p in spec.ports]
        for attr, value in n.attrs.items():
            if attr in RESERVED_ATTRIBUTES:
                continue
            port = spec.port(attr)
            if port is None:
                self.add(UnknownPortError(f"'{n.type_name}' has no port '{attr}'", n.line, tree.id, n.path,
                                          suggest(attr, names)))
                continue
            if is_blackboard_pointer(value):
                key = pointer_key(value, attr)
                if not _KEY.match(key):
                    self.add(PortValueError(f"port '{attr}' of '{n.type_name}': '{value}' is not a valid "
                                            f"blackboard key", n.line, tree.id, n.path))
                continue
            if port.direction == "output":
                if not _KEY.match(value):
                    self.add(PortValueError(f"output port '{attr}' of '{n.type_name}' needs a blackboard key, "
                                            f"got '{value}'", n.line, tree.id, n.path))
                continue
            why = literal_error(port, value)
            if why is not None:
                sugg = suggest(value, port.choices) if port.choices else None
                self.add(PortValueError(f"port '{attr}' of '{n.type_name}' ({port.type}): {why}",
                                        n.line, tree.id, n.path, sugg))
            if attr in SCRIPT_PORTS.get(n.type_name, ()):
                self.script(tree, n, attr, value)
        for p in spec.ports:
            if p.required and p.default is None and p.name not in n.attrs:
                self.add(MissingPortError(f"'{n.type_name}' is missing its required port '{p.name}'",
                                          n.line, tree.id, n.path))

    def script(self, tree: TreeDef, n: NodeDef, attr: str, code: str) -> None:
        try:
            compile_script(code)
        except ScriptSyntaxError as e:
            self.add(ScriptSyntaxError(f"{attr} of '{n.type_name}': {e.message}", n.line, tree.id, n.path))

    def conditions(self, tree: TreeDef, n: NodeDef) -> None:
        for attr in PRE_CONDITIONS + POST_CONDITIONS:
            if attr in n.attrs:
                self.script(tree, n, attr, n.attrs[attr])

    def subtree(self, tree: TreeDef, n: NodeDef) -> None:
        sid = n.subtree_id or ""
        if sid not in self.doc.trees:
            self.add(SubTreeError(f"SubTree refers to a missing tree '{sid}'", n.line, tree.id, n.path,
                                  suggest(sid, self.doc.trees)))
        for attr, value in n.attrs.items():
            if attr == "_autoremap":
                if value.strip() not in _BOOL_LITERALS:
                    self.add(PortValueError(f"_autoremap: '{value}' is not a boolean", n.line, tree.id, n.path))
                continue
            if attr in RESERVED_ATTRIBUTES:
                continue
            if not _NAME.match(attr):
                self.add(UnknownPortError(f"SubTree port name '{attr}' is not a valid name", n.line, tree.id, n.path))
            elif is_blackboard_pointer(value) and not _KEY.match(pointer_key(value, attr)):
                self.add(PortValueError(f"SubTree port '{attr}': '{value}' is not a valid blackboard key",
                                        n.line, tree.id, n.path))
        ports = self.doc.subtree_models.get(sid)
        if ports and not _autoremap(n):
            for p in ports:
                if p.default is None and p.name not in n.attrs:
                    self.add(MissingPortError(f"SubTree '{sid}' is missing its port '{p.name}' "
                                              f"(declared in the TreeNodesModel)", n.line, tree.id, n.path))

    def cycles(self) -> None:
        refs = {tid: [(n.subtree_id, n) for n in t.root.walk() if n.type_name == "SubTree"]
                for tid, t in self.doc.trees.items()}
        state: dict[str, int] = {}

        def visit(tid: str, chain: list[str]) -> None:
            state[tid] = 1
            for sid, n in refs.get(tid, ()):
                if sid not in self.doc.trees:
                    continue
                if state.get(sid) == 1:
                    self.add(SubTreeError(f"recursive SubTree: {' -> '.join(chain + [sid])}", n.line, tid, n.path))
                elif sid not in state:
                    visit(sid, chain + [sid])
            state[tid] = 2

        for tid in self.doc.trees:
            if tid not in state:
                visit(tid, [tid])

    def model(self) -> None:
        assert self.doc.model is not None
        for name, mspec in self.doc.model.nodes.items():
            line = self.doc.model_lines.get(name)
            spec = self.lib.nodes.get(name)
            if spec is None:
                self.add(ModelMismatchError(f"<TreeNodesModel> declares '{name}', unknown to the library",
                                            line, suggestion=suggest(name, self.lib.nodes)))
                continue
            if spec.kind != mspec.kind:
                self.add(ModelMismatchError(f"<TreeNodesModel> declares '{name}' as {mspec.kind}, "
                                            f"the library has a {spec.kind}", line))
            lib_ports = {p.name: p for p in spec.ports}
            model_ports = {p.name: p for p in mspec.ports}
            for pname in sorted(set(lib_ports) - set(model_ports)):
                self.add(ModelMismatchError(f"<TreeNodesModel> of '{name}' lacks port '{pname}'", line))
            for pname in sorted(set(model_ports) - set(lib_ports)):
                self.add(ModelMismatchError(f"<TreeNodesModel> of '{name}' has port '{pname}' the library lacks",
                                            line, suggestion=suggest(pname, lib_ports)))
            for pname in sorted(set(lib_ports) & set(model_ports)):
                a, b = normalize_port_type(lib_ports[pname].type), model_ports[pname].type
                if a != b and "any" not in (a, b):
                    self.add(ModelMismatchError(f"<TreeNodesModel> of '{name}': port '{pname}' is {b}, "
                                                f"the library says {a}", line))


def _autoremap(n: NodeDef) -> bool:
    return n.attrs.get("_autoremap", "false").strip() in ("1", "true", "True", "TRUE")


def validate_document(doc: Document, library: Library | None = None) -> list[TreeError]:
    """Every problem of ``doc`` against built-ins + ``library`` (empty list: valid)."""
    return _Checker(doc, full_library(library)).run()


def check_document(doc: Document, library: Library | None = None) -> Document:
    errors = validate_document(doc, library)
    if errors:
        raise errors[0]
    return doc


def load_document(text: str, library: Library | None = None) -> Document:
    """Parse and validate; raises the first typed TreeError."""
    return check_document(parse_document(text), library)


def model_library(doc: Document) -> Library:
    """The library a document declares in its own <TreeNodesModel> (plus built-ins at validation)."""
    if doc.model is None:
        raise DocumentError("the document has no <TreeNodesModel>")
    return doc.model


__all__ = ["check_document", "full_library", "is_blackboard_pointer", "literal_error",
           "load_document", "model_library", "pointer_key", "suggest", "validate_document"]
