"""Sharing the cores between gbmpp processes on one machine (issue 20, "two runs at once crawl").

Every process that steps a simulation keeps a small file in a registry folder: its pid, the
OpenMP threads it steps with now, and whether it shares (picks its count from what the others
leave) or was given a fixed count. The file's modification time is its heartbeat. A sharing
process reads the registry again at most once a second, between ``Simulation.run`` calls, and
takes

    share = max(1, (cores - threads of the fixed processes) // sharing processes),

the remainder going one core each to the sharing processes of lowest pid. So a run alone takes
every core; two default runs take half each (one each on 2 cores), and no OpenMP thread then
waits for another on a busy core (libgomp's spinning waits are what made two all-core runs
crawl: bench/RESULTS.md, "OpenMP wait policy"). The results do not depend on the count (the
engine's determinism), so a count that changes during a run changes no result.

Limits, by design: only gbmpp processes of this user on this machine are seen (other programs'
load is not); every entry counts against this process's cores, whatever cores the other process
is pinned to (two jobs in disjoint cpusets halve for nothing: give them ``--threads``); a process
counts while its heartbeat is younger than ``STALE_S`` and its pid lives, so one idle for longer,
or inside a single ``run`` call of more than ``STALE_S``, stops counting. The registry is
``$GBMPP_SHARE_DIR``, else ``<tmp>/gbmpp-runs-<uid>``. Where it cannot be read or written, or an
entry is malformed, that entry or the registry is ignored and the process steps as if alone:
nothing here may stop a run. Without ``os.getuid`` (not POSIX) there is no registry.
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
MAX_PID = 2**31 - 1  # pids are positive C ints: a larger "pid" is not an entry


def registry() -> Path | None:
    """The registry folder (not created here); None where there is none (module docstring)."""
    env = os.environ.get("GBMPP_SHARE_DIR")
    if env:
        return Path(env)
    if not hasattr(os, "getuid"):  # not POSIX: os.kill(pid, 0) would not be a liveness probe
        return None
    try:
        return Path(tempfile.gettempdir()) / f"gbmpp-runs-{os.getuid()}"
    except OSError:  # no usable temporary directory
        return None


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


def _pid(name: str) -> int:
    """The pid an entry's file name is, or 0 where it is none (a temporary file, '012', '0')."""
    if not (name.isascii() and name.isdigit()) or str(int(name)) != name:
        return 0
    pid = int(name)
    return pid if 0 < pid <= MAX_PID else 0


def _entry(path: Path, pid: int, now: float) -> Entry | None:
    """The entry in `path`, or None where it is stale, malformed or unreadable; a dead
    process's file is removed where this process may."""
    try:
        age = now - path.stat().st_mtime
        text = path.read_bytes()[:64].decode("ascii", errors="replace")
        if not _alive(pid):
            path.unlink(missing_ok=True)
            return None
    except OSError:  # removed meanwhile, or another user's
        return None
    threads_text, _, mode = text.partition(" ")
    if age > STALE_S or not (threads_text.isascii() and threads_text.isdigit()):
        return None
    threads = int(threads_text)
    if not 0 < threads <= MAX_PID or mode.strip() not in ("shared", "fixed"):
        return None
    return Entry(pid, threads, mode.strip() == "shared")


def read_others(folder: Path, me: int, now: float) -> list[Entry]:
    """The live registered processes other than `me` (wall-clock `now`, s); the files of dead
    processes are removed. Never raises: a registry it cannot list is empty."""
    try:
        names = os.listdir(folder)
    except OSError:
        return []
    out = []
    for name in names:
        pid = _pid(name)
        if pid and pid != me:
            entry = _entry(folder / name, pid, now)
            if entry is not None:
                out.append(entry)
    return out


class CoreShare:
    """This process's entry in the registry, kept by the simulations it steps (one per process:
    the module-level ``PROCESS_SHARE``)."""

    def __init__(self, folder: Path | None = None) -> None:
        self.folder = folder
        self._reset()

    def _reset(self) -> None:
        self.pid = os.getpid()  # a forked child starts its own entry (_reset again)
        self.last = -float("inf")  # time.monotonic() of the last registry write
        self.share = 0  # the fair share last computed (0: none yet)
        self.entry: tuple[int, bool] | None = None  # (threads, sharing) last written
        self.registered = False  # leave() is registered to run at exit
        self.written: set[Path] = set()  # the registries this process has an entry in

    def refresh(self, threads: int, sharing: bool, force: bool = False) -> int:
        """Heartbeat with `threads` (fixed) or, `sharing`, the fair share; returns the count to
        step with. Reads and writes the registry at most every ``REFRESH_S`` unless `force` or
        the entry would change (a fixed count changed, or a fixed and a shared simulation of one
        process take turns)."""
        if os.getpid() != self.pid:
            self._reset()
        now = time.monotonic()
        recent = now - self.last < REFRESH_S
        if not force and recent:
            if sharing and self.share and self.entry == (self.share, True):
                return self.share
            if not sharing and self.entry == (threads, False):
                return threads
        self.last = now
        folder = self.folder or registry()
        if sharing:
            others = read_others(folder, self.pid, time.time()) if folder else []
            self.share = threads = fair_share(self.pid, others, machine_cores())
        self.entry = (threads, sharing)
        if folder is not None and self._write(folder, self.pid, threads, sharing):
            self.written.add(folder)
            if not self.registered:
                atexit.register(self.leave)
                self.registered = True
        return threads

    def leave(self) -> None:
        """Remove this process's entries (at exit; never raises)."""
        for folder in self.written:
            try:
                (folder / str(os.getpid())).unlink(missing_ok=True)
            except OSError:
                pass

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
