"""Observers -> NodeTransitioned/TreeTicked events; .btlog bytes in BT.CPP FileLogger2's layout."""
from __future__ import annotations

import struct
import xml.etree.ElementTree as ET

import pytest

from llm_mars.bt.btlog import (
    btlog_from_events, btlog_tree_xml, btlogs_from_log, node_uids, read_btlog, write_btlog,
)
from llm_mars.bt.errors import BTError
from llm_mars.bt.observe import StatusCounter, events_from_tree
from llm_mars.bt.runtime import ManualClock
from llm_mars.bt.xml import parse_document
from llm_mars.cli import main
from llm_mars.log import LogWriter, read_records
from llm_mars.match import MatchRunner, MatchSpec, play_to_log
from llm_mars.msgs import RunStarted
from llm_mars.msgs.bt import NodeTransitioned, TreeGenerated, TreeTicked
from llm_mars.record import ListSink

from .helpers import make_tree

DOC = ('<root BTCPP_format="4" main_tree_to_execute="T"><BehaviorTree ID="T"><Sequence>'
       '<Count/><SubTree ID="S" k="{count}"/><Busy name="b" ticks="1"/></Sequence></BehaviorTree>'
       '<BehaviorTree ID="S"><Inverter><Flag key="missing_is_false"/></Inverter></BehaviorTree></root>')


def _run(clock: ManualClock) -> ListSink:
    tree, _ = make_tree(DOC, {"missing_is_false": False}, clock=clock)
    sink = ListSink()
    events_from_tree(tree, sink, "black_samurai")
    for _ in range(2):
        tree.tick_once()
        clock.advance_ms(100)
    return sink


def test_event_emitter_writes_every_transition_and_tick():
    sink = _run(ManualClock())
    ticks = sink.events(TreeTicked)
    assert [(e.t_ns, e.tick, e.status) for e in ticks] == [(0, 0, "RUNNING"), (100_000_000, 1, "SUCCESS")]
    trans = sink.events(NodeTransitioned)
    first = [(e.node_id, e.node_type, e.previous, e.status) for e in trans if e.t_ns == 0]
    assert first == [("0", "Sequence", "IDLE", "RUNNING"), ("0/0", "Count", "IDLE", "SUCCESS"),
                     ("0/1", "SubTree", "IDLE", "RUNNING"), ("0/1/0", "Inverter", "IDLE", "RUNNING"),
                     ("0/1/0/0", "Flag", "IDLE", "FAILURE"), ("0/1/0/0", "Flag", "FAILURE", "IDLE"),
                     ("0/1/0", "Inverter", "RUNNING", "SUCCESS"), ("0/1/0", "Inverter", "SUCCESS", "IDLE"),
                     ("0/1", "SubTree", "RUNNING", "SUCCESS"), ("0/2", "Busy", "IDLE", "RUNNING")]
    assert {r.topic for r in sink.records} == {"/black_samurai/bt/transition", "/black_samurai/bt/tick"}
    assert trans[-1].node_id == "0" and trans[-1].status == "IDLE"  # the completed root is reset


def test_two_replays_give_identical_events():
    a, b = _run(ManualClock()), _run(ManualClock())
    assert [r.event for r in a.records] == [r.event for r in b.records]


def test_status_counter_counts_per_node():
    tree, _ = make_tree('<RetryUntilSuccessful num_attempts="3"><Count result="FAILURE"/></RetryUntilSuccessful>')
    counter = tree.add_observer(StatusCounter())
    tree.tick_once()
    assert counter.stats["0/0"].failure == 3 and counter.stats["0"].failure == 1


def test_uids_follow_bt_cpp_depth_first_order_with_subtrees_inlined():
    tree, _ = make_tree(DOC, {"missing_is_false": False})
    expected = {"0": 1, "0/0": 2, "0/1": 3, "0/1/0": 4, "0/1/0/0": 5, "0/2": 6}
    assert {n.path: n.uid for n in tree.nodes} == expected
    assert node_uids(parse_document(DOC), "T") == expected


def test_btlog_bytes_layout():
    xml = "<root/>"
    data = write_btlog(xml, [(2_000_000, 3, "RUNNING"), (2_500_000 + 999, 3, "SUCCESS"),
                             (3_000_000, 258, "IDLE"), (3_000_000, 1, "SKIPPED")], start_ns=1_000_000)
    assert data[:18] == b"BTCPP4-FileLogger2" and data[18] == 1  # header, protocol
    assert data[19:23] == struct.pack("<i", 7) and data[23:30] == b"<root/>"
    assert data[30:38] == (1000).to_bytes(8, "little")  # start [us]
    rows = data[38:]
    assert len(rows) == 4 * 9
    assert rows[:9] == bytes([0xE8, 0x03, 0, 0, 0, 0, 3, 0, 1])  # +1000 us, uid 3, RUNNING
    assert rows[9:18] == (1500).to_bytes(6, "little") + b"\x03\x00\x02"
    assert rows[18:27] == (2000).to_bytes(6, "little") + b"\x02\x01\x00"  # uid 258 little-endian, IDLE
    assert rows[27:] == (2000).to_bytes(6, "little") + b"\x01\x00\x04"
    assert read_btlog(data) == (xml, 1000, [(1000, 3, 1), (1500, 3, 2), (2000, 258, 0), (2000, 1, 4)])


def test_btlog_from_logged_events_maps_paths_to_uids():
    sink = _run(ManualClock(10_000_000))
    events = [e for e in sink.events(NodeTransitioned)]
    data = btlog_from_events(DOC, "T", events, start_ns=10_000_000)
    xml, start_us, rows = read_btlog(data)
    assert start_us == 10_000
    assert rows[0] == (0, 1, 1) and rows[3] == (0, 4, 1)  # Sequence RUNNING, Inverter RUNNING
    assert len(rows) == len(events)
    assert rows[-1][0] == 100_000  # the last transitions happen at the second tick, +100 ms
    assert '_uid="5"' in xml and '<BehaviorTree ID="S" _fullpath="S::3">' in xml
    assert xml == btlog_tree_xml(parse_document(DOC), "T")


# -- a .btlog of a real match, read by a reader written from BT.CPP 4.10's bt_file_logger_v2.cpp ------------
# FileLogger2 writes "BTCPP4-FileLogger2", the protocol byte 1, an int32 LE XML length, the XML
# (WriteTreeToXML with _uid metadata), an int64 LE first timestamp [us], then 9-byte records: a 6-byte LE
# offset [us] from that timestamp, a uint16 LE node uid and a uint8 NodeStatus (IDLE 0 .. SKIPPED 4).
V2_HEADER = b"BTCPP4-FileLogger2"
V2_STATUS = {0: "IDLE", 1: "RUNNING", 2: "SUCCESS", 3: "FAILURE", 4: "SKIPPED"}

MATCH_TREE = ('<root BTCPP_format="4" main_tree_to_execute="black_samurai">'
              '<BehaviorTree ID="black_samurai"><Sequence><SubTree ID="Go"/><FunnyAction/></Sequence>'
              '</BehaviorTree>'
              '<BehaviorTree ID="Go"><Fallback><GoTo place="wp_3"/><AlwaysFailure/></Fallback></BehaviorTree>'
              '</root>')


def parse_v2(data: bytes) -> tuple[str, int, list[tuple[int, int, str]]]:
    """(XML, first timestamp [us], [(offset us, uid, status name)]); ValueError for anything else."""
    if len(data) < 19 or data[:18] != V2_HEADER:
        raise ValueError("no BTCPP4-FileLogger2 header")
    if data[18] != 1:
        raise ValueError(f"protocol {data[18]}")
    (xml_len,) = struct.unpack("<i", data[19:23])
    end = 23 + xml_len
    if xml_len < 0 or end + 8 > len(data):
        raise ValueError("XML length past the end")
    xml = data[23:end].decode("utf-8")
    (first_us,) = struct.unpack("<q", data[end:end + 8])
    body = data[end + 8:]
    if len(body) % 9:
        raise ValueError("cut transition")
    rows = []
    for i in range(0, len(body), 9):
        (uid,) = struct.unpack("<H", body[i + 6:i + 8])
        rows.append((int.from_bytes(body[i:i + 6], "little"), uid, V2_STATUS[body[i + 8]]))
    return xml, first_us, rows


def xml_uids(xml: str) -> dict[str, tuple[int, str]]:
    """Node path as the log names it ("0/1/0") -> (_uid, element tag), checking that the _uids are 1..N in
    BT.CPP's order (depth first, a SubTree's instance right after the SubTree node) and every node has one."""
    root = ET.fromstring(xml)
    assert root.tag == "root" and root.get("BTCPP_format") == "4"
    trees = {bt.get("_fullpath"): bt for bt in root.findall("BehaviorTree")}
    assert root.find("TreeNodesModel") is not None
    order: list[tuple[int, str, str]] = []

    def visit(el: ET.Element, path: str) -> None:
        assert el.get("_uid") is not None, f"<{el.tag}> without _uid"
        order.append((int(el.get("_uid")), path, el.tag))
        if el.tag == "SubTree":
            (inner,) = list(trees[el.get("_fullpath")])
            visit(inner, path + "/0")
        else:
            for i, child in enumerate(el):
                visit(child, f"{path}/{i}")

    (main,) = list(trees[""])
    visit(main, "0")
    assert [u for u, _, _ in order] == list(range(1, len(order) + 1))
    assert sum(len(list(bt.iter())) - 1 for bt in trees.values()) == len(order)  # no node left out
    return {path: (uid, tag) for uid, path, tag in order}


@pytest.fixture(scope="module")
def match_log(tmp_path_factory):
    _, path = play_to_log(MatchSpec(seed=3, opponents="none"), {"black_samurai": MATCH_TREE},
                          out=tmp_path_factory.mktemp("btlog") / "m.mcap")
    return path


def _robot_events(path, robot="black_samurai"):
    records = read_records(path, topics=[f"/{robot}/bt/tree", f"/{robot}/bt/transition"])
    trees = [r.event for r in records if isinstance(r.event, TreeGenerated)]
    return trees, [r.event for r in records if isinstance(r.event, NodeTransitioned)]


def _check_against_events(data: bytes, tree: TreeGenerated, events: list[NodeTransitioned]) -> None:
    xml, first_us, rows = parse_v2(data)
    uids = xml_uids(xml)
    assert first_us == tree.t_ns // 1000  # simulation time, not the wall clock
    assert rows == [((e.t_ns - tree.t_ns) // 1000, uids[e.node_id][0], e.status) for e in events]
    assert [uids[e.node_id][1] for e in events] == [e.node_type for e in events]
    last: dict[int, str] = {}
    for (_, uid, status), e in zip(rows, events):  # the previous status is the node's last one in the file
        assert last.get(uid, "IDLE") == e.previous
        last[uid] = status


def test_a_match_btlog_parses_by_bt_cpp_4_10_format_and_holds_the_logged_transitions(match_log):
    files = btlogs_from_log(match_log)
    assert [name for name, _ in files] == ["black_samurai.btlog"]  # orange_shogun ran no tree
    (tree,), events = _robot_events(match_log)
    assert len(events) > 10 and {e.status for e in events} >= {"RUNNING", "SUCCESS", "IDLE"}
    assert max(e.t_ns for e in events) > 1_000_000_000
    _check_against_events(files[0][1], tree, events)
    xml = parse_v2(files[0][1])[0]
    assert '<SubTree ID="Go" _fullpath="Go::2" _uid="2"/>' in xml and '_fullpath="Go::2">' in xml


def test_a_file_without_the_header_is_refused_and_the_intact_one_is_not(match_log):
    data = btlogs_from_log(match_log)[0][1]
    assert parse_v2(data)[2] and read_btlog(data)[2]  # the control
    legacy = data[19:]  # BT.CPP 4.2's layout: the XML length first, no header
    flipped = b"BTCPP3" + data[6:]
    wrong_protocol = data[:18] + b"\x02" + data[19:]
    cut = data[:-4]
    for bad in (legacy, flipped, wrong_protocol, cut):
        with pytest.raises(ValueError):
            parse_v2(bad)
        with pytest.raises(BTError):
            read_btlog(bad)


def test_a_second_tree_of_the_match_gets_its_own_btlog(tmp_path):
    first = '<root BTCPP_format="4"><BehaviorTree ID="black_samurai"><FunnyAction/></BehaviorTree></root>'
    path = tmp_path / "two.mcap"
    with LogWriter(path) as log:
        match = MatchRunner(MatchSpec(seed=3, opponents="none"), log)
        match.start({"black_samurai": first})
        match.run_until_done()
        match.replace_trees({"black_samurai": MATCH_TREE})
        match.run_until_done()
        match.finish(play_out=False)
    files = dict(btlogs_from_log(path))
    assert list(files) == ["black_samurai.btlog", "black_samurai.2.btlog"]
    trees, events = _robot_events(path)
    assert len(trees) == 2 and trees[1].t_ns > 0
    switch = trees[1].t_ns
    _check_against_events(files["black_samurai.btlog"], trees[0], [e for e in events if e.t_ns < switch])
    _check_against_events(files["black_samurai.2.btlog"], trees[1], [e for e in events if e.t_ns >= switch])


def test_log_export_cli_writes_a_btlog_per_robot_and_names_a_bad_file(match_log, tmp_path, capsys):
    out = tmp_path / "groot"
    assert main(["log", "export", str(match_log), "--btlog", str(out)]) == 0
    assert capsys.readouterr().out.splitlines() == [str(out / "black_samurai.btlog")]
    assert parse_v2((out / "black_samurai.btlog").read_bytes())[2]

    missing = tmp_path / "nope.mcap"
    assert main(["log", "export", str(missing), "--btlog", str(out)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and str(missing) in err[0]

    treeless = tmp_path / "treeless.mcap"
    with LogWriter(treeless) as w:
        w.write(RunStarted(t_ns=0, run_id="r", seed=1, team="blue", opponents="none", config={},
                           package_version="0.1.0"))
    empty = tmp_path / "empty"
    assert main(["log", "export", str(treeless), "--btlog", str(empty)]) == 2
    captured = capsys.readouterr()
    err = captured.err.splitlines()
    assert len(err) == 1 and str(treeless) in err[0] and "no behaviour tree" in err[0]
    assert captured.out == "" and not empty.exists()


def test_the_halts_a_new_tree_causes_stay_in_the_old_trees_btlog(tmp_path):
    old = ('<root BTCPP_format="4"><BehaviorTree ID="black_samurai"><Sequence><FunnyAction/>'
           '<GoTo place="wp_3"/></Sequence></BehaviorTree></root>')
    new = '<root BTCPP_format="4"><BehaviorTree ID="black_samurai"><FunnyAction/></BehaviorTree></root>'

    def tree(t_ns, xml):
        return TreeGenerated(t_ns=t_ns, robot="black_samurai", command_id=0, xml=xml, model_id="hand",
                             base_hash="", adapter_id="", adapter_hash="", decoding={})

    def step(t_ns, node_id, node_type, previous, status):
        return NodeTransitioned(t_ns=t_ns, robot="black_samurai", node_id=node_id, node_name=node_type,
                                node_type=node_type, previous=previous, status=status)

    path = tmp_path / "halt.mcap"
    with LogWriter(path) as w:
        for e in (tree(0, old), step(0, "0", "Sequence", "IDLE", "RUNNING"),
                  step(0, "0/0", "FunnyAction", "IDLE", "RUNNING"),
                  step(5_000_000, "0/0", "FunnyAction", "RUNNING", "SUCCESS"),
                  step(5_000_000, "0/1", "GoTo", "IDLE", "RUNNING"),
                  tree(9_000_000, new),  # the new tree arrives; the old one's running nodes are halted then
                  step(9_000_000, "0/1", "GoTo", "RUNNING", "IDLE"),
                  step(9_000_000, "0/0", "FunnyAction", "SUCCESS", "IDLE"),
                  step(9_000_000, "0", "Sequence", "RUNNING", "IDLE"),
                  step(9_000_000, "0", "FunnyAction", "IDLE", "RUNNING")):  # the new tree's first tick
            w.write(e)
    files = dict(btlogs_from_log(path))
    assert [r[1:] for r in parse_v2(files["black_samurai.btlog"])[2]] == [
        (1, "RUNNING"), (2, "RUNNING"), (2, "SUCCESS"), (3, "RUNNING"), (3, "IDLE"), (2, "IDLE"), (1, "IDLE")]
    assert parse_v2(files["black_samurai.2.btlog"])[1:] == (9_000, [(0, 1, "RUNNING")])
