"""BehaviorTree.CPP v4 in Python: parse/validate XML, execute with BT.CPP's semantics, observe, export.

    from llm_mars.bt import BehaviorTreeFactory, ManualClock
    factory = BehaviorTreeFactory()
    factory.register_action("Say", lambda node: "SUCCESS", ports=["message"])
    tree = factory.create_tree_from_text(xml, clock=ManualClock())
    tree.tick_once()

Modules: xml (parse, v3 -> v4), validate, builtins (built-in node specs), nodes/controls/decorators
(execution), runtime (Tree, observers, clock), factory, script (BT.CPP scripting), blackboard,
observe (events), writer (TreeNodesModel, documents), btlog (Groot2 .btlog), actions (robot nodes).
The binding of the robot nodes to the simulation and the navigator is the live loop's
(llm_mars.match.robot_context).

The names below load their module on first use (llm_mars._lazy): reading a tree's XML
(``llm_mars.bt.xml``, what the QA context needs) does not import the runtime.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

_WHERE = {
    "Blackboard": "blackboard", "BTError": "errors", "BTRuntimeError": "errors", "TreeError": "errors",
    "BehaviorTreeFactory": "factory",
    "ConditionNode": "nodes", "NodeStatus": "nodes", "StatefulActionNode": "nodes", "SyncActionNode": "nodes",
    "TreeNode": "nodes",
    "EventEmitter": "observe", "StatusCounter": "observe", "TransitionRecorder": "observe",
    "events_from_tree": "observe",
    "ManualClock": "runtime", "Tree": "runtime", "TreeObserver": "runtime",
    "load_document": "validate", "validate_document": "validate",
    "tree_nodes_model_xml": "writer", "write_document": "writer",
    "Document": "xml", "parse_document": "xml",
}
__all__ = sorted(_WHERE)

if TYPE_CHECKING:
    from .blackboard import Blackboard
    from .errors import BTError, BTRuntimeError, TreeError
    from .factory import BehaviorTreeFactory
    from .nodes import ConditionNode, NodeStatus, StatefulActionNode, SyncActionNode, TreeNode
    from .observe import EventEmitter, StatusCounter, TransitionRecorder, events_from_tree
    from .runtime import ManualClock, Tree, TreeObserver
    from .validate import load_document, validate_document
    from .writer import tree_nodes_model_xml, write_document
    from .xml import Document, parse_document

__getattr__, __dir__ = lazy_exports(__name__, _WHERE)
