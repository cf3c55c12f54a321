"""Event log throughput: pydantic events through LogWriter/LogReader vs raw mcap, same payloads."""
from __future__ import annotations

import base64
import io
import json
import time
from typing import Any

import numpy as np
from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer

from ..log.codec import encode
from ..log.reader import LogReader
from ..log.writer import LogWriter
from ..msgs import CompressedImage, Timestamp, WheelOdometry
from ..msgs.base import Event


def _workload(n_small: int, n_images: int, image_bytes: int) -> list[tuple[Event, str | None]]:
    rng = np.random.default_rng(0)
    image = base64.b64encode(rng.integers(0, 256, image_bytes, dtype=np.uint8).tobytes()).decode()
    events: list[tuple[Event, str | None]] = []
    every = max(1, n_small // max(1, n_images))
    for i in range(n_small):
        t = i * 25_000_000
        events.append((WheelOdometry(t_ns=t, robot="black_samurai", dx_m=0.01 + i * 1e-7, dy_m=-0.0002,
                                     dyaw_rad=0.001, vx_mps=0.4, vy_mps=0.0, wz_radps=0.04), None))
        if i % every == 0 and len(events) < n_small + n_images:
            events.append((CompressedImage(timestamp=Timestamp.from_ns(t), frame_id="camera", data=image,
                                           format="jpeg"), None))
    return events


def _time(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def run(quick: bool = False) -> dict[str, Any]:
    n_small = 20_000 if quick else 200_000
    n_images = 20 if quick else 200
    events = _workload(n_small, n_images, 50_000 * 3 // 4)  # 50 KB once base64-encoded
    payloads = [(e.topic(r), e.stamp_ns(), encode(e)) for e, r in events]
    small_only = [(e, r) for e, r in events if isinstance(e, WheelOdometry)]

    def ours_write(items) -> bytes:
        buf = io.BytesIO()
        with LogWriter(buf) as w:
            for e, r in items:
                w.write(e, r)
        return buf.getvalue()

    def raw_write(items) -> bytes:
        buf = io.BytesIO()
        w = Writer(buf, compression=CompressionType.ZSTD)
        w.start()
        ids: dict[str, int] = {}
        for topic, t, data in items:
            cid = ids.get(topic)
            if cid is None:
                sid = w.register_schema(topic, "jsonschema", b"{}")
                cid = ids[topic] = w.register_channel(topic, "json", sid)
            w.add_message(cid, log_time=t, data=data, publish_time=t)
        w.finish()
        return buf.getvalue()

    raw_small = [p for p in payloads if not p[0].startswith("/camera")]
    result: dict[str, Any] = {"events_small": n_small, "events_images": n_images, "image_kb": 50}
    holder: dict[str, bytes] = {}

    t_ours_small = _time(lambda: holder.__setitem__("small", ours_write(small_only)))
    t_raw_small = _time(lambda: raw_write(raw_small))
    t_ours_mix = _time(lambda: holder.__setitem__("mix", ours_write(events)))
    t_raw_mix = _time(lambda: holder.__setitem__("rawmix", raw_write(payloads)))

    import os
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "mix.mcap")
        with open(path, "wb") as f:
            f.write(holder["mix"])
        small_path = os.path.join(d, "small.mcap")
        with open(small_path, "wb") as f:
            f.write(holder["small"])
        t_ours_read_small = _time(lambda: LogReader(small_path).records())
        t_ours_read_mix = _time(lambda: LogReader(path).records())

        def raw_read(p: str) -> None:
            with open(p, "rb") as f:
                for _s, _c, m in make_reader(f).iter_messages(log_time_order=False):
                    json.loads(m.data)

        t_raw_read_small = _time(lambda: raw_read(small_path))
        t_raw_read_mix = _time(lambda: raw_read(path))

    n_mix = len(events)
    result.update({
        "write_small_events_per_s": n_small / t_ours_small,
        "write_small_raw_mcap_events_per_s": n_small / t_raw_small,
        "write_small_ratio_vs_raw": t_raw_small / t_ours_small,
        "write_mix_events_per_s": n_mix / t_ours_mix,
        "write_mix_raw_mcap_events_per_s": n_mix / t_raw_mix,
        "write_mix_ratio_vs_raw": t_raw_mix / t_ours_mix,
        "read_small_events_per_s": n_small / t_ours_read_small,
        "read_small_raw_mcap_json_events_per_s": n_small / t_raw_read_small,
        "read_small_ratio_vs_raw": t_raw_read_small / t_ours_read_small,
        "read_mix_events_per_s": n_mix / t_ours_read_mix,
        "read_mix_raw_mcap_json_events_per_s": n_mix / t_raw_read_mix,
        "read_mix_ratio_vs_raw": t_raw_read_mix / t_ours_read_mix,
        "mix_file_mb": len(holder["mix"]) / 1e6,
        "notes": "ours = pydantic events encoded/decoded through llm_mars.log; raw = the same JSON payloads "
                 "through mcap.Writer / make_reader + json.loads, zstd chunks, in the same run",
    })
    return result
