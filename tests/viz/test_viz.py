"""Rerun export: the .rrd read back with rerun's own reader holds the match; the Foxglove layout names our topics."""
from __future__ import annotations

import json
from datetime import timedelta
from pathlib import Path

import pytest
from rerun.chunk import RrdReader

from llm_mars.log import LogReader
from llm_mars.msgs import CompressedImage, NodeTransitioned, ScoreChanged
from llm_mars.localization.dead_reckoning import start_pose
from llm_mars.synthetic.match_log import SyntheticMatchConfig, write_synthetic_match
from llm_mars.viz import foxglove_layout_path
from llm_mars.viz.rerun_export import export_rerun


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    root = tmp_path_factory.mktemp("viz")
    log = write_synthetic_match(root / "m.mcap", SyntheticMatchConfig(duration_s=3.0, scan_hz=5.0, scan_beams=60,
                                                                      camera_hz=2.0, run_id="run-0042"))
    info = export_rerun(log, root / "m.rrd")
    return log, root / "m.rrd", info


def _rows(store, entity: str) -> list[dict]:
    rows: list[dict] = []
    for chunk in store.stream():
        if chunk.entity_path == entity:
            rows.extend(chunk.to_record_batch().to_pylist())
    return sorted(rows, key=lambda r: r.get("sim_time") or timedelta(0))  # static rows have no time


def test_recording_id_is_the_run_id_and_entities_are_there(exported):
    _, rrd, info = exported
    reader = RrdReader(rrd)
    (recording,) = reader.recordings()
    assert (recording.application_id, recording.recording_id) == ("llm_mars", "run-0042")
    entities = set(reader.store().schema().entity_paths())
    expected = {"/field/plates", "/field/stacks", "/field/supports", "/field/baskets", "/field/border",
                "/camera/image", "/score/blue", "/score/green", "/bt/black_samurai", "/operator", "/rosout"}
    for robot in ("black_samurai", "orange_shogun"):
        expected |= {f"/field/robots/{robot}/truth", f"/field/robots/{robot}/estimate", f"/field/robots/{robot}/scan"}
    assert expected <= entities
    assert set(info["entities"]) == entities
    assert "paths" not in info["counts"]  # no path topic in this log: skipped, not an error


def test_values_come_back_on_the_sim_time_timeline(exported):
    log, rrd, info = exported
    store = RrdReader(rrd).store()
    truth = _rows(store, "/field/robots/black_samurai/truth")
    assert len(truth) == info["counts"]["truth_poses"] // 4
    x, y, _ = start_pose("black_samurai", "blue")
    assert truth[0]["sim_time"].total_seconds() == 0.0
    assert truth[0]["Points2D:positions"][0] == pytest.approx([x, y])
    records = LogReader(log).records()
    blue = [r.event.total for r in records if isinstance(r.event, ScoreChanged) and r.event.team == "blue"]
    assert [row["Scalars:scalars"][0] for row in _rows(store, "/score/blue")] == blue
    frames = sum(isinstance(r.event, CompressedImage) for r in records)
    assert len(_rows(store, "/camera/image")) == frames == info["counts"]["camera_frames"] == 7
    transitions = [r.event for r in records if isinstance(r.event, NodeTransitioned) and r.event.robot == "orange_shogun"]
    texts = [row["TextLog:text"][0] for row in _rows(store, "/bt/orange_shogun")]
    assert len(texts) == len(transitions)
    assert texts[-1] == (f"{transitions[-1].node_id} {transitions[-1].node_name}: RUNNING -> FAILURE "
                         f"({transitions[-1].reason})")


def test_static_field_has_every_plate(exported):
    store = RrdReader(exported[1]).store()
    (plates,) = _rows(store, "/field/plates")
    assert len(plates["Boxes2D:centers"]) == 10


def test_scan_points_lie_on_the_table_border_when_the_estimate_is_good(exported):
    store = RrdReader(exported[1]).store()
    scan = _rows(store, "/field/robots/black_samurai/scan")[-1]["Points2D:positions"]
    # Synthetic scans range to the border from the true pose; dead reckoning is within centimetres of it.
    near_border = [min(abs(px), abs(px - 2.0), abs(py), abs(py - 3.0)) < 0.1 for px, py in scan]
    assert len(scan) == 60 and all(near_border)


def _layout_topics(node):
    if isinstance(node, dict):
        for k, v in node.items():
            if isinstance(k, str) and k.startswith("/"):
                yield k
            yield from _layout_topics(v)
    elif isinstance(node, list):
        for v in node:
            yield from _layout_topics(v)
    elif isinstance(node, str) and node.startswith("/"):
        yield node.split("{")[0].split(".")[0]


def test_foxglove_layout_shows_only_topics_a_match_log_has(tmp_path):
    from llm_mars.bench.match_log import record_match
    from llm_mars.log.reader import LogReader

    layout = json.loads(Path(foxglove_layout_path()).read_text())
    panels = layout["configById"]
    kinds = {key.split("!")[0] for key in panels}
    assert kinds == {"3D", "Image", "Plot", "RawMessages"}
    log_topics = set(LogReader(record_match(tmp_path / "m.mcap", match_s=1.0)).topics())
    named = set(_layout_topics(panels))
    assert {"/black_samurai/pose_estimate", "/truth/black_samurai/pose", "/camera/image/compressed", "/score",
            "/operator/answer"} <= named
    assert named <= log_topics | {"/operator/answer"}, named - log_topics  # answers come once a question is asked

    def leaves(node):
        return [node] if isinstance(node, str) else leaves(node["first"]) + leaves(node["second"])

    assert sorted(leaves(layout["layout"])) == sorted(panels)
