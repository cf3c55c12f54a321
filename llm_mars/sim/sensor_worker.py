"""Camera frames drawn in a child process, in the order they are sent.

Why a process and not a thread: a frame is about 1.6 ms of JPEG encoding and 1 ms
of drawing, most of which is Python around small OpenCV calls. In a thread that
Python holds the GIL against the match loop, and each of the frame's dozen OpenCV
calls has to win the GIL back when it returns (up to the 5 ms switch interval
while the match runs Python): tried on the bench, a drawing thread left the match
as slow as drawing in line. A child process draws on the other core; the match
pays for sending the scene (~0.1 ms a frame) and reading back the base64 JPEG.

The child imports the renderer only (no event models), and a frame depends on
nothing but what is sent, ``(CameraScene, FrameNoise)``: the random draws were
made by the match, so the child draws the same bytes ``camera_event`` would.

Messages both ways: one kind byte, a 4-byte little-endian length, the payload.
Requests ``S`` carry the scene and the draws as pickled plain tuples (``_pack``: a
quarter of the dataclasses' pickling time, paid by the match); answers ``F`` the
frame's data, ``E`` the child's traceback (then it exits).
"""
from __future__ import annotations

import os
import pickle
import select
import struct
import subprocess
import sys
import traceback
from collections import deque
from pathlib import Path

import numpy as np

from ..perception.render import CameraScene, FrameNoise, SceneCake, SceneRobot, frame_data

_HEADER = struct.Struct("<cI")
_PIPE_BYTES = 1 << 20  # what Linux lets anyone ask for (fs.pipe-max-size): a dozen frames, 900 requests
_PACKAGE_ROOT = str(Path(__file__).resolve().parents[2])  # the folder holding llm_mars, for the child's imports


class CameraWorkerError(RuntimeError):
    """The camera worker failed to draw a frame, or ended before it did."""


def _widen_pipe(fd: int) -> int:
    """Make a pipe as large as the system allows; returns its capacity in bytes."""
    try:
        import fcntl

        fcntl.fcntl(fd, fcntl.F_SETPIPE_SZ, _PIPE_BYTES)
        return int(fcntl.fcntl(fd, fcntl.F_GETPIPE_SZ))
    except (ImportError, AttributeError, OSError):
        return 16384  # what every POSIX pipe holds at least


class CameraWorker:
    """The match's side: ``send`` shots, then ``take`` their frames' data in the same order.

    ``send`` never blocks on a full pipe: it first takes answers (keeping them) until the
    requests not yet answered fit in the request pipe, so the child can always finish what
    it holds and the two never wait on each other.
    """

    def __init__(self) -> None:
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (_PACKAGE_ROOT, env.get("PYTHONPATH")) if p)
        self._proc = subprocess.Popen([sys.executable, "-m", __name__], stdin=subprocess.PIPE,
                                      stdout=subprocess.PIPE, env=env)
        assert self._proc.stdin is not None and self._proc.stdout is not None
        self._requests, self._answers = self._proc.stdin, self._proc.stdout
        self._request_room = _widen_pipe(self._requests.fileno())
        self._answers_fd = self._answers.fileno()
        _widen_pipe(self._answers_fd)
        self._unanswered: deque[int] = deque()  # sizes of the requests sent and not answered yet
        self._unanswered_bytes = 0
        self._received = bytearray()
        self._frames: deque[bytes] = deque()  # answers read, not taken yet
        self._failure: CameraWorkerError | None = None

    def send(self, scene: CameraScene, noise: FrameNoise) -> None:
        message = _message(b"S", _pack(scene, noise))
        while self._unanswered and self._unanswered_bytes + len(message) > self._request_room:
            if self._failure is not None:
                raise self._failure
            self._receive(block=True)
        self._unanswered.append(len(message))
        self._unanswered_bytes += len(message)
        try:
            self._requests.write(message)
            self._requests.flush()
        except BrokenPipeError:
            self._receive(block=True)  # the child is gone: its last words say why
            raise self._ended()

    def ready(self) -> bool:
        """Whether the oldest frame sent is drawn (reads what has arrived, never waits)."""
        if not self._frames and self._failure is None:
            self._receive(block=False)
        return bool(self._frames) or self._failure is not None

    def take(self) -> bytes:
        """The oldest frame's data (waits for it); raises CameraWorkerError if the child failed."""
        while not self._frames:
            if self._failure is not None:
                raise self._failure
            self._receive(block=True)
        return self._frames.popleft()

    def close(self) -> None:
        """End the child (it finishes the frame it is drawing); frames not taken are dropped."""
        # The child sees the requests end, or EPIPE if it is writing an answer no one is left to read.
        try:
            self._requests.close()
        except BrokenPipeError:
            pass
        self._answers.close()
        try:
            self._proc.wait(timeout=10.0)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait()

    def _receive(self, block: bool) -> None:
        if self._failure is not None:
            return
        if not block and not select.select([self._answers_fd], [], [], 0.0)[0]:
            return
        chunk = os.read(self._answers_fd, _PIPE_BYTES)
        if not chunk:
            self._failure = self._ended()
            return
        self._received += chunk
        while len(self._received) >= _HEADER.size:
            kind, size = _HEADER.unpack_from(self._received)
            end = _HEADER.size + size
            if len(self._received) < end:
                break
            payload = bytes(self._received[_HEADER.size:end])
            del self._received[:end]
            if kind == b"E":
                self._failure = CameraWorkerError(
                    f"the camera worker failed to draw a frame:\n{payload.decode('utf-8', 'replace')}")
                return
            self._unanswered_bytes -= self._unanswered.popleft()
            self._frames.append(payload)

    def _ended(self) -> CameraWorkerError:
        if self._failure is not None:
            return self._failure
        code = self._proc.wait()
        return CameraWorkerError(f"the camera worker ended (exit code {code}) with {len(self._unanswered)} "
                                 "frame(s) not drawn; its error, if any, is on stderr above")


def _message(kind: bytes, payload: bytes) -> bytes:
    return _HEADER.pack(kind, len(payload)) + payload


def _pack(scene: CameraScene, noise: FrameNoise) -> bytes:
    robots = [(r.marker_id, r.x_m, r.y_m, r.yaw_rad) for r in scene.robots]
    cakes = [(k.x_m, k.y_m, k.layers, k.cherry) for k in scene.cakes]
    return pickle.dumps((robots, cakes, [c.tolist() for c in noise.corners_px], noise.window_start),
                        protocol=pickle.HIGHEST_PROTOCOL)


def _unpack(payload: bytes) -> tuple[CameraScene, FrameNoise]:
    """What ``_pack`` packed, equal to it (floats travel exactly)."""
    robots, cakes, corners, window_start = pickle.loads(payload)
    scene = CameraScene(tuple(SceneRobot(*r) for r in robots), tuple(SceneCake(*k) for k in cakes))
    return scene, FrameNoise(tuple(np.array(c, dtype=np.float64) for c in corners), window_start)


def _read_exactly(stream, size: int) -> bytes:
    """``size`` bytes of a buffered stream (its read waits for them); b"" at the end between messages."""
    data = stream.read(size)
    if data and len(data) != size:
        raise EOFError(f"the match's side closed mid-message ({len(data)} of {size} bytes)")
    return data


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]


def main() -> int:
    """The child: draw each requested frame, answer in order, until the requests end."""
    import signal

    import cv2

    # Ctrl-C reaches the whole process group: the match decides what to do (it writes out what it has,
    # then closes the requests), so the child goes on until the requests end.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    cv2.setNumThreads(1)  # one core draws; the match has the other
    requests = sys.stdin.buffer
    answers = os.dup(sys.stdout.fileno())
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())  # a stray print goes to stderr, not into the answers
    try:
        while True:
            header = _read_exactly(requests, _HEADER.size)
            if not header:
                return 0
            _, size = _HEADER.unpack(header)
            try:
                scene, noise = _unpack(_read_exactly(requests, size))
                answer = _message(b"F", frame_data(scene, noise))
            except Exception:
                _write_all(answers, _message(b"E", traceback.format_exc().encode("utf-8")))
                return 1
            _write_all(answers, answer)
    except BrokenPipeError:  # the match stopped reading (it ended early): no one is left to answer
        return 0


if __name__ == "__main__":
    sys.exit(main())
