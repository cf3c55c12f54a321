"""LiveConsumers: a topic goes only to the consumers that read it; derived events go on to their readers."""
from __future__ import annotations

from llm_mars.consumers import reads_topic
from llm_mars.match.live import LiveConsumers
from llm_mars.msgs.run import RunStarted
from llm_mars.msgs.sensors import PoseCovariance, WheelOdometry
from llm_mars.record import ListSink, make_record

RUN = RunStarted(t_ns=0, run_id="r", seed=1, team="blue", opponents="none", config={}, package_version="0.1.0")


class Recorder:
    """Records the topics it is stepped with; emits a covariance for each odometry reading if ``derive``."""

    def __init__(self, name: str, input_topics: tuple[str, ...] | None, derive: bool = False) -> None:
        self.name, self.derive = name, derive
        self.derived_topics = (PoseCovariance.TOPIC,) if derive else ()
        if input_topics is not None:
            self.input_topics = input_topics
        self.seen: list[str] = []

    def initial(self, run):
        return None

    def step(self, state, record):
        self.seen.append(record.topic)
        if self.derive and isinstance(record.event, WheelOdometry):
            cov = PoseCovariance(t_ns=record.log_time_ns, robot=record.event.robot, covariance=[0.0] * 9,
                                 effective_particles=1.0)
            return state, [(cov, record.event.robot)]
        return state, []


def _odom(t_ns: int, robot: str = "black_samurai") -> WheelOdometry:
    return WheelOdometry(t_ns=t_ns, robot=robot, dx_m=0.0, dy_m=0.0, dyaw_rad=0.0, vx_mps=0.0, vy_mps=0.0, wz_radps=0.0)


def test_reads_topic_follows_the_declared_templates():
    odom_only = Recorder("a", (WheelOdometry.TOPIC,))
    assert reads_topic(odom_only)("/orange_shogun/odom") and not reads_topic(odom_only)("/orange_shogun/scan")
    assert reads_topic(Recorder("b", None))("/anything/at/all")  # no declaration: every topic
    assert not reads_topic(Recorder("c", ()))("/black_samurai/odom")


def test_each_topic_reaches_only_its_readers_and_derived_events_go_on():
    deriver = Recorder("deriver", (WheelOdometry.TOPIC,), derive=True)
    cov_reader = Recorder("cov_reader", (PoseCovariance.TOPIC,))
    everything = Recorder("everything", None)
    sink = ListSink()
    live = LiveConsumers(sink, RUN, [deriver, cov_reader, everything])
    live.write(_odom(25_000_000))
    live.write(RUN)
    live.feed(make_record(_odom(50_000_000, "orange_shogun")))
    assert deriver.seen == ["/black_samurai/odom", "/orange_shogun/odom"]  # not /run/started, not its own output
    assert cov_reader.seen == ["/black_samurai/pose_estimate/covariance", "/orange_shogun/pose_estimate/covariance"]
    # Depth first: what a consumer derives reaches every reader before the next consumer sees the input.
    assert everything.seen == ["/black_samurai/pose_estimate/covariance", "/black_samurai/odom", "/run/started",
                               "/orange_shogun/pose_estimate/covariance", "/orange_shogun/odom"]
    # The sink gets what was written and what was derived, in order; fed records are already in a log.
    assert [r.topic for r in sink.records] == ["/black_samurai/odom", "/black_samurai/pose_estimate/covariance",
                                               "/run/started", "/orange_shogun/pose_estimate/covariance"]
