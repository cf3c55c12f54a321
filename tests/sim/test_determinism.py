from __future__ import annotations

from llm_mars.msgs.run import MatchEnded
from llm_mars.record import ListSink
from llm_mars.sim.config import CameraConfig, SimConfig
from llm_mars.sim.demo import run_demo_match


def _records(seed: int, opponents: str, duration_s: float, camera: bool = False) -> list:
    sink = ListSink()
    cfg = SimConfig(seed=seed, opponents=opponents, match_duration_s=duration_s, camera=CameraConfig(enabled=camera))
    run_demo_match(seed, opponents, sink, config=cfg)
    return sink.records


def _events(seed: int, opponents: str, duration_s: float, camera: bool = False) -> list:
    return [(r.topic, r.log_time_ns, r.event.model_dump()) for r in _records(seed, opponents, duration_s, camera)]


def test_same_seed_identical_event_list_short_contest_with_camera():
    a = _events(5, "contest", 3.0, camera=True)
    assert a == _events(5, "contest", 3.0, camera=True)
    assert a != _events(6, "contest", 3.0, camera=True)


def test_full_demo_match_is_deterministic_and_scores():
    def dumped(records: list) -> list:  # JSON of every event: the same check as model_dump, faster
        return [(r.topic, r.log_time_ns, r.event.model_dump_json()) for r in records]

    first = _records(0, "patrol", 100.0)
    assert dumped(first) == dumped(_records(0, "patrol", 100.0))
    ended = first[-1].event.model_dump()
    assert first[-1].topic == MatchEnded.TOPIC and ended["reason"] == "time_up"
    assert ended["scores"]["blue"] >= 60  # cakes with cherries, basket, home (the demo is scripted)
