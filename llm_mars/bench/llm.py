"""Benchmark of the language model: latency by task count, tokens/s, adapter switch, validity.

``run(quick)`` loads the shipped model (base + bt + qa), generates trees for
held-out commands of 1..6 tasks (phrasings never trained on), and times
adapter switches, and a fresh ``llm-mars generate`` process beside the same
command generated in process. Full mode also reports held-out accuracy and,
when the benchmark file exists, seed60 structural task integration.
"""
from __future__ import annotations

import statistics
import time
from typing import Any

from ..bt.library import robot_library
from ..bt.validate import validate_document
from ..bt.xml import parse_document
from ..dataset.bt_samples import DatasetConfig, generate_samples
from . import steps

# The seed paper (LLM-MARS, Lykov et al. 2023): Falcon-7B with two LoRA adapters.
PEER = {"name": "LLM-MARS (Lykov et al. 2023)", "task_integration_avg_1_to_6": 0.7928,
        "adapter_switch_s": 40.0, "model": "Falcon-7B + 2 LoRA"}


def _pct(values: list[float], q: float) -> float:
    s = sorted(values)
    return s[min(len(s) - 1, int(round(q * (len(s) - 1))))]


HELDOUT_SEED = 123  # the generated held-out phrasings README reports (another: `bench llm --seed N`)


def run(quick: bool = False, seed: int = HELDOUT_SEED) -> dict[str, Any]:
    from ..llm.evaluate import evaluate_bench, evaluate_samples
    from ..llm.generate import load_default_model

    gen = load_default_model()
    per_n = 3 if quick else 20
    samples = generate_samples(DatasetConfig(n_samples=per_n * 40, seed=seed, split="test"))
    chosen: dict[int, list[dict[str, object]]] = {n: [] for n in range(1, 7)}
    for s in samples:
        n = int(s["n_tasks"])  # type: ignore[arg-type]
        if len(chosen[n]) < per_n:
            chosen[n].append(s)
    gen.generate("black samurai go home")  # warm-up: first call compiles kernels and the grammar cache
    lib = robot_library()
    latency: dict[str, dict[str, float]] = {}
    tokens = seconds = 0.0
    valid = total = 0
    for n, items in steps(chosen.items(), "commands by task count", total=len(chosen)):
        times = []
        for s in items:
            out = gen.generate(str(s["command"]), team=str(s["team"]))  # type: ignore[arg-type]
            times.append(out.latency_s)
            tokens += out.n_tokens
            seconds += out.latency_s
            total += 1
            valid += all(not validate_document(parse_document(d), lib) for d in out.trees.values())
        latency[str(n)] = {"median_s": statistics.median(times), "p90_s": _pct(times, 0.9), "n": len(times)}
    switches = []
    for i in range(10 if quick else 50):
        switches.append(gen.set_adapter("qa" if i % 2 == 0 else "bt"))
    gen.set_adapter("bt")
    result: dict[str, Any] = {
        "latency_by_tasks": latency,
        "tokens_per_s": tokens / max(seconds, 1e-9),
        "adapter_switch_median_ms": 1000 * statistics.median(switches),
        "valid_tree_rate": valid / max(1, total),
        "model": {"model_id": gen.model_id, "base_hash": gen.base_hash,
                  "adapters": {k: v[1] for k, v in gen.adapters.items()},
                  "backend": "onnxruntime" if getattr(gen, "session", None) is not None else "torch"},
        "decoding": {"strategy": "greedy", "grammar": gen.decoding.grammar,
                     "max_new_tokens": gen.max_new_tokens, "threads": 1},
        "config": {"quick": quick, "commands_per_task_count": per_n, "split": "test", "data_seed": seed},
        "peer": PEER,
    }
    result["generate_fresh"] = fresh_generate(gen, runs=3 if quick else 5)
    result["ask"] = _ask_latency(gen, quick)
    if not quick:
        t0 = time.perf_counter()
        held = evaluate_samples(gen, [s for items in chosen.values() for s in items])
        result["heldout"] = {k: v for k, v in held.items() if k != "errors"}
        try:
            bench = evaluate_bench(gen)
            result["seed60"] = {k: v for k, v in bench.items() if k != "rows"}
        except FileNotFoundError:
            result["seed60"] = None
        result["sets"] = benchmark_sets()
        result["accuracy_eval_s"] = time.perf_counter() - t0
    return result


# The benchmark files and what they are: development sets were looked at while choosing rules, data and
# weights; the test set never was (its figures are aggregates only).
BENCH_SETS: tuple[tuple[str, str], ...] = (("seed60", "development"), ("operators", "development"),
                                           ("opdev90", "development"), ("dev144", "development"),
                                           ("dev90", "development"), ("dev90b", "development"),
                                           ("dev90c", "development"), ("dev90d", "development"),
                                           ("dev90e", "development"), ("dev90f", "development"),
                                           ("dev90g", "development"), ("dev90h", "development"),
                                           ("dev90i", "development"), ("dev90k", "development"),
                                           ("dev90l", "development"), ("dev90m", "development"),
                                           ("dev90n", "development"), ("dev90o", "development"),
                                           ("dev90p", "development"), ("dev90q", "development"),
                                           ("dev90r", "development"), ("dev120c", "development"),
                                           ("dev120d", "development"), ("dev120e", "development"),
                                           ("dev120f", "development"), ("blind120", "test"))


def benchmark_sets(names: tuple[tuple[str, str], ...] = BENCH_SETS, folder: Any = None) -> dict[str, Any]:
    """Structural task integration of the shipped model's trees on each benchmark file, by role (the
    execution figures need matches: ``llm-mars eval --bench FILE``; README lists them)."""
    import tempfile
    from pathlib import Path

    from ..app.eval_runner import evaluate
    from ..batch.eval_jobs import ModelTrees

    here = Path(folder) if folder is not None else Path(__file__).resolve().parent.parent / "data" / "bench"
    out: dict[str, Any] = {}
    for name, role in steps(names, "benchmark sets", total=len(names)):
        path = here / f"{name}.jsonl"
        if not path.exists():
            out[name] = None
            continue
        with tempfile.TemporaryDirectory() as tmp:
            s = evaluate(path, tmp, generator=ModelTrees(), test_set=role == "test")
        out[name] = {"role": role, "items": s["items"], "tasks": s["tasks"],
                     "structural_avg_1_6_pct": s["average_1_6_pct"]["structural"],
                     "structural_by_task_count": {k: v["structural"] for k, v in s["by_task_count"].items()},
                     "valid_tree_rate_pct": s["valid_tree_rate_pct"]}
    return out


FRESH_COMMAND = "Black Samurai, build a legendary cake on plate 2"


def _fresh_env(tmp: str) -> dict[str, str]:
    """The environment of a fresh command: bytecode as after `pip install` (which compiles it); a machine
    that forbids writing it (PYTHONDONTWRITEBYTECODE) would compile llm_mars' sources in every process."""
    import os
    from pathlib import Path

    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["PYTHONPYCACHEPREFIX"] = str(Path(tmp) / "pycache")
    return env


def fresh_generate(gen: Any, runs: int = 5, command: str = FRESH_COMMAND) -> dict[str, Any]:
    """``llm-mars generate COMMAND`` as a new process (Python, the model and its runtime loaded each time:
    what an operator waits for per order), median of ``runs`` after one that writes the bytecode, beside
    the same command's generation in this process (the model resident)."""
    import subprocess
    import sys
    import tempfile

    resident = []
    for _ in range(max(3, runs)):
        out = gen.generate(command)
        resident.append(out.latency_s)
    with tempfile.TemporaryDirectory() as tmp:
        env = _fresh_env(tmp)

        def once() -> tuple[float, str]:
            t0 = time.perf_counter()
            done = subprocess.run([sys.executable, "-m", "llm_mars.cli", "generate", "--json", "--no-clarify",
                                   command], check=True, capture_output=True, text=True, env=env)
            import json

            return time.perf_counter() - t0, str(json.loads(done.stdout)["program"])

        once()  # writes the bytecode
        walls, programs = zip(*(once() for _ in range(runs)))
    return {"command": command, "fresh_command_median_s": statistics.median(walls),
            "fresh_command_max_s": max(walls), "fresh_command_runs": runs,
            "resident_median_s": statistics.median(resident),
            "same_program_as_resident": all(p == out.program for p in programs), "goal_s": 1.5,
            "note": "fresh_command: `llm-mars generate --json --no-clarify COMMAND` as a new process, bytecode "
                    "cached (wall time: interpreter, imports, model load, decoding, trees); resident: "
                    "generate() in a process that holds the model"}


ASK_QUESTIONS = ("How many cherries has Orange Shogun collected?", "Why did Black Samurai stop at 40 s?",
                 "What is the score at 60 s?", "Where is opponent 1?", "What will Black Samurai do next?",
                 "Who collected more cherries, Black Samurai or Orange Shogun?")


def _ask_latency(gen: Any, quick: bool) -> dict[str, Any]:
    """``ask`` on a real 100 s match log (camera, scans), with the default (typed) answerer and with the
    qa adapter: in a process that holds everything (chat, a service), and as a fresh ``llm-mars ask``
    command (Python and, for the adapter, onnxruntime and the model loaded each time)."""
    import os
    import subprocess
    import sys
    import tempfile
    from pathlib import Path

    from ..app.ask import ask
    from .match_log import record_match

    with tempfile.TemporaryDirectory() as tmp:
        log = record_match(Path(tmp) / "match.mcap", match_s=20.0 if quick else 100.0)
        # Bytecode as after `pip install` (which compiles it): a machine that forbids writing it
        # (PYTHONDONTWRITEBYTECODE) would compile llm_mars' sources in every process.
        env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
        env["PYTHONPYCACHEPREFIX"] = str(Path(tmp) / "pycache")

        def measure(answerer: Any, cli: list[str]) -> dict[str, Any]:
            ask(log, ASK_QUESTIONS[0], answerer=answerer)  # warm-up: the first read of a file
            warm = []
            for q in ASK_QUESTIONS * (1 if quick else 3):
                t0 = time.perf_counter()
                ask(log, q, answerer=answerer)
                warm.append(time.perf_counter() - t0)
            resident = {q: ask(log, q, answerer=answerer).answer for q in ASK_QUESTIONS}

            def fresh(q: str) -> tuple[float, str]:
                t0 = time.perf_counter()
                done = subprocess.run([sys.executable, "-m", "llm_mars.cli", "ask", str(log), q, *cli],
                                      check=True, capture_output=True, text=True, env=env)
                return time.perf_counter() - t0, done.stdout.strip()

            fresh(ASK_QUESTIONS[0])  # writes the bytecode
            cold, same = [], 0
            for q in ASK_QUESTIONS * (1 if quick else 2):
                seconds, answer = fresh(q)
                cold.append(seconds)
                same += answer == resident[q]
            return {"resident_median_s": statistics.median(warm), "resident_max_s": max(warm),
                    "fresh_command_median_s": statistics.median(cold), "fresh_command_max_s": max(cold),
                    "fresh_command_runs": len(cold), "fresh_answers_same_as_resident": f"{same}/{len(cold)}"}

        return {"log_mb": round(log.stat().st_size / 1e6, 1), "match_s": 20.0 if quick else 100.0,
                "typed": measure(None, []), "qa_adapter": measure(gen.qa_answerer(), ["--answerer", "qa"]),
                "goal_s": 1.0,
                "note": "typed: the default answerer (the question read into a typed query over the log's "
                        "events); qa_adapter: the qa adapter reading it into the closed list of context "
                        "queries; resident: ask() in a process that holds everything (chat, a service); "
                        "fresh_command: `llm-mars ask LOG Q` as a new process, bytecode cached"}
