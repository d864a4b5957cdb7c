"""How a long test is watched: periodic checkpoints and a stop request (SIGINT/SIGTERM in the
CLI) honoured between chunks, where the state is consistent."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

from gbmpp.engine.files import release_free_heap
from gbmpp.protocols.checkpoint import write_checkpoint
from gbmpp.protocols.state import TestState


class Interrupted(Exception):  # noqa: N818 (it is a request, not an error)
    """A stop was requested; a checkpoint was written first (when a path was given)."""

    def __init__(self, signum: int, checkpoint: Path | None, state: TestState) -> None:
        where = f"; checkpoint in {checkpoint}" if checkpoint else ""
        super().__init__(f"stopped by request (signal {signum}){where}")
        self.signum = signum
        self.checkpoint = checkpoint
        self.state = state  # for the partial results


@dataclass
class Control:
    """Checkpoints every `every_s` wall seconds (and every `every_chunks` chunks, if set) to
    `checkpoint`; `request_stop(signum)` (from a signal handler) makes the test write one and
    raise Interrupted at the next chunk boundary. `stop_after_chunks` requests the stop itself
    (for tests of the resume path)."""

    checkpoint: Path | None = None
    every_s: float = 600.0
    every_chunks: int | None = None
    stop_after_chunks: int | None = None
    stop_signal: int = 0
    chunks: int = 0
    written: int = 0
    _last: float = field(default_factory=time.monotonic, repr=False)

    def request_stop(self, signum: int) -> None:
        self.stop_signal = signum

    def poll(self, state: TestState) -> None:
        """Called between chunks, where the state is consistent."""
        self.chunks += 1
        if self.stop_after_chunks is not None and self.chunks > self.stop_after_chunks:
            self.stop_signal = self.stop_signal or 15
        due = time.monotonic() - self._last >= self.every_s or (
            self.every_chunks is not None and self.chunks % self.every_chunks == 0
        )
        if self.checkpoint is not None and (due or self.stop_signal):
            write_checkpoint(self.checkpoint, state)
            release_free_heap()  # its buffers, freed now, would stay in the heap
            self.written += 1
            self._last = time.monotonic()
        if self.stop_signal:
            raise Interrupted(self.stop_signal, self.checkpoint, state)
