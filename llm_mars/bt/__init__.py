"""BehaviorTree.CPP v4 in Python: parse/validate XML, execute with BT.CPP's semantics, observe, export.

    from llm_mars.bt import BehaviorTreeFactory, ManualClock
    factory = BehaviorTreeFactory()
    factory.register_action("Say", lambda node: "SUCCESS", ports=["message"])
    tree = factory.create_tree_from_text(xml, clock=ManualClock())
    tree.tick_once()

Modules: xml (parse, v3 -> v4), validate, builtins (built-in node specs), nodes/controls/decorators
(execution), runtime (Tree, observers, clock), factory, script (BT.CPP scripting), blackboard,
observe (events), writer (TreeNodesModel, documents), btlog (Groot2 .btlog), actions (robot nodes),
robot_context (binding to the simulation and the navigator; import it explicitly).
"""
from __future__ import annotations

from .blackboard import Blackboard
from .errors import BTError, BTRuntimeError, TreeError
from .factory import BehaviorTreeFactory
from .nodes import ConditionNode, NodeStatus, StatefulActionNode, SyncActionNode, TreeNode
from .observe import EventEmitter, StatusCounter, TransitionRecorder, events_from_tree
from .runtime import ManualClock, Tree, TreeObserver
from .validate import load_document, validate_document
from .writer import tree_nodes_model_xml, write_document
from .xml import Document, parse_document

__all__ = [
    "BTError", "BTRuntimeError", "BehaviorTreeFactory", "Blackboard", "ConditionNode", "Document", "EventEmitter",
    "ManualClock", "NodeStatus", "StatefulActionNode", "StatusCounter", "SyncActionNode", "TransitionRecorder",
    "Tree", "TreeError", "TreeNode", "TreeObserver", "events_from_tree", "load_document", "parse_document",
    "tree_nodes_model_xml", "validate_document", "write_document",
]
