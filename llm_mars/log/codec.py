"""The one place events become bytes and bytes become events.

Encoding is JSON (message encoding "json", schema encoding "jsonschema"), which
is what Foxglove reads for its well-known schemas and what DuckDB can query.
Metadata records (a map of strings, per MCAP) are typed too: ``encode_metadata``
writes a model's fields as strings, ``decode_metadata`` reads them back.
"""
from __future__ import annotations

import json
from functools import lru_cache
from typing import Any

from pydantic import BaseModel, ValidationError

from ..msgs.base import Event
from ..msgs.registry import EVENT_TYPES, UnknownTopicError, type_for_topic

MESSAGE_ENCODING = "json"
SCHEMA_ENCODING = "jsonschema"
PROFILE = ""  # no ROS profile: plain JSON channels


class DecodeError(ValueError):
    """A message that does not decode into the event type its topic names."""


def encode(event: Event) -> bytes:
    # An unset optional field is left out rather than written as null: the channel's schema (one type
    # per field, as Foxglove reads it) then holds every message as it is.
    return event.__pydantic_serializer__.to_json(event, exclude_none=True)


@lru_cache(maxsize=4096)
def _event_type(topic: str) -> type[Event]:
    # A log has a few dozen topics and tens of thousands of messages: match each topic's
    # template once, not once per message (a regex scan per message would weigh on every decode).
    return type_for_topic(topic)[0]


def _first_error(e: ValidationError, whole: str) -> str:
    """The first problem pydantic found: "field.path: message" (``whole`` where it is about the whole value)."""
    first = e.errors()[0]
    return f"{'.'.join(str(p) for p in first['loc']) or whole}: {first['msg']}"


def decode(topic: str, data: bytes) -> Event:
    try:
        event_type = _event_type(topic)
    except UnknownTopicError as e:
        raise DecodeError(str(e)) from None
    try:
        return event_type.model_validate_json(data)
    except ValidationError as e:
        raise DecodeError(f"{event_type.__name__} on {topic}: {_first_error(e, '<message>')}") from None


def encode_metadata(model: BaseModel) -> dict[str, str]:
    """A metadata model as an MCAP metadata map: a text field as it is, any other as its JSON (an integer
    as its digits, a list as a JSON array); an unset optional field is left out."""
    out: dict[str, str] = {}
    for name, value in model.model_dump(mode="json", exclude_none=True).items():
        out[name] = value if isinstance(value, str) else json.dumps(value, separators=(",", ":"))
    return out


def decode_metadata(model_type: type[BaseModel], values: dict[str, str], where: str = "metadata") -> Any:
    """``encode_metadata`` undone; DecodeError names ``where`` and the field that does not read."""
    fields: dict[str, Any] = {}
    for name, text in values.items():
        field = model_type.model_fields.get(name)
        if field is not None and field.annotation is not str:
            try:
                fields[name] = json.loads(text)
            except ValueError:
                raise DecodeError(f"{where}: field {name} is not JSON: {text[:40]!r}") from None
        else:
            fields[name] = text  # unknown fields are refused by the model below
    try:
        return model_type.model_validate(fields)
    except ValidationError as e:
        raise DecodeError(f"{where}: {model_type.__name__}: {_first_error(e, '<metadata>')}") from None


@lru_cache(maxsize=None)
def json_schema(event_type: type[Event]) -> dict:
    """The JSON Schema of an event type, titled by its schema name.

    Classes that share a schema name (PoseEstimated and TruthPose are both
    foxglove.PoseInFrame) produce the same document.
    """
    raw = event_type.model_json_schema()
    schema = _plain(raw, raw.get("$defs", {}))
    schema["title"] = event_type.SCHEMA
    schema.pop("description", None)
    return schema


def _plain(node: Any, defs: dict[str, Any], depth: int = 0) -> Any:
    """A schema in the subset viewers read: every ``$ref`` inlined (no ``$defs``), and an optional field
    (pydantic's ``anyOf [T, null]``) written as T. Foxglove's JSON-schema reader takes each field's
    ``type`` and knows neither references nor unions, so it refused every channel that had them."""
    if depth > 32:
        raise ValueError("a recursive event model has no plain JSON Schema")
    if isinstance(node, list):
        return [_plain(x, defs, depth + 1) for x in node]
    if not isinstance(node, dict):
        return node
    if "$ref" in node:
        target = defs[node["$ref"].rsplit("/", 1)[-1]]
        rest = {k: v for k, v in node.items() if k != "$ref"}
        return {**_plain(target, defs, depth + 1), **_plain(rest, defs, depth + 1)}
    options = node.get("anyOf")
    if options is not None:
        kept = [o for o in options if o != {"type": "null"}]
        if len(kept) == 1:
            rest = {k: v for k, v in node.items() if k != "anyOf"}
            return {**_plain(kept[0], defs, depth + 1), **_plain(rest, defs, depth + 1)}
    out = {k: _plain(v, defs, depth + 1) for k, v in node.items() if k != "$defs"}
    if out.get("type") == "object" and "properties" not in out:
        out["properties"] = {}  # a free-form mapping (params, config): Foxglove reads every object's properties
    return out


@lru_cache(maxsize=None)
def json_schema_bytes(event_type: type[Event]) -> bytes:
    return json.dumps(json_schema(event_type), sort_keys=True, separators=(",", ":")).encode()


def metadata_types() -> tuple[type[BaseModel], ...]:
    """The typed metadata records a log may hold (``NAME``: the record's name, ``SCHEMA``: its schema)."""
    from .gaps import LogGap

    return (LogGap,)


def schema_documents() -> dict[str, dict]:
    """Schema name -> JSON Schema, for every event type and every typed metadata record."""
    docs: dict[str, dict] = {}
    for event_type in EVENT_TYPES:
        docs.setdefault(event_type.SCHEMA, json_schema(event_type))
    for metadata_type in metadata_types():
        docs.setdefault(metadata_type.SCHEMA, json_schema(metadata_type))  # type: ignore[arg-type]
    return docs
