"""Batch jobs give the same logs and reports on the local pool and on Ray (a Ray instance on loopback)."""
from __future__ import annotations

import json

import pytest

from llm_mars.app.eval_runner import evaluate
from llm_mars.batch import BatchError, BatchTaskError, LocalBackend, RayBackend, make_backend, ray_available
from llm_mars.batch.eval_jobs import MatchSimulate
from llm_mars.dataset.qa_samples import generate_qa_dataset
from llm_mars.replay.many import replay_many

from . import helpers

pytestmark = pytest.mark.skipif(not ray_available(),
                                reason="ray is not installed (pip install 'llm-mars[ray]')")

# Wall-clock figures: measured, never compared between backends (everything else must be identical).
WALL_CLOCK_ITEM_KEYS = ("latency_s",)
WALL_CLOCK_SUMMARY_KEYS = ("latency_s",)


@pytest.fixture(scope="module")
def ray_backend():
    backend = RayBackend(num_cpus=2)  # starts a private Ray instance on 127.0.0.1, no dashboard
    yield backend
    backend.close()


@pytest.fixture(scope="module")
def local_backend():
    with LocalBackend(workers=2) as backend:
        yield backend


@pytest.fixture(scope="module")
def evaluations(tmp_path_factory, ray_backend, local_backend):
    """The small benchmark, trees from a (picklable) generator, evaluated on both backends."""
    root = tmp_path_factory.mktemp("batch_eval")
    bench, _ = helpers.write_bench(root)
    gen = helpers.HandGenerator()
    runs = {}
    for name, backend in (("local", local_backend), ("ray", ray_backend)):
        runs[name] = (root / name, evaluate(bench, root / name, generator=gen,
                                            simulate=MatchSimulate(until_done=True), backend=backend))
    return runs


def _without_wall_clock(summary: dict) -> dict:
    out = {k: v for k, v in summary.items() if k not in WALL_CLOCK_SUMMARY_KEYS}
    out["per_item"] = [{k: v for k, v in i.items() if k not in WALL_CLOCK_ITEM_KEYS}
                       for i in summary["per_item"]]
    return out


def test_eval_on_ray_and_on_the_local_pool_gives_identical_reports_and_byte_identical_logs(evaluations):
    (local_dir, local), (ray_dir, ray) = evaluations["local"], evaluations["ray"]
    assert local["overall_pct"] == {"structural": 100.0, "execution": 100.0}
    assert [i["id"] for i in local["per_item"]] == ["b1", "b2", "b3"]
    # Generation latency is wall-clock time of the generator in whichever worker ran it: it is
    # excluded here on purpose (and kept out of the logs); everything else must match exactly.
    assert _without_wall_clock(ray) == _without_wall_clock(local)
    assert all(i["latency_s"] is not None for i in ray["per_item"])
    for item in ("b1", "b2", "b3"):
        a = (local_dir / "logs" / f"{item}.mcap").read_bytes()
        b = (ray_dir / "logs" / f"{item}.mcap").read_bytes()
        assert len(a) > 100_000 and a == b
    gen_l = json.loads((local_dir / "logs" / "generation.json").read_text())
    gen_r = json.loads((ray_dir / "logs" / "generation.json").read_text())
    assert {k: v["problems"] for k, v in gen_l.items()} == {k: v["problems"] for k, v in gen_r.items()} == \
        {"b1": [], "b2": [], "b3": []}


def test_parallel_eval_matches_the_serial_path_report_for_report(evaluations, tmp_path):
    bench, trees = helpers.write_bench(tmp_path / "in")
    serial = evaluate(bench, tmp_path / "serial", trees_dir=trees, simulate=MatchSimulate(until_done=True))
    _, ray = evaluations["ray"]
    keys = ("by_task_count", "average_1_6_pct", "overall_pct", "valid_tree_rate_pct", "tasks", "items")
    assert {k: serial[k] for k in keys} == {k: ray[k] for k in keys}
    assert [i["execution"] for i in serial["per_item"]] == [i["execution"] for i in ray["per_item"]]
    ray_dir = evaluations["ray"][0]
    assert (tmp_path / "serial/logs/b2.mcap").read_bytes() == (ray_dir / "logs/b2.mcap").read_bytes()


def test_replay_of_many_logs_is_the_same_on_both_backends(evaluations, ray_backend, local_backend, tmp_path):
    logs = [evaluations["local"][0] / "logs" / f"{i}.mcap" for i in ("b1", "b2", "b3")]
    results = {}
    for name, backend in (("local", local_backend), ("ray", ray_backend)):
        results[name] = replay_many(logs, ["localization"], backend, verify=True, out_dir=tmp_path / name)
    for name, rs in results.items():
        assert [r.ok for r in rs] == [True, True, True], [r.summary() for r in rs]
        assert [r.log_path for r in rs] == [str(p) for p in logs]
    wall_clock = ("wall_s", "realtime_factor", "out_path")  # out_path: each backend wrote to its own folder
    strip = lambda r: {k: v for k, v in r.to_json().items() if k not in wall_clock}  # noqa: E731
    assert [strip(r) for r in results["ray"]] == [strip(r) for r in results["local"]]
    assert results["ray"][0].derived_counts["/black_samurai/pose_estimate"] > 100
    for i in ("b1", "b2", "b3"):  # derived logs: bytes sent back by Ray, written in place by the pool
        assert (tmp_path / "ray" / f"{i}.mcap").read_bytes() == \
            (tmp_path / "local" / f"{i}.mcap").read_bytes()


def test_qa_dataset_from_demo_matches_on_ray_equals_the_serial_one(ray_backend, tmp_path):
    kw = dict(n_samples=60, seeds=(1,), synthetic_matches=1, opponents=("patrol",), seed=0)
    serial = generate_qa_dataset(out_path=tmp_path / "serial.jsonl", **kw)
    on_ray = generate_qa_dataset(out_path=tmp_path / "ray.jsonl", backend=ray_backend, **kw)
    assert serial["matches"] == on_ray["matches"] == ["demo-1-patrol", "synthetic-0"]
    assert (tmp_path / "serial.jsonl").read_bytes() == (tmp_path / "ray.jsonl").read_bytes()
    assert sum(1 for _ in open(tmp_path / "ray.jsonl")) == 60


@pytest.mark.parametrize("which", ["local", "ray"])
def test_a_model_is_loaded_once_per_worker_not_once_per_task(which, ray_backend, local_backend):
    backend = ray_backend if which == "ray" else local_backend
    infos = backend.map(helpers.cached_model_probe, range(12), desc="probe")
    pids = {i["pid"] for i in infos}
    assert all(i["loads"] == 1 and i["cached"] for i in infos)  # every task found its worker's copy
    assert 1 <= len(pids) <= 2  # two workers at most: at most two loads for twelve tasks


@pytest.mark.parametrize("which", ["local", "ray"])
def test_results_come_in_task_order_and_a_failing_task_is_named(which, ray_backend, local_backend):
    backend = ray_backend if which == "ray" else local_backend
    assert backend.map(helpers.square_or_fail, [5, 3, 7, 1, 0], desc="squares") == [25, 9, 49, 1, 0]
    with pytest.raises(BatchTaskError, match=r"squares: task 2 failed: ValueError: task input 2 is bad"):
        backend.map(helpers.square_or_fail, [0, 1, 2, 3], desc="squares")


def test_one_worker_runs_in_this_process():
    backend = LocalBackend(workers=1)
    assert backend.map(helpers.square_or_fail, [3, 4]) == [9, 16]
    assert backend._pool is None  # no pool was started


def test_bad_backend_requests_say_what_is_wrong():
    with pytest.raises(BatchError, match="unknown backend 'dask'"):
        make_backend("dask")
    with pytest.raises(BatchError, match="--address is for --backend ray"):
        make_backend("local", address="10.0.0.1:6379")
    with pytest.raises(BatchError, match="workers must be a positive integer, got 0"):
        make_backend("local", workers=0)
    with pytest.raises(BatchError, match="num_cpus sizes a Ray instance started here"):
        RayBackend(address="10.0.0.1:6379", num_cpus=4)


def test_a_worker_running_other_code_than_the_driver_is_refused():
    from llm_mars.batch.worker import CodeMismatchError, check_code, code_fingerprint

    check_code(code_fingerprint())  # the same code: fine
    with pytest.raises(CodeMismatchError,
                       match=r"runs llm_mars code [0-9a-f]{16}, the driver 0{16}: install the same"):
        check_code("0" * 16)
