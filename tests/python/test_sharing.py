"""Core sharing between gbmpp processes (gbmpp.engine.sharing): the fair share in closed form,
the registry's liveness rules and malformed entries, a simulation that follows it, a second real
process that sees this one, and a thread count changed between run calls that changes no
result."""

from __future__ import annotations

import os
import subprocess
import sys
import time

import numpy as np
import pytest
from conftest import make_box_packing

import gbmpp
from gbmpp.engine import sharing
from gbmpp.engine.sharing import CoreShare, Entry, fair_share, read_others


@pytest.fixture
def folder(tmp_path, monkeypatch):
    """A registry of this test's own; every refresh reads it (no once-a-second throttle)."""
    reg = tmp_path / "registry"
    monkeypatch.setenv("GBMPP_SHARE_DIR", str(reg))
    monkeypatch.setattr(sharing, "REFRESH_S", 0.0)
    return reg


@pytest.fixture
def live_pid():
    """The pid of a process that lives through the test (not this one, nor its parent: a
    container's pytest may be pid 1, with parent 0)."""
    p = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(120)"])
    yield p.pid
    p.kill()
    p.wait()


def register(folder, pid: int, text: str, age_s: float = 0.0) -> None:
    folder.mkdir(exist_ok=True)
    path = folder / str(pid)
    path.write_text(text)
    t = time.time() - age_s
    os.utime(path, (t, t))


def dead_pid() -> int:
    """The pid of a process that has exited (and been reaped)."""
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


def entry_text(folder) -> str:
    return (folder / str(os.getpid())).read_text()


def test_fair_share_in_closed_form():
    assert fair_share(10, [], 2) == 2  # alone: every core
    assert fair_share(10, [Entry(11, 2, True)], 2) == 1  # two default runs: one core each
    assert fair_share(11, [Entry(10, 1, True)], 2) == 1
    assert fair_share(10, [Entry(11, 1, False), Entry(12, 1, False)], 2) == 1  # never below 1
    assert fair_share(10, [Entry(11, 1, False)], 4) == 3  # a fixed run keeps its threads
    # 3 cores between two sharers: the spare one goes to the lower pid, so none is idle
    assert fair_share(10, [Entry(11, 1, True)], 3) == 2
    assert fair_share(11, [Entry(10, 2, True)], 3) == 1
    shares = [fair_share(p, [Entry(q, 1, True) for q in range(5) if q != p], 16) for p in range(5)]
    assert sum(shares) == 16 and max(shares) - min(shares) == 1


def test_registry_counts_live_fresh_entries_and_removes_dead_ones(folder, live_pid):
    gone = dead_pid()
    register(folder, live_pid, "2 shared")
    register(folder, gone, "2 shared")
    register(folder, os.getpid(), "2 shared")  # this process itself is not an "other"
    (folder / "notes.txt").write_text("not an entry")
    assert read_others(folder, os.getpid(), time.time()) == [Entry(live_pid, 2, True)]
    assert not (folder / str(gone)).exists()  # a dead process's entry is removed
    register(folder, live_pid, "1 fixed", age_s=2 * sharing.STALE_S)  # alive but silent
    assert read_others(folder, os.getpid(), time.time()) == []
    assert (folder / str(live_pid)).exists()  # a live one only stops counting


def test_malformed_entries_are_ignored_never_raised(folder, live_pid, monkeypatch):
    folder.mkdir()
    (folder / str(live_pid)).write_bytes(b"\xff\xfe 2 shared")  # not text
    for name, text in [
        ("\u00b2", "1 fixed"),  # a digit to str.isdigit, not to int()
        ("2147483648", "1 fixed"),  # beyond any pid: os.kill would overflow
        ("0", "1 fixed"),  # os.kill(0, 0) signals the process group
        ("0" + str(live_pid), "1 fixed"),  # the live pid again, spelt another way
    ]:
        (folder / name).write_text(text)
    assert read_others(folder, os.getpid(), time.time()) == []
    for text in ("\u00b2 shared", "-1 shared", "0 fixed", "2 sharing", ""):
        (folder / str(live_pid)).write_text(text)
        assert read_others(folder, os.getpid(), time.time()) == [], text
    register(folder, dead_pid(), "1 fixed")

    def refuse(self, missing_ok=False):
        raise PermissionError(13, "another user's entry", str(self))

    monkeypatch.setattr(type(folder), "unlink", refuse)
    assert read_others(folder, os.getpid(), time.time()) == []  # a dead entry it cannot remove
    share = CoreShare()
    share.refresh(1, True, force=True)
    share.leave()  # nor its own: no exception at exit


def test_no_registry_steps_as_if_alone(monkeypatch):
    monkeypatch.delenv("GBMPP_SHARE_DIR", raising=False)
    monkeypatch.setattr(sharing, "registry", lambda: None)
    monkeypatch.setattr(sharing, "machine_cores", lambda: 3)
    assert CoreShare().refresh(1, True, force=True) == 3
    assert gbmpp.Simulation(share_cores=True).num_threads == 3


def test_a_shared_simulation_follows_the_registry(folder, monkeypatch, live_pid):
    monkeypatch.setattr(sharing, "machine_cores", lambda: 4)
    sim = gbmpp.Simulation(share_cores=True)
    assert sim.shares_cores and sim.num_threads == 4  # alone
    register(folder, live_pid, "2 shared")  # a second default run starts
    sim.add_discs([[0.0, 0.0]], 1e-3, 2500.0)
    sim.set_linear(kn=1e6, ks=0.0, fric=0.0)
    sim.run(1)
    assert sim.num_threads == 2
    assert entry_text(folder) == "2 shared"  # its own heartbeat
    register(folder, live_pid, "3 fixed")  # ... which now holds 3 threads fixed
    sim.run(1)
    assert sim.num_threads == 1
    (folder / str(live_pid)).unlink()  # and ends
    sim.run(1)
    assert sim.num_threads == 4
    sim.num_threads = 3  # a count given is kept, whatever the registry says
    register(folder, live_pid, "2 shared")
    sim.run(1)
    assert not sim.shares_cores and sim.num_threads == 3
    assert entry_text(folder) == "3 fixed"


def test_a_fixed_and_a_shared_simulation_of_one_process_keep_their_counts(folder, monkeypatch):
    """Within one throttle period a fixed simulation's count must not leak into a shared one,
    nor the reverse: the entry changes, so it is written at once."""
    monkeypatch.setattr(sharing, "REFRESH_S", 3600.0)
    monkeypatch.setattr(sharing, "machine_cores", lambda: 4)
    share = CoreShare()
    assert share.refresh(8, False, force=True) == 8
    assert share.refresh(1, True) == 4 and entry_text(folder) == "4 shared"
    assert share.refresh(8, False) == 8 and entry_text(folder) == "8 fixed"
    assert share.refresh(2, False) == 2 and entry_text(folder) == "2 fixed"  # count changed


def test_a_second_process_sees_this_one_and_leaves_at_exit(folder):
    CoreShare().refresh(1, True, force=True)  # this process: a sharing run
    child = (
        "import gbmpp; s = gbmpp.Simulation(share_cores=True); "
        "import os; s.add_discs([[0.0, 0.0]], 1e-3, 2500.0); s.set_linear(kn=1e6, ks=0.0, "
        "fric=0.0); s.run(1); print(os.getpid(), s.num_threads)"
    )
    out = subprocess.run(
        [sys.executable, "-c", child], capture_output=True, text=True, check=True, env=os.environ
    )
    pid, threads = map(int, out.stdout.split())
    cores = sharing.machine_cores()
    assert threads == fair_share(pid, [Entry(os.getpid(), 1, True)], cores)
    assert sorted(os.listdir(folder)) == [str(os.getpid())]  # the child's entry went with it


def test_a_forked_child_writes_its_own_entry_at_once(folder, monkeypatch):
    """A pool worker forked from a process that refreshed a moment ago must not inherit its
    throttle (and so its entry): the pid is checked before the once-a-second rule."""
    monkeypatch.setattr(sharing, "REFRESH_S", 3600.0)
    share = CoreShare()
    share.refresh(1, False, force=True)
    parent = os.getpid()
    monkeypatch.setattr(sharing.os, "getpid", lambda: parent + 1)  # as seen in the child
    share.refresh(1, False)  # within the hour: only a new pid makes it write
    assert sorted(os.listdir(folder)) == sorted([str(parent), str(parent + 1)])
    share.leave()
    assert sorted(os.listdir(folder)) == [str(parent)]  # the child's leave() takes its own


def test_share_cores_with_a_count_is_refused():
    with pytest.raises(ValueError, match=r"num_threads = 2 with share_cores = True"):
        gbmpp.Simulation(num_threads=2, share_cores=True)


def test_a_count_changed_between_runs_changes_no_result():
    """The engine's chunks do not depend on the thread count, so a run whose count changes
    between calls steps exactly as a run on one thread (6,400 discs: 7 chunks of 1,024)."""
    if not gbmpp.has_openmp:
        pytest.skip("a build without OpenMP has one thread whatever the count")
    fixed = make_box_packing(nx=80, ny=80, threads=1)
    varied = make_box_packing(nx=80, ny=80, threads=2)
    for k in range(6):
        fixed.run(40)
        varied.num_threads = 1 + k % 2
        varied.run(40)
    np.testing.assert_array_equal(fixed.positions, varied.positions)
    np.testing.assert_array_equal(fixed.velocities, varied.velocities)
    assert len(fixed.contacts()["i"]) > 0 and np.abs(fixed.velocities).max() > 0
