"""Observers -> NodeTransitioned/TreeTicked events; .btlog bytes in BT.CPP FileLogger2's layout."""
from __future__ import annotations

import struct

from llm_mars.bt.btlog import btlog_from_events, btlog_tree_xml, node_uids, read_btlog, write_btlog
from llm_mars.bt.observe import StatusCounter, events_from_tree
from llm_mars.bt.runtime import ManualClock
from llm_mars.bt.xml import parse_document
from llm_mars.log.record import ListSink
from llm_mars.msgs.bt import NodeTransitioned, TreeTicked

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
    assert data[:4] == struct.pack("<i", 7) and data[4:11] == b"<root/>"
    assert data[11:19] == (1000).to_bytes(8, "little")  # start [us]
    rows = data[19:]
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
