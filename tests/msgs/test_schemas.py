from __future__ import annotations

from pathlib import Path

import pytest
from pydantic import ValidationError

from llm_mars.log.schemas import schema_files
from llm_mars.msgs import EVENT_TYPES, WheelOdometry, type_for_topic
from tests.event_examples import examples

SCHEMAS = Path(__file__).resolve().parents[2] / "schemas"


def test_schema_files_match_the_models():
    """Fails when a model changed and `llm-mars schemas export` was not run (or a file was edited)."""
    expected = schema_files()
    on_disk = {p.name: p.read_text() for p in SCHEMAS.glob("*.json")}
    assert sorted(on_disk) == sorted(expected), "schemas/ has missing or extra files: run llm-mars schemas export"
    drifted = [name for name in expected if on_disk[name] != expected[name]]
    assert not drifted, f"schemas drifted from the models: {drifted}; run llm-mars schemas export"


def test_each_event_type_has_one_topic_and_one_schema_name():
    topics = [t.TOPIC for t in EVENT_TYPES]
    assert len(topics) == len(set(topics))
    for event, robot in examples():
        assert type_for_topic(event.topic(robot))[0] is type(event)


def test_foxglove_schemas_keep_foxglove_names_and_layout():
    by_name = {t.__name__: t for t in EVENT_TYPES}
    assert by_name["PoseEstimated"].SCHEMA == "foxglove.PoseInFrame"
    assert by_name["LaserScan"].SCHEMA == "foxglove.LaserScan"
    assert by_name["CompressedImage"].SCHEMA == "foxglove.CompressedImage"
    dumped = next(e for e, _ in examples() if type(e).__name__ == "PoseEstimated").model_dump()
    assert set(dumped) == {"timestamp", "frame_id", "pose"}
    assert set(dumped["timestamp"]) == {"sec", "nsec"}
    assert set(dumped["pose"]) == {"position", "orientation"}


def test_events_are_frozen_and_reject_unknown_fields():
    e = WheelOdometry(t_ns=1, robot="black_samurai", dx_m=0, dy_m=0, dyaw_rad=0, vx_mps=0, vy_mps=0, wz_radps=0)
    with pytest.raises(ValidationError):
        e.t_ns = 5  # type: ignore[misc]
    with pytest.raises(ValidationError, match="extra"):
        WheelOdometry(t_ns=1, robot="x", dx_m=0, dy_m=0, dyaw_rad=0, vx_mps=0, vy_mps=0, wz_radps=0, wall=3.0)
