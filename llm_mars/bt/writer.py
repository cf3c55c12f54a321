"""Write tree documents: strict v4, every document carrying the TreeNodesModel of its library.

``tree_nodes_model_xml(library)`` is BT.CPP's writeTreeNodesModelXML (Groot2's palette);
``write_document(trees, library)`` is what the project writes wherever it stores a tree,
so Groot2 (and our own validator) can check every document by itself.
"""
from __future__ import annotations

from typing import Mapping, Union
from xml.sax.saxutils import escape

from .builtins import BUILTIN_NAMES
from .errors import DocumentError
from .spec import Library, NodeSpec, PortSpec
from .xml import NodeDef, TreeDef, parse_document, parse_xml, upgrade_names

_ATTR_ENTITIES = {'"': "&quot;", "\n": "&#10;", "\t": "&#9;"}
_TYPE_NAMES = {"unsigned": "unsigned int", "any": ""}  # BT.CPP's demangled names; 'any' writes no type

TreeSource = Union[str, NodeDef, TreeDef]


def _attr(value: str) -> str:
    return escape(value, _ATTR_ENTITIES)


def _port_xml(p: PortSpec) -> str:
    tag = {"input": "input_port", "output": "output_port", "inout": "inout_port"}[p.direction]
    type_name = _TYPE_NAMES.get(p.type, p.type)
    attrs = f' name="{_attr(p.name)}"'
    if type_name:
        attrs += f' type="{_attr(type_name)}"'
    if p.default is not None:
        attrs += f' default="{_attr(p.default)}"'
    if p.description:
        return f"<{tag}{attrs}>{escape(p.description)}</{tag}>"
    return f"<{tag}{attrs}/>"


def _model_entry(spec: NodeSpec, indent: str) -> str:
    inner = [_port_xml(p) for p in spec.ports]
    if spec.description:
        inner.append(f'<MetadataFields><Metadata description="{_attr(spec.description)}"/></MetadataFields>')
    if not inner:
        return f'{indent}<{spec.kind} ID="{_attr(spec.name)}"/>'
    body = "".join(f"\n{indent}  {line}" for line in inner)
    return f'{indent}<{spec.kind} ID="{_attr(spec.name)}">{body}\n{indent}</{spec.kind}>'


def tree_nodes_model_xml(library: Library, include_builtin: bool = False, indent: str = "  ") -> str:
    """The <TreeNodesModel> element of a library, entries sorted by ID (as BT.CPP writes them)."""
    specs = [s for name, s in sorted(library.nodes.items())
             if s.kind != "SubTree" and (include_builtin or name not in BUILTIN_NAMES)]
    if not specs:
        return f"{indent}<TreeNodesModel/>"
    body = "\n".join(_model_entry(s, indent + "  ") for s in specs)
    return f"{indent}<TreeNodesModel>\n{body}\n{indent}</TreeNodesModel>"


def node_xml(node: NodeDef, indent: str = "    ", step: str = "  ", uids: Mapping[str, int] | None = None) -> str:
    """A node in compact syntax (SubTree keeps its ID attribute); ``uids`` adds BT.CPP's _uid metadata."""
    tag = node.type_name
    attrs = ""
    if node.subtree_id is not None:
        attrs += f' ID="{_attr(node.subtree_id)}"'
    if node.name is not None:
        attrs += f' name="{_attr(node.name)}"'
    for k, v in node.attrs.items():
        if k in ("_uid", "_fullpath"):
            continue
        attrs += f' {k}="{_attr(v)}"'
    if uids is not None and node.path in uids:
        attrs += f' _uid="{uids[node.path]}"'
    if not node.children:
        return f"{indent}<{tag}{attrs}/>"
    inner = "\n".join(node_xml(c, indent + step, step, uids) for c in node.children)
    return f"{indent}<{tag}{attrs}>\n{inner}\n{indent}</{tag}>"


def _as_node(tree_id: str, src: TreeSource) -> NodeDef:
    if isinstance(src, TreeDef):
        return src.root
    if isinstance(src, NodeDef):
        return src
    text = src.strip()
    el = parse_xml(text)
    if el.tag == "root":
        doc = parse_document(text)
        if tree_id not in doc.trees:
            raise DocumentError(f"the document given for '{tree_id}' has no tree '{tree_id}'")
        return doc.trees[tree_id].root
    if el.tag != "BehaviorTree":
        text = f'<BehaviorTree ID="{_attr(tree_id)}">{text}</BehaviorTree>'
    doc = parse_document(f'<root BTCPP_format="4">{text}</root>')
    return upgrade_names(next(iter(doc.trees.values())).root)


def write_document(trees: Mapping[str, TreeSource], library: Library, main_tree: str | None = None) -> str:
    """A strict v4 document: one <BehaviorTree> per entry, then the library's <TreeNodesModel>; with
    several trees, ``main_tree_to_execute`` (the first tree unless ``main_tree`` names another).

    A tree is given as its root node's XML (compact or explicit), a <BehaviorTree> element,
    a whole document holding a tree of that ID, or a parsed NodeDef/TreeDef. v3 input is
    converted on the way (renames), so what is written is always format 4.
    """
    if not trees:
        raise DocumentError("write_document needs at least one tree")
    if main_tree is not None and main_tree not in trees:
        raise DocumentError(f"main tree '{main_tree}' is not among the trees ({', '.join(trees)})")
    if main_tree is None and len(trees) > 1:
        # BehaviorTree.CPP refuses a file of several trees that names none to execute; the first is
        # the one a reader without a choice would run (each robot's loader picks its own by ID).
        main_tree = next(iter(trees))
    head = '<root BTCPP_format="4"'
    if main_tree is not None:
        head += f' main_tree_to_execute="{_attr(main_tree)}"'
    parts = [head + ">"]
    for tid, src in trees.items():
        root = _as_node(tid, src)
        parts.append(f'  <BehaviorTree ID="{_attr(tid)}">\n{node_xml(root)}\n  </BehaviorTree>')
    parts.append(tree_nodes_model_xml(library))
    parts.append("</root>")
    return "\n".join(parts) + "\n"
