"""The live loop: a match played from trees (and commands) to a log.

Modules, top-down: chat (the operator's chat runner: orders and questions in one session),
commanding (the model writes the trees for a command, with their provenance), runner (the match:
trees ticked at 10 Hz, navigators, the simulator step, what is logged), live (the consumers that
run during the match, as they run again offline on its log), robot_context (what the robot nodes
see of one robot: its navigator, the simulator's mechanisms, the team's claims), make_way (an idle
robot standing where its teammate must go moves aside, and comes back).

Below it, ``bt/`` and ``navigation/`` know nothing of the simulator; this package binds them to it.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

# Imported on first use: a worker process that runs one module of this package (camera_ahead) must not
# pay for the runner and everything it imports.
_WHERE = {name: "runner" for name in (
    "DEFAULT_STRATEGY", "Generation", "MatchResult", "MatchRunner", "MatchSpec", "check_trees",
    "document_tree_ids", "load_tree_arguments", "play_to_log", "run_id_for", "run_match", "shipped_strategy",
    "sim_config", "tree_id_warnings")}
_WHERE["OUR_ROBOTS"] = "runner"

__all__ = sorted(_WHERE)

if TYPE_CHECKING:
    from ..names import OUR_ROBOTS
    from .runner import (DEFAULT_STRATEGY, Generation, MatchResult, MatchRunner, MatchSpec, check_trees,
                         document_tree_ids, load_tree_arguments, play_to_log, run_id_for, run_match,
                         shipped_strategy, sim_config, tree_id_warnings)
__getattr__, __dir__ = lazy_exports(__name__, _WHERE)
