"""Parse BehaviorTree.CPP XML (format 4, and format 3 converted to 4) into a Document.

Parsing is safe against hostile input: expat with DOCTYPE and entity declarations refused,
size, depth and element-count limits checked before the document is built. Every element
keeps its line number, and every node gets a stable id, its path in the XML ("0/1/3": the
root child of the BehaviorTree is "0", its second child "0/1"), so two replays match.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any
from xml.parsers import expat

from .builtins import V3_NODE_RENAMES, V3_PORT_RENAMES
from .errors import DocumentError, UnsafeXMLError, XMLSyntaxError
from .spec import Library, NodeKind, NodeSpec, PortSpec, PortType

MAX_XML_CHARS = 2_000_000
MAX_DEPTH = 128
MAX_ELEMENTS = 50_000

EXPLICIT_TAGS: frozenset[str] = frozenset(("Action", "Condition", "Control", "Decorator"))


@dataclass
class XmlElement:
    tag: str
    attrs: dict[str, str]
    line: int
    children: list[XmlElement] = field(default_factory=list)
    text: str = ""


def parse_xml(text: str) -> XmlElement:
    """Well-formed XML -> element tree with line numbers; refuses DOCTYPE/entities and oversize input."""
    if len(text) > MAX_XML_CHARS:
        raise UnsafeXMLError(f"document of {len(text)} characters exceeds the limit of {MAX_XML_CHARS}")
    parser = expat.ParserCreate()
    root: list[XmlElement] = []
    stack: list[XmlElement] = []
    count = [0]

    def start(tag: str, attrs: dict[str, str]) -> None:
        count[0] += 1
        if count[0] > MAX_ELEMENTS:
            raise UnsafeXMLError(f"more than {MAX_ELEMENTS} elements", line=parser.CurrentLineNumber)
        if len(stack) >= MAX_DEPTH:
            raise UnsafeXMLError(f"elements nested deeper than {MAX_DEPTH}", line=parser.CurrentLineNumber)
        el = XmlElement(tag, dict(attrs), parser.CurrentLineNumber)
        if stack:
            stack[-1].children.append(el)
        else:
            root.append(el)
        stack.append(el)

    def end(tag: str) -> None:
        stack.pop()

    def chars(data: str) -> None:
        if stack:
            stack[-1].text += data

    def refuse_doctype(*_: Any) -> None:
        raise UnsafeXMLError("DOCTYPE declarations are not accepted", line=parser.CurrentLineNumber)

    def refuse_entity(*_: Any) -> None:
        raise UnsafeXMLError("entity declarations are not accepted", line=parser.CurrentLineNumber)

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = chars
    parser.StartDoctypeDeclHandler = refuse_doctype
    parser.EntityDeclHandler = refuse_entity
    parser.ExternalEntityRefHandler = refuse_entity
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    try:
        parser.Parse(text, True)
    except expat.ExpatError as e:
        raise XMLSyntaxError(f"malformed XML: {expat.ErrorString(e.code)}", line=e.lineno) from None
    if not root:
        raise XMLSyntaxError("empty document")
    return root[0]


@dataclass
class NodeDef:
    """One node of a tree as written: its model ID, ports (attributes), children, where it is."""

    type_name: str
    attrs: dict[str, str]
    line: int
    path: str
    children: list[NodeDef] = field(default_factory=list)
    name: str | None = None
    explicit_kind: str | None = None  # "Action" for <Action ID="..."/>
    subtree_id: str | None = None  # for SubTree

    @property
    def instance_name(self) -> str:
        return self.name or self.subtree_id or self.type_name

    def walk(self) -> list[NodeDef]:
        """This node and its descendants, depth-first pre-order (BT.CPP's uid order within one tree)."""
        out: list[NodeDef] = []
        stack = [self]
        while stack:
            n = stack.pop()
            out.append(n)
            stack.extend(reversed(n.children))
        return out


@dataclass
class TreeDef:
    id: str
    root: NodeDef
    line: int


@dataclass
class Document:
    trees: dict[str, TreeDef]
    main_tree: str | None
    format: str  # "4", or "3" when the input was converted
    model: Library | None = None  # the document's <TreeNodesModel>, if any
    subtree_models: dict[str, tuple[PortSpec, ...]] = field(default_factory=dict)
    model_lines: dict[str, int] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)

    @property
    def main_tree_id(self) -> str:
        if self.main_tree is not None:
            return self.main_tree
        return next(iter(self.trees))


_TYPE_ALIASES: dict[str, PortType] = {
    "std::string": "std::string", "string": "std::string", "std::basic_string<char>": "std::string",
    "int": "int", "long": "int", "int64_t": "int", "long long": "int", "short": "int", "int32_t": "int",
    "unsigned": "unsigned", "unsigned int": "unsigned", "uint32_t": "unsigned", "uint64_t": "unsigned",
    "unsigned long": "unsigned", "size_t": "unsigned",
    "double": "double", "float": "double",
    "bool": "bool",
}


def normalize_port_type(type_name: str | None) -> PortType:
    """BT.CPP's demangled type names -> the runtime's port types (anything else: 'any')."""
    if not type_name:
        return "any"
    return _TYPE_ALIASES.get(type_name.strip(), "any")


def _strtobool(value: str) -> bool:
    return value.strip().lower() in ("1", "true", "yes", "t")


def _convert_v3(el: XmlElement) -> tuple[str, dict[str, str]]:
    """v3 -> v4 for one node element: renames and SubTree remapping syntax (see convert_v3_to_v4.py)."""
    tag, attrs = el.tag, dict(el.attrs)
    if tag == "SubTree":  # a v3 SubTree remaps by key name, without braces
        out: dict[str, str] = {}
        for k, v in attrs.items():
            if k == "__shared_blackboard":
                if _strtobool(v):
                    out["_autoremap"] = "true"
            elif k in ("ID", "name") or (v.startswith("{") and v.endswith("}")):
                out[k] = v
            else:
                out[k] = "{" + v + "}"
        return tag, out
    if tag == "SubTreePlus":
        if "__autoremap" in attrs:
            attrs["_autoremap"] = attrs.pop("__autoremap")
        return "SubTree", attrs
    if tag in EXPLICIT_TAGS and attrs.get("ID") in V3_NODE_RENAMES:
        attrs["ID"] = V3_NODE_RENAMES[attrs["ID"]]
    tag = V3_NODE_RENAMES.get(tag, tag)
    node_type = attrs.get("ID", tag) if tag in EXPLICIT_TAGS else tag
    for old, new in V3_PORT_RENAMES.get(node_type, {}).items():
        if old in attrs:
            attrs[new] = attrs.pop(old)
    return tag, attrs


def upgrade_names(node: NodeDef) -> NodeDef:
    """Apply the v3 -> v4 renames to a tree parsed as v4 (a fragment of unknown format), in place.

    Only renames: a v4 SubTree's literal ports must not be rewritten as v3 key remaps.
    """
    for n in node.walk():
        if n.type_name == "SubTreePlus":
            n.type_name = "SubTree"
            n.subtree_id = n.attrs.pop("ID", n.subtree_id)
            if "__autoremap" in n.attrs:
                n.attrs["_autoremap"] = n.attrs.pop("__autoremap")
        n.type_name = V3_NODE_RENAMES.get(n.type_name, n.type_name)
        for old, new in V3_PORT_RENAMES.get(n.type_name, {}).items():
            if old in n.attrs:
                n.attrs[new] = n.attrs.pop(old)
    return node


def _node_def(el: XmlElement, path: str, tree_id: str, v3: bool) -> NodeDef:
    tag, attrs = _convert_v3(el) if v3 else (el.tag, dict(el.attrs))
    name = attrs.pop("name", None)
    explicit_kind = None
    subtree_id = None
    if tag in EXPLICIT_TAGS:
        if "ID" not in attrs:
            raise DocumentError(f"<{tag}> needs an ID attribute", el.line, tree_id, path)
        explicit_kind = tag
        type_name = attrs.pop("ID")
    elif tag == "SubTree":
        if "ID" not in attrs:
            raise DocumentError("<SubTree> needs an ID attribute", el.line, tree_id, path)
        subtree_id = attrs.pop("ID")
        type_name = "SubTree"
    else:
        type_name = tag
    node = NodeDef(type_name, attrs, el.line, path, [], name, explicit_kind, subtree_id)
    node.children = [_node_def(c, f"{path}/{i}", tree_id, v3) for i, c in enumerate(el.children)]
    return node


def _parse_model(el: XmlElement) -> tuple[Library, dict[str, tuple[PortSpec, ...]], dict[str, int]]:
    specs: dict[str, NodeSpec] = {}
    subtrees: dict[str, tuple[PortSpec, ...]] = {}
    lines: dict[str, int] = {}
    for m in el.children:
        if m.tag not in EXPLICIT_TAGS and m.tag != "SubTree":
            raise DocumentError(f"unexpected <{m.tag}> in <TreeNodesModel>", m.line)
        if "ID" not in m.attrs:
            raise DocumentError(f"<{m.tag}> in <TreeNodesModel> needs an ID", m.line)
        ports = []
        description = ""
        for p in m.children:
            if p.tag == "description":
                description = p.text.strip()
                continue
            if p.tag == "MetadataFields":
                continue
            direction = {"input_port": "input", "output_port": "output", "inout_port": "inout"}.get(p.tag)
            if direction is None or "name" not in p.attrs:
                raise DocumentError(f"unexpected <{p.tag}> in the model of '{m.attrs['ID']}'", p.line)
            default = p.attrs.get("default")
            ports.append(PortSpec(p.attrs["name"], normalize_port_type(p.attrs.get("type")), direction,  # type: ignore[arg-type]
                                  required=default is None and direction == "input", default=default,
                                  description=p.text.strip()))
        mid = m.attrs["ID"]
        lines[mid] = m.line
        if m.tag == "SubTree":
            subtrees[mid] = tuple(ports)
            continue
        kind: NodeKind = m.tag  # type: ignore[assignment]
        lo, hi = {"Control": (1, None), "Decorator": (1, 1)}.get(kind, (0, 0))
        specs[mid] = NodeSpec(mid, kind, tuple(ports), description or m.attrs.get("description", ""), lo, hi)
    return Library(specs), subtrees, lines


def parse_document(text: str) -> Document:
    """Parse a tree document (not validated against a library: see validate.validate_document)."""
    root = parse_xml(text)
    if root.tag != "root":
        raise DocumentError(f"the document element must be <root>, not <{root.tag}>", root.line)
    fmt = root.attrs.get("BTCPP_format")
    warnings: list[str] = []
    if fmt is None:
        # BehaviorTree.CPP 4 reads such a file as format 4 and warns; reading it as 3 would turn literal
        # SubTree ports into remaps (first="stack_pink_3" -> {stack_pink_3}).
        warnings.append("no BTCPP_format attribute: read as format 4 (give BTCPP_format=\"3\" for a v3 file)")
        fmt = "4"
    elif fmt not in ("3", "4"):
        raise DocumentError(f"unsupported BTCPP_format '{fmt}' (expected 3 or 4)", root.line)
    v3 = fmt == "3"
    if v3 and "BTCPP_format" in root.attrs:
        warnings.append("BTCPP_format 3: converted to 4")
    tree_elements = [c for c in root.children if c.tag == "BehaviorTree"]
    model: Library | None = None
    subtree_models: dict[str, tuple[PortSpec, ...]] = {}
    model_lines: dict[str, int] = {}
    for c in root.children:
        if c.tag == "TreeNodesModel":
            if model is not None:
                raise DocumentError("more than one <TreeNodesModel>", c.line)
            model, subtree_models, model_lines = _parse_model(c)
        elif c.tag == "include":
            raise DocumentError("<include> is not supported: put every tree in one document", c.line)
        elif c.tag != "BehaviorTree":
            raise DocumentError(f"unexpected <{c.tag}> under <root>", c.line)
    if not tree_elements:
        raise DocumentError("the document has no <BehaviorTree>", root.line)
    trees: dict[str, TreeDef] = {}
    for t in tree_elements:
        tid = t.attrs.get("ID")
        if tid is None:
            if len(tree_elements) > 1:
                raise DocumentError("with several <BehaviorTree> every tree needs an ID", t.line)
            tid = root.attrs.get("main_tree_to_execute", "MainTree")
            warnings.append(f"<BehaviorTree> without ID: named '{tid}'")
        if tid in trees:
            raise DocumentError(f"two trees with ID '{tid}'", t.line, tid)
        if len(t.children) != 1:
            raise DocumentError(f"<BehaviorTree ID=\"{tid}\"> must have exactly one child, "
                                f"it has {len(t.children)}", t.line, tid)
        trees[tid] = TreeDef(tid, _node_def(t.children[0], "0", tid, v3), t.line)
    main = root.attrs.get("main_tree_to_execute")
    if main is not None and main not in trees:
        raise DocumentError(f"main_tree_to_execute '{main}' is not a tree of the document "
                            f"(trees: {', '.join(trees)})", root.line)
    if main is None and len(trees) == 1:
        main = next(iter(trees))
    return Document(trees, main, fmt, model, subtree_models, model_lines, warnings)
