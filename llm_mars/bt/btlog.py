"""Export a robot's node transitions as a BT.CPP FileLogger2 ``.btlog`` (what Groot2 replays).

Layout, checked against BehaviorTree.CPP 4.10's src/loggers/bt_file_logger_v2.cpp (4.3 onward):
  18 bytes  the ASCII header ``BTCPP4-FileLogger2``
  uint8     protocol version, 1
  int32 LE  length N of the tree XML
  N bytes   the tree XML (WriteTreeToXML with metadata: every node has its _uid)
  int64 LE  first timestamp [us]
  9 bytes per transition: 6-byte LE time [us] since the first timestamp, uint16 LE node uid,
            uint8 status (IDLE 0, RUNNING 1, SUCCESS 2, FAILURE 3, SKIPPED 4).
Node uids follow BT.CPP: 1, 2, ... in depth-first pre-order of the instantiated tree, each
SubTree's nodes following the SubTree node. Times are simulation time, never the wall clock.
Groot2 (and BT.CPP's own reader) refuse a file without the header: BT.CPP 4.2 wrote none.
"""
from __future__ import annotations

import os
import re
import struct
from pathlib import Path
from typing import Iterable

from ..msgs.bt import NodeTransitioned
from .errors import BTError, DocumentError
from .nodes import STATUS_CODE
from .spec import Library
from .validate import full_library
from .writer import _attr, node_xml, tree_nodes_model_xml
from .xml import Document, NodeDef, parse_document

MAGIC = b"BTCPP4-FileLogger2"
PROTOCOL = 1
_HEAD = len(MAGIC) + 1  # header and protocol byte, before the XML length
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
    """The tree as BT.CPP's FileLogger2 stores it: one <BehaviorTree> per instance, _uid on every node, and
    on each SubTree node the _fullpath of the instance it opens (how Groot2 finds that instance's nodes)."""
    instances, uids = _instances(doc, tree_id)
    opened = {uids[prefix[:-1]]: instance for _, instance, _, prefix in instances if prefix}
    parts = ['<root BTCPP_format="4">']
    for tid, instance, root, prefix in instances:
        body = node_xml(_prefixed(root, prefix), uids=uids)
        body = _UID_ATTR.sub(lambda m: _with_fullpath(m, opened), body)
        parts.append(f'  <BehaviorTree ID="{tid}" _fullpath="{instance}">\n{body}\n  </BehaviorTree>')
    used = {n.type_name for _, _, r, _ in instances for n in r.walk()}
    lib = full_library(library if library is not None else doc.model)
    parts.append(tree_nodes_model_xml(Library({k: v for k, v in lib.nodes.items() if k in used}),
                                      include_builtin=True))
    parts.append("</root>")
    return "\n".join(parts)


# _uid is an element's last attribute and attribute values are escaped: a match is that element's own
_UID_ATTR = re.compile(r' _uid="(\d+)"/?>')


def _with_fullpath(m: re.Match[str], opened: dict[int, str]) -> str:
    uid = int(m[1])
    return (f' _fullpath="{_attr(opened[uid])}"' if uid in opened else "") + m[0]


def _prefixed(n: NodeDef, prefix: str) -> NodeDef:
    return NodeDef(n.type_name, n.attrs, n.line, prefix + n.path, [_prefixed(c, prefix) for c in n.children],
                   n.name, n.explicit_kind, n.subtree_id)


def write_btlog(tree_xml: str, transitions: Iterable[tuple[int, int, str]], start_ns: int = 0) -> bytes:
    """Bytes of a .btlog: ``transitions`` are (t_ns, uid, status name), t_ns >= start_ns."""
    xml = tree_xml.encode("utf-8")
    out = bytearray(MAGIC + bytes([PROTOCOL]))
    out += struct.pack("<i", len(xml))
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


def btlogs_from_log(log: str | os.PathLike[str]) -> list[tuple[str, bytes]]:
    """(file name, .btlog bytes) for every tree a robot of ours ran in the match logged at ``log``.

    A robot's first tree gives ``<robot>.btlog``; a tree given later in the match (a new command)
    ``<robot>.2.btlog`` and so on. Each file starts at its tree's TreeGenerated time; the nodes a new
    tree's arrival halts (their transitions to IDLE at that time, before the new tree's first tick)
    belong to the tree they were in. Raises BTError naming the log when it holds no tree.
    """
    from ..log.reader import LogReader
    from ..msgs.bt import TreeGenerated
    from ..names import OUR_ROBOTS
    from .library import robot_library

    reader = LogReader(log)
    topics = [t.format(robot=r) for r in OUR_ROBOTS for t in (TreeGenerated.TOPIC, NodeTransitioned.TOPIC)]
    # per robot: [tree event, its transitions]
    segments: dict[str, list[tuple[TreeGenerated, list[NodeTransitioned]]]] = {}
    halting: dict[str, int] = {}  # robot -> the time its new tree arrived, while the old one's halts come in
    for record in reader.records(topics=topics):
        e = record.event
        if isinstance(e, TreeGenerated):
            if segments.get(e.robot):
                halting[e.robot] = e.t_ns
            segments.setdefault(e.robot, []).append((e, []))
        elif isinstance(e, NodeTransitioned):
            robot_segments = segments.get(e.robot)
            if not robot_segments:
                raise BTError(f"{log}: a transition of {e.robot} at {e.t_ns} ns comes before its tree")
            if halting.get(e.robot) == e.t_ns and e.status == "IDLE":
                robot_segments[-2][1].append(e)
            else:
                halting.pop(e.robot, None)
                robot_segments[-1][1].append(e)
    if not segments:
        raise BTError(f"{log}: the log holds no behaviour tree (no /<robot>/bt/tree message)")
    out: list[tuple[str, bytes]] = []
    robots = robot_library()
    for robot in OUR_ROBOTS:
        for i, (tree, events) in enumerate(segments.get(robot, []), start=1):
            doc = parse_document(tree.xml)
            tree_id = robot if robot in doc.trees else doc.main_tree_id
            library = robots.merged(*doc.model.nodes.values()) if doc.model is not None else robots
            try:
                data = btlog_from_events(tree.xml, tree_id, events, tree.t_ns, library)
            except BTError as err:
                raise BTError(f"{log}: {err}") from None
            out.append((f"{robot}.btlog" if i == 1 else f"{robot}.{i}.btlog", data))
    return out


def export_btlogs(log: str | os.PathLike[str], out_dir: str | os.PathLike[str]) -> list[Path]:
    """Write ``btlogs_from_log(log)`` into ``out_dir`` (made if missing); returns the paths written."""
    files = btlogs_from_log(log)
    folder = Path(out_dir)
    if folder.exists() and not folder.is_dir():
        raise BTError(f"--btlog {folder}: is a file; give a folder")
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, data in files:
        path = folder / name
        path.write_bytes(data)
        paths.append(path)
    return paths


def read_btlog(data: bytes) -> tuple[str, int, list[tuple[int, int, int]]]:
    """(tree XML, first timestamp [us], [(dt_us, uid, status code)]) of .btlog bytes; BTError for a file
    without the FileLogger2 header (BT.CPP 4.2's, or not a .btlog) or a cut one."""
    if data[:len(MAGIC)] != MAGIC:
        raise BTError(f".btlog: no {MAGIC.decode()} header (a BT.CPP 4.2 file, or not a .btlog)")
    if len(data) < _HEAD + 4 or data[len(MAGIC)] != PROTOCOL:
        raise BTError(f".btlog: protocol {data[len(MAGIC)] if len(data) > len(MAGIC) else 'missing'}, "
                      f"expected {PROTOCOL}")
    (n,) = struct.unpack_from("<i", data, _HEAD)
    pos = _HEAD + 4
    if n < 0 or len(data) < pos + n + 8:
        raise BTError(f".btlog: XML length {n} does not fit a file of {len(data)} bytes")
    xml = data[pos:pos + n].decode("utf-8")
    (start_us,) = struct.unpack_from("<q", data, pos + n)
    rows = []
    pos += n + 8
    if (len(data) - pos) % 9:
        raise BTError(".btlog: truncated transition record")
    while pos < len(data):
        dt = int.from_bytes(data[pos:pos + 6], "little")
        uid, status = struct.unpack_from("<HB", data, pos + 6)
        rows.append((dt, uid, status))
        pos += 9
    return xml, start_us, rows
