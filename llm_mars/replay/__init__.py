"""Replay: consumers re-run over recorded logs (and checked against them), and the golden corpus."""
from .consumers import Divergence, ReplayError, ReplayResult, replay_consumers
from .registry import CONSUMERS, ConsumerUnavailableError, available_consumers, make_consumer

__all__ = [
    "CONSUMERS", "ConsumerUnavailableError", "Divergence", "ReplayError", "ReplayResult", "available_consumers",
    "make_consumer", "replay_consumers",
]
