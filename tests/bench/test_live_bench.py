"""`llm-mars bench live`: a fresh-process match beside the same match in process, and a fresh generate."""
from __future__ import annotations

from pathlib import Path

import pytest

from llm_mars.bench import live
from llm_mars.llm import default_model_available

pytestmark = pytest.mark.skipif(not default_model_available(), reason="no shipped weights in llm_mars/data/model")


def test_the_in_process_match_is_timed_with_the_camera_child_and_in_line_and_logs_the_same(tmp_path) -> None:
    out = live.in_process_match(tmp_path, runs=1, match_s=4.0)
    child, in_line = out["camera_child"], out["in_line"]
    for figures in (child, in_line):
        assert figures["wall_s_runs"] == [figures["wall_s_median"]] and figures["cpu_s_median"] > 0.0
        assert figures["real_time_factor"] == pytest.approx(4.0 / figures["wall_s_median"], abs=0.051)  # rounded
    assert child["log"].read_bytes() == in_line["log"].read_bytes()
    assert out["generate_resident_s"] > 0.0


def test_the_camera_floor_is_the_cpu_of_a_frame_drawn_and_read_times_a_match_of_frames() -> None:
    floor = live.camera_floor(frames=4)
    assert floor["frames_per_match"] == 500 and 0.0 < floor["frame_ms"] < 1000.0
    assert floor["per_match_s"] == pytest.approx(floor["frame_ms"] * 0.5, abs=0.01)


def test_the_bench_reports_each_figure_beside_its_goal(tmp_path, monkeypatch) -> None:
    """run()'s figures and goals, with the measurements themselves stubbed (each is a 100 s match)."""
    def fake_fresh(tmp: Path, runs: int) -> dict:
        (tmp / "fresh.mcap").write_bytes(b"log")
        return {"wall_s_median": 4.0, "real_time_factor": 25.0, "runs": runs, "log": tmp / "fresh.mcap"}

    def fake_inside(tmp: Path, runs: int) -> dict:
        for name in ("child", "in_line"):
            (tmp / f"{name}.mcap").write_bytes(b"log" if name == "child" else b"other")
        return {"camera_child": {"real_time_factor": 20.0, "log": tmp / "child.mcap"},
                "in_line": {"real_time_factor": 12.0, "cpu_s_median": 16.0, "log": tmp / "in_line.mcap"}}

    monkeypatch.setattr(live, "fresh_match", fake_fresh)
    monkeypatch.setattr(live, "in_process_match", fake_inside)
    monkeypatch.setattr(live, "camera_floor", lambda frames: {"frame_ms": 14.0, "per_match_s": 7.0})
    monkeypatch.setattr("llm_mars.bench.llm.fresh_generate",
                        lambda gen, runs: {"fresh_command_median_s": 1.7, "fresh_command_runs": runs})
    result = live.run(quick=True)
    assert result["fresh"]["real_time_factor"] == 25.0 and "log" not in result["fresh"]
    assert result["in_process"]["camera_child"] == {"real_time_factor": 20.0}
    assert result["same_log_fresh_child_in_line"] is False  # one log differs: said so
    assert result["generate_fresh"]["fresh_command_runs"] == 3
    # Half of the in-line CPU (8 s) is more than the camera's 7 s: the floor is 8 s, 12.5x.
    assert (result["floor"]["wall_s"], result["floor"]["real_time_factor"]) == (8.0, 12.5)
    assert result["goal"] == {"real_time_factor": 20.0, "generate_s": 1.5}
    assert result["meets_goal"] == {"match": True, "generate": False}
