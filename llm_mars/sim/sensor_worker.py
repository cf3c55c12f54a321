"""Camera frames drawn, and LiDAR scans computed, in a child process, answered in the order sent.

Why a process and not a thread: a frame is about 1.6 ms of JPEG encoding and 1 ms
of drawing, most of which is Python around small OpenCV calls. In a thread that
Python holds the GIL against the match loop, and each of the frame's dozen OpenCV
calls has to win the GIL back when it returns (up to the 5 ms switch interval
while the match runs Python): tried on the bench, a drawing thread left the match
as slow as drawing in line. A child process draws on the other core; the match
pays for sending the scene (~0.1 ms a frame) and reading back the base64 JPEG.
A pair of scans is ~0.3 ms of numpy geometry, sent as the rays' poses (~1 KB).

The child imports the renderer and the ray geometry only (no event models), and
an answer depends on nothing but what was sent: a frame on ``(CameraScene,
FrameNoise)``, whose random draws the match made, so the child draws the same
bytes ``camera_event`` would; scans on their rays and on the LiDAR's generator,
which comes with the first LiDAR shot and is drawn from here on in the order the
match would have drawn it (the match draws nothing more from it).

Messages both ways: one kind byte, a 4-byte little-endian length, the payload.
Requests ``S`` carry a frame's scene and draws as pickled plain tuples (``_pack``:
a quarter of the dataclasses' pickling time, paid by the match); ``L`` a LiDAR
shot's time, rays and (the first time) its geometry and generator. Answers ``A``
carry a frame's data or the pickled returns of a scan pair, ``E`` the child's
traceback (then it exits).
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
from typing import TYPE_CHECKING

import numpy as np

from .._child import child_env
from .camera import CameraScene, FrameNoise, SceneCake, SceneRobot, frame_data
from .lidar_rays import LidarGeometry

if TYPE_CHECKING:
    from .sensors import CameraShot, LidarShot

_HEADER = struct.Struct("<cI")
_PIPE_BYTES = 1 << 20  # what Linux lets anyone ask for (fs.pipe-max-size): a dozen frames, 900 requests


class SensorWorkerError(RuntimeError):
    """The sensor worker failed to draw a frame or compute a scan, or ended before it did."""


def _widen_pipe(fd: int) -> int:
    """Make a pipe as large as the system allows; returns its capacity in bytes."""
    try:
        import fcntl

        fcntl.fcntl(fd, fcntl.F_SETPIPE_SZ, _PIPE_BYTES)
        return int(fcntl.fcntl(fd, fcntl.F_GETPIPE_SZ))
    except (ImportError, AttributeError, OSError):
        return 16384  # what every POSIX pipe holds at least


class SensorWorker:
    """The match's side: ``send`` shots, then ``take`` their answers in the same order (``answer_of`` reads one).

    ``send`` never blocks on a full pipe: it first takes answers (keeping them) until the
    requests not yet answered fit in the request pipe, so the child can always finish what
    it holds and the two never wait on each other.
    """

    def __init__(self) -> None:
        self._proc = subprocess.Popen([sys.executable, "-m", __name__], stdin=subprocess.PIPE,
                                      stdout=subprocess.PIPE, env=child_env())
        assert self._proc.stdin is not None and self._proc.stdout is not None
        self._requests, self._answers = self._proc.stdin, self._proc.stdout
        self._request_room = _widen_pipe(self._requests.fileno())
        self._answers_fd = self._answers.fileno()
        _widen_pipe(self._answers_fd)
        self._unanswered: deque[int] = deque()  # sizes of the requests sent and not answered yet
        self._unanswered_bytes = 0
        self._received = bytearray()
        self._answers_read: deque[bytes] = deque()  # answers read, not taken yet
        self._failure: SensorWorkerError | None = None
        self._lidars: dict[tuple[int, int], tuple[int, LidarGeometry, np.random.Generator]] = {}

    def send(self, shot: CameraShot | LidarShot) -> None:
        message = self._request(shot)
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

    def _request(self, shot: CameraShot | LidarShot) -> bytes:
        # Told apart by their fields: the shots' module (event models) is not imported in the child.
        if not _is_lidar(shot):
            return _message(b"S", _pack(shot.scene, shot.noise))  # type: ignore[union-attr]
        lidar: LidarShot = shot  # type: ignore[assignment]
        # A LiDAR's geometry and generator go with its first shot only: the child keeps them by a number
        # and draws from its copy of the generator from then on (the match's copy is drawn no more).
        key = (id(lidar.geometry), id(lidar.rng))
        first = key not in self._lidars
        if first:
            self._lidars[key] = (len(self._lidars), lidar.geometry, lidar.rng)  # held: their ids stay theirs
        number = self._lidars[key][0]
        # Lists, not arrays: each small array pickles with a header of its own, floats do not (exact either way).
        scans = [(robot, [a.tolist() for a in history], others.tolist()) for robot, history, others in lidar.scans]
        sources = (lidar.geometry, lidar.rng) if first else None
        return _message(b"L", pickle.dumps((number, sources, lidar.t_ns, scans), protocol=pickle.HIGHEST_PROTOCOL))

    def ready(self) -> bool:
        """Whether the oldest shot sent is answered (reads what has arrived, never waits)."""
        if not self._answers_read and self._failure is None:
            self._receive(block=False)
        return bool(self._answers_read) or self._failure is not None

    def take(self) -> bytes:
        """The oldest shot's answer (waits for it); raises SensorWorkerError if the child failed."""
        while not self._answers_read:
            if self._failure is not None:
                raise self._failure
            self._receive(block=True)
        return self._answers_read.popleft()

    def close(self) -> None:
        """End the child (it finishes the shot in hand); answers not taken are dropped."""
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
        received = self._received
        received += chunk
        # A read holds up to a dozen frames or more scans: take them by offset and cut the bytes taken once
        # (cutting each answer off the front would move the rest of the read each time).
        start = 0
        with memoryview(received) as view:  # released before the cut (a bytearray with a view cannot resize)
            while len(view) - start >= _HEADER.size:
                kind, size = _HEADER.unpack_from(view, start)
                end = start + _HEADER.size + size
                if len(view) < end:
                    break
                payload = bytes(view[start + _HEADER.size:end])  # one copy, out of the read
                start = end
                if kind == b"E":
                    self._failure = SensorWorkerError(
                        f"the sensor worker failed to develop a shot (a camera frame or a LiDAR scan):\n"
                        f"{payload.decode('utf-8', 'replace')}")
                    break
                self._unanswered_bytes -= self._unanswered.popleft()
                self._answers_read.append(payload)
        del received[:start]

    def _ended(self) -> SensorWorkerError:
        if self._failure is not None:
            return self._failure
        code = self._proc.wait()
        return SensorWorkerError(f"the sensor worker ended (exit code {code}) with {len(self._unanswered)} "
                                 "shot(s) not answered; its error, if any, is on stderr above")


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
    """The child: draw each requested frame and compute each scan, answer in order, until the requests end."""
    import signal

    import cv2

    # Ctrl-C reaches the whole process group: the match decides what to do (it writes out what it has,
    # then closes the requests), so the child goes on until the requests end.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    cv2.setNumThreads(1)  # one core draws; the match has the other
    requests = sys.stdin.buffer
    answers = os.dup(sys.stdout.fileno())
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())  # a stray print goes to stderr, not into the answers
    lidars: dict[int, tuple[LidarGeometry, np.random.Generator]] = {}
    try:
        while True:
            header = _read_exactly(requests, _HEADER.size)
            if not header:
                return 0
            kind, size = _HEADER.unpack(header)
            try:
                payload = _read_exactly(requests, size)
                if kind == b"S":
                    answer = frame_data(*_unpack(payload))
                else:
                    answer = _scan_returns(payload, lidars)
            except Exception:
                _write_all(answers, _message(b"E", traceback.format_exc().encode("utf-8")))
                return 1
            _write_all(answers, _message(b"A", answer))
    except BrokenPipeError:  # the match stopped reading (it ended early): no one is left to answer
        return 0


def _scan_returns(payload: bytes, lidars: dict[int, tuple[LidarGeometry, np.random.Generator]]) -> bytes:
    """A LiDAR shot's returns, pickled: drawn from the child's copy of its generator, in the order sent."""
    number, sources, t_ns, scans = pickle.loads(payload)
    if sources is not None:
        lidars[number] = sources
    geometry, rng = lidars[number]
    scans = tuple((robot, tuple(np.array(a, dtype=np.float64) for a in history),
                   np.array(others, dtype=np.float64).reshape(-1, 3)) for robot, history, others in scans)
    # The returns as float64 bytes, (2, R, N): the match reads them with one tolist (a quarter of unpickling lists).
    return np.array(geometry.drawn_returns(t_ns, scans, rng), dtype=np.float64).tobytes()


def _is_lidar(shot: CameraShot | LidarShot) -> bool:
    return hasattr(shot, "rng")


def answer_of(shot: CameraShot | LidarShot, answer: bytes) -> object:
    """What ``shot.develop()`` gives, from the worker's answer to it."""
    if not _is_lidar(shot):
        return answer
    lidar: LidarShot = shot  # type: ignore[assignment]
    returns = np.frombuffer(answer, dtype=np.float64).reshape(2, len(lidar.scans), lidar.geometry.config.beams)
    ranges, intensities = returns.tolist()
    return ranges, intensities


if __name__ == "__main__":
    sys.exit(main())
