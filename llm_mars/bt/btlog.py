"""Export a robot's node transitions as a BT.CPP FileLogger2 ``.btlog`` (what Groot2 replays).

Layout, checked against BehaviorTree.CPP src/loggers/bt_file_logger_v2.cpp (4.x):
  int32 LE  length N of the tree XML
  N bytes   the tree XML (WriteTreeToXML with metadata: every node has its _uid)
  int64 LE  first timestamp [us]
  9 bytes per transition: 6-byte LE time [us] since the first timestamp, uint16 LE node uid,
            uint8 status (IDLE 0, RUNNING 1, SUCCESS 2, FAILURE 3, SKIPPED 4).
Node uids follow BT.CPP: 1, 2, ... in depth-first pre-order of the instantiated tree, each
SubTree's nodes following the SubTree node. Times are simulation time, never the wall clock.
"""
from __future__ import annotations

import struct
from typing import Iterable

from ..msgs.bt import NodeTransitioned
from .errors import BTError, DocumentError
from .nodes import STATUS_CODE
from .spec import Library
from .validate import full_library
from .writer import node_xml, tree_nodes_model_xml
from .xml import Document, NodeDef, parse_document

_MAX_US = (1 << 48) - 1


def _instances(doc: Document, tree_id: str) -> tuple[list[tuple[str, str, NodeDef, str]], dict[str, int]]:
    """(tree ID, instance path, root NodeDef, path prefix) of the tree and each SubTree instance in uid
    order, and the uid of every node path."""
    out: list[tuple[str, str, NodeDef, str]] = []
    counter = [0]
    uids: dict[str, int] = {}

    def walk(tid: str, instance: str, prefix: str, depth: int) -> None:
        if depth > 64:
            raise DocumentError(f"SubTrees nested deeper than 64 under '{tree_id}' (recursive?)")
        if tid not in doc.trees:
            raise DocumentError(f"SubTree refers to a missing tree '{tid}'")
        out.append((tid, instance, doc.trees[tid].root, prefix))

        def visit(n: NodeDef) -> None:
            counter[0] += 1
            path = prefix + n.path
            uids[path] = counter[0]
            if n.type_name == "SubTree" and n.subtree_id is not None:
                name = n.name or f"{n.subtree_id}::{counter[0]}"
                walk(n.subtree_id, f"{instance}/{name}" if instance else name, path + "/", depth + 1)
            for c in n.children:
                visit(c)
        visit(doc.trees[tid].root)

    walk(tree_id, "", "", 0)
    return out, uids


def node_uids(doc: Document, tree_id: str) -> dict[str, int]:
    """Stable path id -> BT.CPP uid for the instantiated tree ``tree_id`` (same as Tree.nodes[i].uid)."""
    return _instances(doc, tree_id)[1]


def btlog_tree_xml(doc: Document, tree_id: str, library: Library | None = None) -> str:
    """The tree as BT.CPP's FileLogger2 stores it: one <BehaviorTree> per instance, _uid on every node."""
    instances, uids = _instances(doc, tree_id)
    parts = ['<root BTCPP_format="4">']
    for tid, instance, root, prefix in instances:
        body = node_xml(_prefixed(root, prefix), uids=uids)
        parts.append(f'  <BehaviorTree ID="{tid}" _fullpath="{instance}">\n{body}\n  </BehaviorTree>')
    used = {n.type_name for _, _, r, _ in instances for n in r.walk()}
    lib = full_library(library if library is not None else doc.model)
    parts.append(tree_nodes_model_xml(Library({k: v for k, v in lib.nodes.items() if k in used}),
                                      include_builtin=True))
    parts.append("</root>")
    return "\n".join(parts)


def _prefixed(n: NodeDef, prefix: str) -> NodeDef:
    return NodeDef(n.type_name, n.attrs, n.line, prefix + n.path, [_prefixed(c, prefix) for c in n.children],
                   n.name, n.explicit_kind, n.subtree_id)


def write_btlog(tree_xml: str, transitions: Iterable[tuple[int, int, str]], start_ns: int = 0) -> bytes:
    """Bytes of a .btlog: ``transitions`` are (t_ns, uid, status name), t_ns >= start_ns."""
    xml = tree_xml.encode("utf-8")
    out = bytearray(struct.pack("<i", len(xml)))
    out += xml
    out += struct.pack("<q", start_ns // 1000)
    for t_ns, uid, status in transitions:
        dt_us = (t_ns - start_ns) // 1000
        if not 0 <= dt_us <= _MAX_US:
            raise BTError(f".btlog: transition at {t_ns} ns is before the start ({start_ns} ns) or too late")
        if not 0 < uid < 65536:
            raise BTError(f".btlog: node uid {uid} does not fit 16 bits")
        out += dt_us.to_bytes(6, "little") + struct.pack("<HB", uid, STATUS_CODE[status])
    return bytes(out)


def btlog_from_events(document_xml: str, tree_id: str, events: Iterable[NodeTransitioned], start_ns: int = 0,
                      library: Library | None = None) -> bytes:
    """A robot's .btlog from its logged NodeTransitioned events and the document its tree came from."""
    doc = parse_document(document_xml)
    uids = node_uids(doc, tree_id)
    rows = []
    for e in events:
        uid = uids.get(e.node_id)
        if uid is None:
            raise BTError(f".btlog: node '{e.node_id}' of robot {e.robot} is not in tree '{tree_id}'")
        rows.append((e.t_ns, uid, e.status))
    return write_btlog(btlog_tree_xml(doc, tree_id, library), rows, start_ns)


def read_btlog(data: bytes) -> tuple[str, int, list[tuple[int, int, int]]]:
    """(tree XML, first timestamp [us], [(dt_us, uid, status code)]) of .btlog bytes."""
    (n,) = struct.unpack_from("<i", data, 0)
    xml = data[4:4 + n].decode("utf-8")
    (start_us,) = struct.unpack_from("<q", data, 4 + n)
    rows = []
    pos = 12 + n
    if (len(data) - pos) % 9:
        raise BTError(".btlog: truncated transition record")
    while pos < len(data):
        dt = int.from_bytes(data[pos:pos + 6], "little")
        uid, status = struct.unpack_from("<HB", data, pos + 6)
        rows.append((dt, uid, status))
        pos += 9
    return xml, start_us, rows
