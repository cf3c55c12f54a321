"""``python killed_match.py PROBE ARGS...``: ``llm-mars ARGS`` with a probe of how far the log writer got.

The SIGKILL test runs a match through this script. After every completed ``LogWriter.write`` the
probe stores, in a shared memory-mapped file that outlives the process, the largest simulation
time written so far and the number of events written per whole second of simulation time. That
is what the process had reached when it was killed: the recovered log is compared against it.
"""
from __future__ import annotations

import mmap
import struct
import sys

SECONDS = 128  # per-second counters (a match is 100 s)
SIZE = 8 * (2 + SECONDS)  # max t_ns, total, then counts per second


def main() -> int:
    probe_path, args = sys.argv[1], sys.argv[2:]
    with open(probe_path, "r+b") as f:
        mm = mmap.mmap(f.fileno(), SIZE)
    from llm_mars.log import writer

    original = writer.LogWriter.write
    state = {"max": -1, "total": 0}
    counts = [0] * SECONDS

    def write(self, event, robot=None):  # type: ignore[no-untyped-def]
        original(self, event, robot)
        t_ns = event.stamp_ns()
        second = min(t_ns // 1_000_000_000, SECONDS - 1)
        counts[second] += 1
        state["total"] += 1
        state["max"] = max(state["max"], t_ns)
        struct.pack_into("<q", mm, 16 + 8 * second, counts[second])
        struct.pack_into("<qq", mm, 0, state["max"], state["total"])

    writer.LogWriter.write = write  # type: ignore[method-assign]
    from llm_mars.cli import main as cli_main

    return cli_main(args)


def read_probe(path: str) -> tuple[int, int, list[int]]:
    with open(path, "rb") as f:
        data = f.read(SIZE)
    max_t, total = struct.unpack_from("<qq", data, 0)
    return max_t, total, list(struct.unpack_from(f"<{SECONDS}q", data, 16))


if __name__ == "__main__":
    raise SystemExit(main())
