"""Behaviour tree events: generated trees, ticks and node transitions."""
from __future__ import annotations

from typing import Any, Literal

from .base import SimEvent

NodeStatus = Literal["IDLE", "RUNNING", "SUCCESS", "FAILURE", "SKIPPED"]


class TreeGenerated(SimEvent):
    """A robot's tree, as written by the model (or given by hand: model_id "hand")."""

    TOPIC = "/{robot}/bt/tree"
    SCHEMA = "llm_mars.TreeGenerated"
    robot: str
    command_id: int
    xml: str
    model_id: str
    base_hash: str
    adapter_id: str
    adapter_hash: str
    decoding: dict[str, Any]


class TreeTicked(SimEvent):
    TOPIC = "/{robot}/bt/tick"
    SCHEMA = "llm_mars.TreeTicked"
    robot: str
    tick: int
    status: NodeStatus


class NodeTransitioned(SimEvent):
    """One node changed status. node_id is the node's stable path in the XML ("0/1/3")."""

    TOPIC = "/{robot}/bt/transition"
    SCHEMA = "llm_mars.NodeTransitioned"
    robot: str
    node_id: str
    node_name: str
    node_type: str
    previous: NodeStatus
    status: NodeStatus
    reason: str | None = None
