"""The one place events become bytes and bytes become events.

Encoding is JSON (message encoding "json", schema encoding "jsonschema"), which
is what Foxglove reads for its well-known schemas and what DuckDB can query.
"""
from __future__ import annotations

import json
from functools import lru_cache

from pydantic import ValidationError

from ..msgs.base import Event
from ..msgs.registry import EVENT_TYPES, UnknownTopicError, type_for_topic

MESSAGE_ENCODING = "json"
SCHEMA_ENCODING = "jsonschema"
PROFILE = ""  # no ROS profile: plain JSON channels


class DecodeError(ValueError):
    """A message that does not decode into the event type its topic names."""


def encode(event: Event) -> bytes:
    return event.__pydantic_serializer__.to_json(event)


@lru_cache(maxsize=4096)
def _event_type(topic: str) -> type[Event]:
    # A log has a few dozen topics and tens of thousands of messages: match each topic's
    # template once, not once per message (the regex scan was a third of decoding).
    return type_for_topic(topic)[0]


def decode(topic: str, data: bytes) -> Event:
    try:
        event_type = _event_type(topic)
    except UnknownTopicError as e:
        raise DecodeError(str(e)) from None
    try:
        return event_type.model_validate_json(data)
    except ValidationError as e:
        first = e.errors()[0]
        where = ".".join(str(p) for p in first["loc"]) or "<message>"
        raise DecodeError(f"{event_type.__name__} on {topic}: {where}: {first['msg']}") from None


@lru_cache(maxsize=None)
def json_schema(event_type: type[Event]) -> dict:
    """The JSON Schema of an event type, titled by its schema name.

    Classes that share a schema name (PoseEstimated and TruthPose are both
    foxglove.PoseInFrame) produce the same document.
    """
    schema = event_type.model_json_schema()
    schema["title"] = event_type.SCHEMA
    schema.pop("description", None)
    return schema


@lru_cache(maxsize=None)
def json_schema_bytes(event_type: type[Event]) -> bytes:
    return json.dumps(json_schema(event_type), sort_keys=True, separators=(",", ":")).encode()


def schema_documents() -> dict[str, dict]:
    """Schema name -> JSON Schema, for every event type."""
    docs: dict[str, dict] = {}
    for event_type in EVENT_TYPES:
        docs.setdefault(event_type.SCHEMA, json_schema(event_type))
    return docs
