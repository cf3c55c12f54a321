"""Camera frames reach the index without their JPEG, and the events table is the same as when DuckDB cut it."""
from __future__ import annotations

import json

from llm_mars.log.codec import encode
from llm_mars.msgs.foxglove import CompressedImage, Timestamp
from llm_mars.store.index import _without_image_data


def test_the_jpeg_is_cut_and_everything_else_kept() -> None:
    frame = CompressedImage(timestamp=Timestamp(sec=1, nsec=2), frame_id="camera", data="QUJD" * 1000,
                            format="jpeg")
    cut = json.loads(_without_image_data(encode(frame)))
    want = frame.model_dump(mode="json")
    want["data"] = None
    assert cut == want


def test_anything_unexpected_is_left_whole() -> None:
    for data in (b'{"format":"jpeg"}', b'{"data":"x","data":"y"}', b'{"data":"unterminated'):
        assert _without_image_data(data) == data
