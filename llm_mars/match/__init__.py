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

from ..names import OUR_ROBOTS
from .runner import (
    DEFAULT_STRATEGY,
    Generation,
    MatchResult,
    MatchRunner,
    MatchSpec,
    check_trees,
    document_tree_ids,
    load_tree_arguments,
    play_to_log,
    run_id_for,
    run_match,
    shipped_strategy,
    sim_config,
    tree_id_warnings,
)

__all__ = [
    "DEFAULT_STRATEGY", "Generation", "MatchResult", "MatchRunner", "MatchSpec", "OUR_ROBOTS", "check_trees",
    "document_tree_ids", "load_tree_arguments", "play_to_log", "run_id_for", "run_match", "shipped_strategy",
    "sim_config", "tree_id_warnings",
]
