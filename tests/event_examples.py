"""One hand-made example of every event type, for round-trip and schema tests."""
from __future__ import annotations

import base64

from llm_mars.msgs import (
    EVENT_TYPES, ActionOutcome, AnswerGiven, CakeDetection, CameraDetections, CollisionDetected, CommandReceived,
    CompressedImage, ElementChanged, Event, FrameTransform, LaserScan, MarkerDetection, MatchEnded, ModelRef,
    NodeTransitioned, PathPlanned, Pose, PoseCovariance, PoseEstimated, QuestionAsked, Quaternion, RunStarted, SceneUpdate,
    ScoreChanged, Timestamp, TreeGenerated, TreeTicked, TruthPose, Vector3, WheelOdometry,
)
from llm_mars.msgs.foxglove import (
    Color, CubePrimitive, Duration, LogLine, SceneEntity, TextPrimitive,
)

T = 1_250_000_000
TS = Timestamp.from_ns(T)


def examples() -> list[tuple[Event, str | None]]:
    """(event, robot for the topic) pairs, at least one per type in EVENT_TYPES."""
    pose = Pose.planar(0.5, 1.25, 0.3)
    entity = SceneEntity(
        timestamp=TS, frame_id="field", id="plate_blue_1", lifetime=Duration(sec=0, nsec=0), frame_locked=False,
        metadata=[], arrows=[], spheres=[], cylinders=[], lines=[], triangles=[], models=[],
        cubes=[CubePrimitive(pose=pose, size=Vector3(x=0.45, y=0.45, z=0.001), color=Color(r=0, g=0, b=1, a=1))],
        texts=[TextPrimitive(pose=pose, billboard=True, font_size=12, scale_invariant=True,
                             color=Color(r=1, g=1, b=1, a=1), text="plate 1")],
    )
    out: list[tuple[Event, str | None]] = [
        (RunStarted(t_ns=0, run_id="run-0001", seed=7, team="blue", opponents="patrol", config={"dt_ms": 10},
                    package_version="0.1.0", base_model=ModelRef(id="base", hash="ab12"),
                    adapters=[ModelRef(id="bt", hash="cd34")]), None),
        (CommandReceived(t_ns=0, command_id=1, text="Black Samurai, take the brown stack 1"), None),
        (TreeGenerated(t_ns=0, robot="black_samurai", command_id=1, xml="<root BTCPP_format=\"4\"/>",
                       model_id="base", base_hash="ab12", adapter_id="bt", adapter_hash="cd34",
                       decoding={"strategy": "greedy", "grammar": True}), None),
        (TreeTicked(t_ns=T, robot="black_samurai", tick=12, status="RUNNING"), None),
        (NodeTransitioned(t_ns=T, robot="orange_shogun", node_id="0/1", node_name="TakeStack",
                          node_type="Action", previous="RUNNING", status="FAILURE", reason="stack empty"), None),
        (WheelOdometry(t_ns=T, robot="black_samurai", dx_m=0.01, dy_m=-0.001, dyaw_rad=0.002,
                       vx_mps=0.4, vy_mps=-0.04, wz_radps=0.08), None),
        (LaserScan(timestamp=TS, frame_id="black_samurai/laser", pose=Pose.planar(0, 0, 0), start_angle=0.0,
                   end_angle=3.0, ranges=[1.0, 0.0, 2.5], intensities=[10.0, 0.0, 250.0]), "black_samurai"),
        (CompressedImage(timestamp=TS, frame_id="camera", data=base64.b64encode(b"\xff\xd8jpeg").decode(),
                         format="jpeg"), None),
        (CameraDetections(t_ns=T, frame_t_ns=T - 100_000_000,
                          markers=[MarkerDetection(marker_id=1, robot="black_samurai", x_m=0.2, y_m=2.7, yaw_rad=1.0)],
                          cakes=[CakeDetection(x_m=0.7, y_m=1.1, radius_m=0.06, top_color="pink", layers=3)]), None),
        (PoseEstimated(timestamp=TS, frame_id="field", pose=pose), "black_samurai"),
        (PoseCovariance(t_ns=T, robot="black_samurai", covariance=[1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 1e-3],
                        effective_particles=412.5), None),
        (TruthPose(timestamp=TS, frame_id="field", pose=pose), "opponent_1"),
        (PathPlanned(timestamp=TS, frame_id="field", poses=[Pose.planar(0.2, 2.7, 0), Pose.planar(0.5, 2.25, 0)]),
         "black_samurai"),
        (FrameTransform(timestamp=TS, parent_frame_id="field", child_frame_id="black_samurai",
                        translation=Vector3(x=0.5, y=1.25, z=0), rotation=Quaternion.from_yaw(0.3)), None),
        (SceneUpdate(deletions=[], entities=[entity]), None),
        (LogLine(timestamp=TS, level=2, message="match started", name="llm_mars.sim", file="", line=0), None),
        (ElementChanged(t_ns=T, element_id="layer_brown_1_0", kind="layer", change="taken", place="stack_brown_1",
                        holder="black_samurai", x_m=0.725, y_m=1.125, robot="black_samurai"), None),
        (ActionOutcome(t_ns=T, robot="black_samurai", action="take_stack", phase="succeeded",
                       params={"stack": "stack_brown_1"}), None),
        (CollisionDetected(t_ns=T, robot="orange_shogun", other="border", x_m=0.15, y_m=0.2), None),
        (ScoreChanged(t_ns=T, team="blue", total=13, breakdown={"cakes": 10, "basket": 3}), None),
        (QuestionAsked(t_ns=T, question_id=1, text="How many cherries?", robot=None, at_ns=T), None),
        (AnswerGiven(t_ns=T, question_id=1, text="Ten.", adapter="qa", adapter_hash="ef56", context_hash="99"),
         None),
        (MatchEnded(t_ns=100 * 10**9, reason="time_up", scores={"blue": 13, "green": 0},
                    breakdown={"blue": {"cakes": 10}, "green": {}}), None),
    ]
    return out


def covered_types() -> set[type[Event]]:
    return {type(e) for e, _ in examples()}


assert covered_types() <= set(EVENT_TYPES)
