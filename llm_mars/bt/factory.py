"""BehaviorTreeFactory: register node types and tree documents, create trees (BT.CPP's API, in Python).

    factory = BehaviorTreeFactory()
    factory.register_action("SayHello", lambda node: "SUCCESS", ports=[PortSpec("message")])
    factory.register_tree_from_text(xml)
    tree = factory.create_tree("MainTree", blackboard=Blackboard(), clock=ManualClock())
    tree.tick_once()

A registered function is a synchronous action/condition ``fn(node) -> status`` (a condition
may return a bool); a registered class is a TreeNode subclass (SyncActionNode,
StatefulActionNode with on_start/on_running/on_halted, ConditionNode), built with no
arguments; ``register_node_type(spec, builder)`` takes any zero-argument builder.
"""
from __future__ import annotations

import types
from typing import Any, Callable, Sequence

from . import controls as C
from . import decorators as D
from . import nodes as N
from .blackboard import Blackboard
from .builtins import POST_CONDITIONS, PRE_CONDITIONS, builtin_node_specs
from .errors import BTError, DocumentError, PortValueError, ScriptSyntaxError, TreeError
from .runtime import Clock, ManualClock, Tree
from .script import Compiled, compile_script, to_bool
from .spec import Library, NodeSpec, PortSpec
from .validate import check_document, is_blackboard_pointer, pointer_key
from .xml import Document, NodeDef, TreeDef, parse_document

Builder = Callable[[], N.TreeNode]


def _parse_bool(text: str) -> bool:
    t = text.strip()
    if t in ("true", "True", "TRUE", "1"):
        return True
    if t in ("false", "False", "FALSE", "0"):
        return False
    raise ValueError(f"not a boolean: {text!r}")


def _parse_int(text: str) -> int:
    return int(text.strip(), 0)


CONVERTERS: dict[str, Callable[[str], Any] | None] = {
    "int": _parse_int, "unsigned": _parse_int, "double": float, "bool": _parse_bool,
    "std::string": None, "any": None,
}

_BUILTIN_BUILDERS: dict[str, Callable[[NodeDef, Compiled | None], N.TreeNode]] = {
    "Sequence": lambda d, c: C.SequenceNode(False),
    "AsyncSequence": lambda d, c: C.SequenceNode(True),
    "SequenceWithMemory": lambda d, c: C.SequenceWithMemoryNode(),
    "Fallback": lambda d, c: C.FallbackNode(False),
    "AsyncFallback": lambda d, c: C.FallbackNode(True),
    "ReactiveSequence": lambda d, c: C.ReactiveSequenceNode(),
    "ReactiveFallback": lambda d, c: C.ReactiveFallbackNode(),
    "Parallel": lambda d, c: C.ParallelNode(),
    "ParallelAll": lambda d, c: C.ParallelAllNode(),
    "IfThenElse": lambda d, c: C.IfThenElseNode(),
    "WhileDoElse": lambda d, c: C.WhileDoElseNode(),
    "Inverter": lambda d, c: D.InverterNode(),
    "ForceSuccess": lambda d, c: D.ForceSuccessNode(),
    "ForceFailure": lambda d, c: D.ForceFailureNode(),
    "KeepRunningUntilFailure": lambda d, c: D.KeepRunningUntilFailureNode(),
    "RetryUntilSuccessful": lambda d, c: D.RetryNode(),
    "Repeat": lambda d, c: D.RepeatNode(),
    "Timeout": lambda d, c: D.TimeoutNode(),
    "Delay": lambda d, c: D.DelayNode(),
    "RunOnce": lambda d, c: D.RunOnceNode(),
    "Precondition": lambda d, c: D.PreconditionNode(c),  # type: ignore[arg-type]
    "AlwaysSuccess": lambda d, c: N.AlwaysSuccess(),
    "AlwaysFailure": lambda d, c: N.AlwaysFailure(),
    "Sleep": lambda d, c: N.SleepNode(),
    "SetBlackboard": lambda d, c: N.SetBlackboardNode(),
    "UnsetBlackboard": lambda d, c: N.UnsetBlackboardNode(),
    "Script": lambda d, c: N.ScriptNode(c),  # type: ignore[arg-type]
    "ScriptCondition": lambda d, c: N.ScriptConditionNode(c),  # type: ignore[arg-type]
    "SubTree": lambda d, c: D.SubTreeNode(d.subtree_id or ""),
}
_SCRIPT_PORT = {"Script": "code", "ScriptCondition": "code", "Precondition": "if"}


def _as_ports(ports: Sequence[PortSpec | str] | None) -> tuple[PortSpec, ...]:
    return tuple(p if isinstance(p, PortSpec) else PortSpec(p) for p in (ports or ()))


def _literal_subtree_value(text: str) -> Any:
    """BT.CPP keeps numeric SubTree literals numeric (int, else double, else the string)."""
    t = text.strip()
    if t and "." not in t and "e" not in t.lower():
        try:
            return int(t)
        except ValueError:
            pass
    try:
        return float(t)
    except ValueError:
        return text


class BehaviorTreeFactory:
    def __init__(self) -> None:
        self._specs: dict[str, NodeSpec] = {s.name: s for s in builtin_node_specs()}
        self._builders: dict[str, Builder | None] = {}
        self._trees: dict[str, TreeDef] = {}
        self._sources: dict[str, str] = {}  # tree ID -> the XML text it came from
        self._subtree_models: dict[str, tuple[PortSpec, ...]] = {}
        self._main_tree: str | None = None

    # --- node types ---------------------------------------------------------------------------
    @property
    def library(self) -> Library:
        """Built-ins plus every registered node type."""
        return Library(dict(self._specs))

    def _register(self, spec: NodeSpec, builder: Builder | None) -> None:
        if spec.name in self._specs:
            raise BTError(f"node type '{spec.name}' is already registered")
        if not spec.name.isidentifier():
            raise BTError(f"'{spec.name}' is not a valid node name")
        self._specs[spec.name] = spec
        self._builders[spec.name] = builder

    def register_node_type(self, spec: NodeSpec, builder: Builder | None) -> None:
        """Register a spec with a zero-argument builder (None: validation only, no execution)."""
        self._register(spec, builder)

    def _leaf(self, name: str, impl: Any, ports: Sequence[PortSpec | str] | None, description: str,
              kind: str) -> None:
        if isinstance(impl, type):
            if not issubclass(impl, N.TreeNode):
                raise BTError(f"'{name}': a class must derive from TreeNode (SyncActionNode, "
                              f"StatefulActionNode, ConditionNode)")
            builder: Builder = impl
            spec_ports = _as_ports(ports) if ports is not None else _as_ports(getattr(impl, "PORTS", ()))
        elif callable(impl):
            fn = impl
            builder = (lambda: N.FunctionAction(fn)) if kind == "Action" else (lambda: N.FunctionCondition(fn))
            spec_ports = _as_ports(ports)
        else:
            raise BTError(f"'{name}': register a function or a TreeNode subclass")
        self._register(NodeSpec(name, kind, spec_ports, description), builder)  # type: ignore[arg-type]

    def register_action(self, name: str, impl: Any, ports: Sequence[PortSpec | str] | None = None,
                        description: str = "") -> None:
        self._leaf(name, impl, ports, description, "Action")

    def register_condition(self, name: str, impl: Any, ports: Sequence[PortSpec | str] | None = None,
                           description: str = "") -> None:
        self._leaf(name, impl, ports, description, "Condition")

    # --- trees --------------------------------------------------------------------------------
    def register_tree_from_text(self, text: str) -> Document:
        """Parse, validate against the registered library (and already registered trees), keep its trees."""
        doc = parse_document(text)
        clash = sorted(set(doc.trees) & set(self._trees))
        if clash:
            raise DocumentError(f"tree '{clash[0]}' is already registered", doc.trees[clash[0]].line, clash[0])
        combined = Document({**self._trees, **doc.trees}, doc.main_tree, doc.format, doc.model,
                            {**self._subtree_models, **doc.subtree_models}, doc.model_lines, doc.warnings)
        check_document(combined, self.library)
        self._trees.update(doc.trees)
        self._subtree_models.update(doc.subtree_models)
        for tid in doc.trees:
            self._sources[tid] = text
        if doc.main_tree is not None:
            self._main_tree = doc.main_tree
        return doc

    def registered_behavior_trees(self) -> list[str]:
        return list(self._trees)

    def clear_registered_trees(self) -> None:
        self._trees.clear()
        self._sources.clear()
        self._subtree_models.clear()
        self._main_tree = None

    def tree_def(self, tree_id: str) -> TreeDef:
        return self._trees[tree_id]

    def create_tree(self, tree_id: str | None = None, blackboard: Blackboard | None = None,
                    clock: Clock | None = None) -> Tree:
        tid = tree_id or self._main_tree
        if tid is None:
            if len(self._trees) != 1:
                raise BTError(f"which tree? registered: {', '.join(self._trees) or 'none'}")
            tid = next(iter(self._trees))
        if tid not in self._trees:
            raise BTError(f"no tree '{tid}' registered (registered: {', '.join(self._trees) or 'none'})")
        bb = blackboard if blackboard is not None else Blackboard()
        observers: list[Any] = []
        nodes: list[N.TreeNode] = []
        tree = Tree(tid, N.TreeNode(), nodes, bb, clock if clock is not None else ManualClock(), observers)
        root = _Build(self, tree, nodes, observers).node(self._trees[tid].root, bb, "", tid)
        tree.root = root
        tree._by_path = {n.path: n for n in nodes}
        tree.document_xml = self._sources.get(tid)
        return tree

    def create_tree_from_text(self, text: str, tree_id: str | None = None, blackboard: Blackboard | None = None,
                              clock: Clock | None = None) -> Tree:
        doc = self.register_tree_from_text(text)
        return self.create_tree(tree_id or doc.main_tree_id, blackboard, clock)


class _Build:
    """Instantiates NodeDefs depth-first (uids in BT.CPP's order: pre-order, subtrees inlined)."""

    def __init__(self, factory: BehaviorTreeFactory, tree: Tree, nodes: list[N.TreeNode],
                 observers: list[Any]) -> None:
        self.f = factory
        self.tree = tree
        self.nodes = nodes
        self.observers = observers
        # (blackboard, key) -> (port type, node) of the first port that used the entry: BT.CPP fixes an
        # entry's type at its first strongly typed use and refuses another at load time.
        self.entry_types: dict[tuple[int, str], tuple[str, str]] = {}

    def node(self, d: NodeDef, bb: Blackboard, prefix: str, tree_id: str) -> N.TreeNode:
        spec = self.f._specs.get(d.type_name)
        if spec is None:
            raise TreeError(f"unknown node '{d.type_name}'", d.line, tree_id, d.path)
        code = self._script(d, tree_id)
        if d.type_name in _BUILTIN_BUILDERS:
            n = _BUILTIN_BUILDERS[d.type_name](d, code)
        else:
            builder = self.f._builders.get(d.type_name)
            if builder is None:
                raise TreeError(f"no implementation registered for '{d.type_name}'", d.line, tree_id, d.path)
            n = builder()
        n.name = d.instance_name
        n.type_name = d.type_name
        n.kind = spec.kind
        n.path = prefix + d.path
        n.uid = len(self.nodes) + 1
        n.tree = self.tree
        n._obs = self.observers
        n.bb = bb
        self.nodes.append(n)
        if d.type_name != "SubTree":
            self._ports(n, d, spec, bb, tree_id)
        self._conditions(n, d, tree_id)
        if isinstance(n, D.SubTreeNode):
            n.child = self._subtree(n, d, bb, tree_id)
        elif isinstance(n, C.ControlNode):
            n.children = [self.node(c, bb, prefix, tree_id) for c in d.children]
        elif isinstance(n, D.DecoratorNode):
            n.child = self.node(d.children[0], bb, prefix, tree_id)
        return n

    def _subtree(self, n: D.SubTreeNode, d: NodeDef, parent_bb: Blackboard, tree_id: str) -> N.TreeNode:
        sid = n.subtree_id
        target = self.f._trees.get(sid)
        if target is None:
            raise TreeError(f"SubTree refers to a missing tree '{sid}'", d.line, tree_id, d.path)
        autoremap = d.attrs.get("_autoremap", "false").strip() in ("1", "true", "True", "TRUE")
        child_bb = Blackboard(parent_bb, autoremap=autoremap)
        given = {k: v for k, v in d.attrs.items() if not k.startswith("_") and k != "name"}
        for p in self.f._subtree_models.get(sid, ()):
            if p.name not in given and p.default is not None and not autoremap:
                given[p.name] = p.default
        for k, v in given.items():
            if is_blackboard_pointer(v):
                child_bb.remap[k] = pointer_key(v, k)
            else:
                child_bb._entries[k] = _literal_subtree_value(v)
        return self.node(target.root, child_bb, n.path + "/", sid)

    @staticmethod
    def _script(d: NodeDef, tree_id: str) -> Compiled | None:
        port = _SCRIPT_PORT.get(d.type_name)
        if port is None:
            return None
        text = d.attrs.get(port)
        if text is None or is_blackboard_pointer(text):
            raise TreeError(f"'{d.type_name}' needs its '{port}' script as a literal", d.line, tree_id, d.path)
        try:
            return compile_script(text)
        except ScriptSyntaxError as e:
            raise ScriptSyntaxError(e.message, d.line, tree_id, d.path) from None

    def _entry_type(self, key: str, p: PortSpec, d: NodeDef, bb: Blackboard, tree_id: str) -> None:
        """A blackboard entry keeps the type of the first port that used it (BT.CPP 4.10's XML parser: two
        strongly typed ports of different types on one entry fail the tree's creation, unless the entry was
        first a string, which converts to anything; an ``any`` port takes every type)."""
        if p.type == "any":
            return
        owner, k = bb._owner(key, creating=True)
        first = self.entry_types.setdefault((id(owner), k), (p.type, f"'{p.name}' of '{d.type_name}'"))
        if first[0] != p.type and first[0] != "std::string":
            raise TreeError(f"blackboard entry '{key}' was first used as {first[0]} (port {first[1]}) and now as "
                            f"{p.type} (port '{p.name}' of '{d.type_name}'): an entry keeps one type",
                            d.line, tree_id, d.path)

    def _ports(self, n: N.TreeNode, d: NodeDef, spec: NodeSpec, bb: Blackboard, tree_id: str) -> None:
        entries: list[tuple[str, PortSpec]] = []  # checked once every literal value has converted
        for p in spec.ports:
            conv = CONVERTERS.get(p.type)
            raw = d.attrs.get(p.name)
            if raw is None:
                if p.default is not None:
                    n._inputs[p.name] = (False, conv(p.default) if conv else p.default, conv)
                continue
            if is_blackboard_pointer(raw):
                key = pointer_key(raw, p.name)
                entries.append((key, p))
                n._inputs[p.name] = (True, key, conv)
                if p.direction != "input":
                    n._outputs[p.name] = key
                continue
            if p.direction != "input":
                n._outputs[p.name] = raw
            try:
                n._inputs[p.name] = (False, conv(raw) if conv else raw, conv)
            except ValueError:
                raise PortValueError(f"port '{p.name}' of '{d.type_name}': '{raw}' is not a {p.type}",
                                     d.line, tree_id, d.path) from None
        for key, p in entries:
            self._entry_type(key, p, d, bb, tree_id)

    @staticmethod
    def _conditions(n: N.TreeNode, d: NodeDef, tree_id: str) -> None:
        pre = [(a, d.attrs[a]) for a in PRE_CONDITIONS if a in d.attrs]
        post = {a: d.attrs[a] for a in POST_CONDITIONS if a in d.attrs}
        if not pre and not post:
            return
        try:
            pre_c = [(a, compile_script(s)) for a, s in pre]
            post_c = {a: compile_script(s) for a, s in post.items()}
        except ScriptSyntaxError as e:
            raise ScriptSyntaxError(e.message, d.line, tree_id, d.path) from None
        plain_execute = type(n).execute_tick
        n.execute_tick = types.MethodType(_conditional_execute(plain_execute, pre_c, post_c), n)  # type: ignore[method-assign]
        halted = post_c.get("_onHalted")
        if halted is not None:
            plain_halt = type(n).halt_node

            def halt_node(self: N.TreeNode) -> None:
                plain_halt(self)
                halted(self.bb)
            n.halt_node = types.MethodType(halt_node, n)  # type: ignore[method-assign]


def _conditional_execute(plain: Callable[[N.TreeNode], str], pre: list[tuple[str, Compiled]],
                         post: dict[str, Compiled]) -> Callable[[N.TreeNode], str]:
    """BT.CPP's pre-conditions (_failureIf, _successIf, _skipIf, _while) and post-scripts around a tick."""
    on_success = post.get("_onSuccess")
    on_failure = post.get("_onFailure")
    always = post.get("_post")

    def execute(self: N.TreeNode) -> str:
        new: str | None = None
        st = self.status
        for attr, code in pre:
            if st == N.IDLE or st == N.SKIPPED:
                value = to_bool(code(self.bb))
                if value and attr == "_failureIf":
                    new = N.FAILURE
                elif value and attr == "_successIf":
                    new = N.SUCCESS
                elif value and attr == "_skipIf":
                    new = N.SKIPPED
                elif not value and attr == "_while":
                    new = N.SKIPPED
            elif st == N.RUNNING and attr == "_while" and not to_bool(code(self.bb)):
                self.halt_node()
                new = N.SKIPPED
            if new is not None:
                break
        if new is None:
            new = plain(self)
        elif new != N.SKIPPED and new != self.status:
            self.set_status(new)
        if new == N.SUCCESS or new == N.FAILURE:
            hook = on_success if new == N.SUCCESS else on_failure
            if hook is not None:
                hook(self.bb)
            if always is not None:
                always(self.bb)
        return new
    return execute
