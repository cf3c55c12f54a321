"""Camera frames drawn and read by perception in a worker process while a live match plays on.

A frame's detections are stamped ``PerceptionConsumer.latency_ns`` (100 ms of simulation) after its
exposure, and until then nothing in the match reads the frame: the robots and the localization see
the detections, and the log only keeps the frame. So the match hands a frame's shot (the scene and
the noise the match drew for it, ``sim.sensors.CameraShot``) to a child process, which draws the
JPEG and runs perception's own ``step`` on it while the match plays the next 100 ms, and takes the
answer when the stream reaches the detections' time (``LiveConsumers.write_camera_shot`` holds the
log's writes behind the frame meanwhile, so the log gets the same events in the same order).

Drawing and reading the frames is the largest share of a match's CPU; the child does it on another
core. Where it does not pay (``worth_it``: two cores), frames are made in line, as before.
A frame the child cannot take at once (it is still importing, or busy with the last frame) is made in
this process when it is due, by the same functions: who made a frame never changes what it holds,
so the log is the same whichever process made each frame.

Messages both ways are a 4-byte little-endian length and a pickle. The child first answers
``("ready", None)`` once it has imported; then ``("ok", (data, emitted))`` per shot (the frame's
base64 JPEG and perception's events), or ``("error", traceback)`` and it ends. A child that fails
or ends is not used again: its frames are made here, where the same error, if any, is raised.
"""
from __future__ import annotations

import os
import pickle
import select
import struct
import subprocess
import sys
import traceback
import weakref
from typing import IO, Any

from .._child import child_env
from ..consumers import Emitted
from ..msgs.foxglove import CompressedImage
from ..perception.detect import PerceptionConsumer
from ..record import make_record
from ..sim.sensors import CameraShot, camera_image

_LENGTH = struct.Struct("<I")
_PIPE_BYTES = 1 << 20  # a frame's answer is ~100 KB: the child writes it whole, without waiting for a read

# A match shorter than this ends about when the child has imported: the frames are made in line.
MIN_MATCH_S = 20.0
MIN_CORES = 3  # see worth_it
MATCH_S_DEFAULT = 100.0  # the rules' match, what `llm-mars match` plays


def worth_it(match_s: float, camera_enabled: bool) -> bool:
    """Whether a live match is likely to gain by a camera child: POSIX (its pipe is polled with select),
    a camera, a match long enough to pay for the child's start, and three cores or more for this
    process. On two cores the child and the match share them with everything else the machine runs:
    there (``bench live``: the same match with the child and in line, and their CPU) the frames' 100 ms
    of slack hold less work than a frame is, the child's pipes and imports cost CPU of their own, and the
    match came out slower with the child than without."""
    if os.name != "posix" or not camera_enabled or match_s < MIN_MATCH_S:
        return False
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:
        cores = os.cpu_count() or 1
    return cores >= MIN_CORES


_started: list[CameraAhead] = []  # a child started ahead of its match (``start_early``), not yet taken


def start_early() -> None:
    """Start a camera child now, for the next match of this process to take (``take_or_start``): it
    imports while this process imports the match and the model writes the trees. Nothing happens
    where a child would not pay (``worth_it`` for a full match)."""
    if not _started and worth_it(MATCH_S_DEFAULT, True):
        _started.append(CameraAhead(PerceptionConsumer()))


def take_or_start(perception: PerceptionConsumer) -> CameraAhead:
    """The child started early, if it serves this perception's config; else a new one."""
    while _started:
        child = _started.pop()
        if child.perception.config == perception.config:
            child.perception = perception
            return child
        child.close()
    return CameraAhead(perception)


class Ticket:
    """A shot handed over: made by the child (``sent``) or, when due, here."""

    __slots__ = ("shot", "sent")

    def __init__(self, shot: CameraShot, sent: bool) -> None:
        self.shot, self.sent = shot, sent


class CameraAhead:
    """The match's side: ``submit`` each camera shot, then ``result`` of each ticket, in the same order."""

    def __init__(self, perception: PerceptionConsumer) -> None:
        self.perception = perception
        self.topic = CompressedImage.TOPIC
        self.latency_ns = perception.latency_ns
        self._proc: subprocess.Popen[bytes] | None = subprocess.Popen(
            [sys.executable, "-c", f"from {__name__} import serve; serve()"], stdin=subprocess.PIPE,
            stdout=subprocess.PIPE, bufsize=0, env=child_env())
        assert self._proc.stdin is not None and self._proc.stdout is not None
        self._requests: IO[bytes] = self._proc.stdin
        self._answers_fd = self._proc.stdout.fileno()
        _widen_pipe(self._answers_fd)
        self._ready = False
        self._in_child = 0  # shots sent and not answered yet
        self.made_here = 0  # frames this process made (the child was not ready, busy, or gone)
        self._taken = 0
        self._finalizer = weakref.finalize(self, _end, self._proc)
        try:
            _send(self._requests, perception.config)
        except OSError:
            self._give_up()

    def submit(self, shot: CameraShot) -> Ticket:
        """Send the shot to the child if it is ready and idle; else it is made here when due."""
        if self._proc is not None and self._in_child == 0 and self._is_ready():
            try:
                _send(self._requests, (shot.t_ns, shot.scene, shot.noise))
                self._in_child += 1
                return Ticket(shot, True)
            except OSError:  # the child is gone: this frame and the next are made here
                self._give_up()
        return Ticket(shot, False)

    def result(self, ticket: Ticket) -> tuple[CompressedImage, Emitted]:
        """The frame's image event and what perception derived from it (waits for the child's answer)."""
        data: bytes | None = None
        emitted: Emitted | None = None
        if ticket.sent:
            ticket.sent = False
            self._in_child -= 1
            answer = self._receive() if self._proc is not None else None
            if answer is not None and answer[0] == "ok":
                data, emitted = answer[1]
            else:
                self._give_up()
        self._taken += 1
        image = camera_image(ticket.shot.t_ns, data if data is not None else ticket.shot.develop())
        if emitted is None:
            self.made_here += 1
            _, emitted = self.perception.step(None, make_record(image))
        return image, emitted

    def wait_ready(self, timeout_s: float) -> bool:
        """Wait until the child has imported (at most ``timeout_s``); False if it has not, or failed."""
        if self._proc is None:
            return False
        if not self._ready and select.select([self._answers_fd], [], [], timeout_s)[0]:
            self._is_ready()
        return self._ready and self._proc is not None

    @property
    def frames(self) -> int:
        """Frames taken so far (by either process)."""
        return self._taken

    def close(self) -> None:
        """End the child (an answer not taken is dropped)."""
        self._give_up()

    # --- inside -----------------------------------------------------------------------------------
    def _is_ready(self) -> bool:
        if self._ready:
            return True
        assert self._proc is not None
        if not select.select([self._answers_fd], [], [], 0.0)[0]:
            return False
        answer = self._receive()
        if answer is None or answer[0] != "ready":
            self._give_up()
            return False
        self._ready = True
        return True

    def _receive(self) -> tuple[str, Any] | None:
        head = _read_exactly(self._answers_fd, _LENGTH.size)
        if head is None:
            return None
        body = _read_exactly(self._answers_fd, _LENGTH.unpack(head)[0])
        return None if body is None else pickle.loads(body)

    def _give_up(self) -> None:
        self._finalizer()
        self._proc = None
        self._in_child = 0


def _end(proc: subprocess.Popen[bytes]) -> None:
    """Close the child's pipes and reap it: it ends at the end of its requests, after the frame in hand;
    a child still importing (a match that never started) is killed."""
    for pipe in (proc.stdin, proc.stdout):
        try:
            if pipe is not None:
                pipe.close()
        except OSError:
            pass
    try:
        proc.wait(timeout=0.2)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def _widen_pipe(fd: int) -> None:
    try:
        import fcntl

        fcntl.fcntl(fd, fcntl.F_SETPIPE_SZ, _PIPE_BYTES)
    except (ImportError, AttributeError, OSError):
        pass  # a smaller pipe: the child waits for the match to read its answer


def _send(pipe: IO[bytes], obj: Any) -> None:
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    pipe.write(_LENGTH.pack(len(data)) + data)


def _read_exactly(fd: int, size: int) -> bytes | None:
    """``size`` bytes from a pipe (waits for them); None if it ends first."""
    chunks, left = [], size
    while left:
        chunk = os.read(fd, left)
        if not chunk:
            return None
        chunks.append(chunk)
        left -= len(chunk)
    return b"".join(chunks)


def serve() -> None:
    """The child: the perception config, then a frame's data and detections per shot, until the requests end."""
    import signal

    import cv2

    # Ctrl-C reaches the whole process group: the match decides what to do, and ends the child.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    cv2.setNumThreads(1)  # one core draws and reads; the match has the other
    answers = os.fdopen(os.dup(sys.stdout.fileno()), "wb", buffering=0)
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())  # a stray print goes to stderr, not into the answers
    requests = sys.stdin.buffer
    try:
        config = _receive_stream(requests)
        if config is None:
            return
        perception = PerceptionConsumer(config)
        _send(answers, ("ready", None))
        while (request := _receive_stream(requests)) is not None:
            t_ns, scene, noise = request
            try:
                shot = CameraShot(t_ns, scene, noise)
                data = shot.develop()
                _, emitted = perception.step(None, make_record(camera_image(t_ns, data)))
            except Exception:
                _send(answers, ("error", traceback.format_exc()))
                return
            _send(answers, ("ok", (data, emitted)))
    except BrokenPipeError:  # the match stopped reading (it ended): no one is left to answer
        os._exit(0)


def _receive_stream(pipe: IO[bytes]) -> Any | None:
    head = pipe.read(_LENGTH.size)
    if len(head) < _LENGTH.size:
        return None
    (size,) = _LENGTH.unpack(head)
    data = pipe.read(size)
    return pickle.loads(data) if len(data) == size else None
