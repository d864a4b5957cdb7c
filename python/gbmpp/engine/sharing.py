"""Sharing the cores between gbmpp processes on one machine (issue 20, "two runs at once crawl").

Every process that steps a simulation keeps a small file in a registry folder: its pid, the
OpenMP threads it steps with now, and whether it shares (picks its count from what the others
leave) or was given a fixed count. The file's modification time is its heartbeat. A sharing
process reads the registry again at most once a second, between ``Simulation.run`` calls, and
takes

    share = max(1, (cores - threads of the fixed processes) // sharing processes),

the remainder going one core each to the sharing processes of lowest pid. So a run alone takes
every core; two default runs take one core each, and no OpenMP thread then waits for another on
a busy core (libgomp's spinning waits are what made two all-core runs crawl: bench/RESULTS.md,
"OpenMP wait policy"). The results do not depend on the count (the engine's determinism), so a
count that changes during a run changes no result.

Limits, by design: only gbmpp processes of this user on this machine are seen (other programs'
load is not); a process counts while its heartbeat is younger than ``STALE_S`` and its pid lives,
so one idle for longer, or inside a single ``run`` call of more than ``STALE_S``, stops counting.
The registry is ``$GBMPP_SHARE_DIR``, else ``<tmp>/gbmpp-runs-<uid>``; where it cannot be
written, a process steps as if alone.
"""

from __future__ import annotations

import atexit
import os
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

REFRESH_S = 1.0  # at most one registry read and heartbeat a second: negligible beside a step
STALE_S = 30.0  # a heartbeat older than this no longer counts


def registry() -> Path:
    """The registry folder (not created here)."""
    env = os.environ.get("GBMPP_SHARE_DIR")
    if env:
        return Path(env)
    return Path(tempfile.gettempdir()) / f"gbmpp-runs-{os.getuid()}"


def machine_cores() -> int:
    """The cores this process may run on (its affinity mask, where the platform has one)."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


@dataclass(frozen=True)
class Entry:
    """One registered process: `threads` it steps with now; `sharing`: picks its own count."""

    pid: int
    threads: int
    sharing: bool


def fair_share(me: int, others: list[Entry], cores: int) -> int:
    """The thread count for sharing process `me` (a pid) beside `others` on `cores` cores."""
    free = cores - sum(e.threads for e in others if not e.sharing)
    sharers = sorted([me, *(e.pid for e in others if e.sharing)])
    base, extra = divmod(max(free, 0), len(sharers))
    return max(1, base + (1 if sharers.index(me) < extra else 0))


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process with a recycled pid: it lives
        return True
    return True


def read_others(folder: Path, me: int, now: float) -> list[Entry]:
    """The live registered processes other than `me` (wall-clock `now`, s); the files of dead
    processes are removed."""
    out: list[Entry] = []
    try:
        names = os.listdir(folder)
    except OSError:
        return out
    for name in names:
        if not name.isdigit() or int(name) == me:
            continue
        path = folder / name
        try:
            age = now - path.stat().st_mtime
            threads_text, _, mode = path.read_text().partition(" ")
        except OSError:
            continue  # removed meanwhile
        pid = int(name)
        if not _alive(pid):
            path.unlink(missing_ok=True)
            continue
        if age > STALE_S or not threads_text.isdigit():
            continue
        out.append(Entry(pid, int(threads_text), mode.strip() == "shared"))
    return out


class CoreShare:
    """This process's entry in the registry, kept by the simulations it steps (one per process:
    the module-level ``PROCESS_SHARE``)."""

    def __init__(self, folder: Path | None = None) -> None:
        self.folder = folder
        self._reset()

    def _reset(self) -> None:
        self.pid = os.getpid()  # a forked child starts its own entry (_reset again)
        self.last = -float("inf")  # time.monotonic() of the last refresh
        self.threads = 0  # the count this process last chose (0: none yet)
        self.registered = False  # leave() is registered to run at exit
        self.written: set[Path] = set()  # the registries this process has an entry in

    def refresh(self, threads: int, sharing: bool, force: bool = False) -> int:
        """Heartbeat with `threads` (fixed) or, `sharing`, the fair share; returns the count to
        step with. Reads and writes the registry at most every ``REFRESH_S`` unless `force`."""
        if os.getpid() != self.pid:
            self._reset()
        now = time.monotonic()
        if not force and now - self.last < REFRESH_S and self.threads:
            return self.threads if sharing else threads
        self.last = now
        folder = self.folder or registry()
        me = self.pid
        chosen = threads
        if sharing:
            chosen = fair_share(me, read_others(folder, me, time.time()), machine_cores())
        self.threads = chosen
        if self._write(folder, me, chosen, sharing):
            self.written.add(folder)
            if not self.registered:
                atexit.register(self.leave)
                self.registered = True
        return chosen

    def leave(self) -> None:
        """Remove this process's entries (at exit)."""
        for folder in self.written:
            (folder / str(os.getpid())).unlink(missing_ok=True)

    @staticmethod
    def _write(folder: Path, me: int, threads: int, sharing: bool) -> bool:
        try:
            folder.mkdir(mode=0o700, exist_ok=True)
            tmp = folder / f".{me}.tmp"
            tmp.write_text(f"{threads} {'shared' if sharing else 'fixed'}")
            os.replace(tmp, folder / str(me))  # readers see the old entry or the new, never half
        except OSError:
            return False  # an unwritable registry: step as if alone (the module docstring)
        return True


PROCESS_SHARE = CoreShare()  # this process's entry, shared by all its simulations
