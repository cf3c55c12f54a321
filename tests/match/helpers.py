"""What the match tests build their trees with and read their records by."""
from __future__ import annotations

from llm_mars.msgs import ActionOutcome
from llm_mars.record import ListSink


def tree(robot: str, body: str) -> str:
    """A one-robot BT.CPP v4 document: ``body`` in a Sequence."""
    return f'<root BTCPP_format="4"><BehaviorTree ID="{robot}"><Sequence>{body}</Sequence></BehaviorTree></root>'


def outcomes(sink: ListSink, robot: str, action: str | None = None, phase: str | None = None) -> list[ActionOutcome]:
    """The robot's action outcomes, of one action and one phase where given."""
    return [e for e in sink.events(ActionOutcome) if e.robot == robot and (action is None or e.action == action)
            and (phase is None or e.phase == phase)]


def final_xy(sink: ListSink, robot: str) -> tuple[float, float]:
    """Where the robot truly stood at the end of the match."""
    last = [r.event for r in sink.records if r.topic == f"/truth/{robot}/pose"][-1]
    x, y, _ = last.xy_yaw()
    return x, y
