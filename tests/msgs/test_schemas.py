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


def _walk(node):
    if isinstance(node, dict):
        yield node
        for v in node.values():
            yield from _walk(v)
    elif isinstance(node, list):
        for v in node:
            yield from _walk(v)


def test_channel_schemas_are_plain_enough_for_foxglove_and_still_validate_the_messages():
    # Foxglove's JSON-schema reader takes every field's "type": no $ref, $defs or anyOf unions.
    import json

    import jsonschema

    from llm_mars.log.codec import encode, json_schema

    for event, robot in examples():
        schema = json_schema(type(event))
        for node in _walk(schema):
            assert not {"$ref", "$defs", "anyOf", "oneOf", "allOf"} & set(node), (type(event).__name__, node)
        for name, prop in schema.get("properties", {}).items():
            assert "type" in prop or "enum" in prop, (type(event).__name__, name, prop)
        jsonschema.validate(json.loads(encode(event)), schema)  # the plain schema still holds the message


def test_a_compressed_image_says_its_data_is_base64():
    from llm_mars.log.codec import json_schema
    from llm_mars.msgs.foxglove import CompressedImage

    assert json_schema(CompressedImage)["properties"]["data"]["contentEncoding"] == "base64"


def _foxglove_reads(schema, where="root"):
    """What Foxglove's JSON-schema reader (mcap-support's parseJsonSchema) would refuse, as a list:
    every object needs "properties"; every field one type of boolean, string (base64 at most), number,
    integer, object or array; array items one of those but array."""
    problems = []
    if schema.get("type") != "object" or not isinstance(schema.get("properties"), dict):
        return [f"{where}: not an object with properties"]
    for name, field in schema["properties"].items():
        at = f"{where}.{name}"
        kind = field.get("type")
        if kind == "object":
            problems += _foxglove_reads(field, at)
        elif kind == "array":
            item = field.get("items", {})
            if item.get("type") == "object":
                problems += _foxglove_reads(item, at + "[]")
            elif item.get("type") not in ("boolean", "string", "number", "integer") or "contentEncoding" in item:
                problems.append(f"{at}: array of {item.get('type')!r}")
        elif kind == "string":
            if field.get("contentEncoding") not in (None, "base64"):
                problems.append(f"{at}: contentEncoding {field['contentEncoding']}")
        elif kind not in ("boolean", "number", "integer"):
            problems.append(f"{at}: type {kind!r}")
    return problems


def test_every_channel_schema_reads_in_foxglove():
    from llm_mars.log.codec import json_schema

    problems = {t.__name__: _foxglove_reads(json_schema(t)) for t in EVENT_TYPES}
    assert {k: v for k, v in problems.items() if v} == {}
