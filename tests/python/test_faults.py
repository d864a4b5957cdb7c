"""Faults a run must survive (issue 23): kill -9 at random points of a test, checkpoint writes
included, never leaves a torn checkpoint, and `gbmpp resume` then gives the uninterrupted
result bit for bit."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from conftest import assert_same_result, small_rock

from gbmpp import cli
from gbmpp.genesis.specimen import make_specimen
from gbmpp.io import save_specimen
from gbmpp.protocols import read_checkpoint


@pytest.fixture(scope="module")
def specimen(tmp_path_factory):
    spec = make_specimen(small_rock(), width=0.015, height=0.03, seed=7)
    return save_specimen(spec, tmp_path_factory.mktemp("spec") / "specimen.h5")


def _start(argv: list[str]) -> subprocess.Popen[str]:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    return subprocess.Popen(
        [sys.executable, "-m", "gbmpp.cli", *argv],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )


def _wait_for(ckpt, proc: subprocess.Popen[str]) -> None:
    """Until `ckpt` exists (or the run ends)."""
    deadline = time.monotonic() + 120
    while not ckpt.exists() and proc.poll() is None:
        assert time.monotonic() < deadline, "no checkpoint appeared"
        time.sleep(0.01)


def _kill_after_a_checkpoint(proc: subprocess.Popen[str], ckpt, delay: float) -> bool:
    """Wait for `ckpt` to exist, then `delay` s more, then SIGKILL. False if the run ended first."""
    _wait_for(ckpt, proc)
    time.sleep(delay)
    killed = proc.poll() is None
    if killed:
        proc.send_signal(signal.SIGKILL)
    _, err = proc.communicate(timeout=120)  # closes the pipe
    assert killed or proc.returncode == 0, err
    return killed


def test_kill_9_at_random_points_then_resume_gives_the_uninterrupted_result(specimen, tmp_path):
    args = ["--specimen", str(specimen), "--quiet", "--strain-rate", "2", "--threads", "1"]
    whole = tmp_path / "whole"
    assert cli.main(["ucs", *args, "--out", str(whole)]) == 0
    cut = tmp_path / "cut"
    ckpt = cut / "checkpoint.h5"
    # checkpoints every 20 ms: most kills land during or just after a write
    every = ["--checkpoint-every", "0.02"]
    delays = np.random.default_rng(23).uniform(0.0, 0.5, 3)
    proc = _start(["ucs", *args, "--out", str(cut), *every])
    kills = int(_kill_after_a_checkpoint(proc, ckpt, float(delays[0])))
    for delay in delays[1:]:
        state = read_checkpoint(ckpt)  # whole after every kill: never torn
        assert state.test == "ucs" and len(state.load.history["step"]) > 0
        proc = _start(["resume", str(cut), "--quiet", *every])
        kills += int(_kill_after_a_checkpoint(proc, ckpt, float(delay)))
    assert kills >= 2  # the faults were injected (the runs last several seconds)
    if ckpt.exists():  # the last resumed run may have finished before its kill
        assert cli.main(["resume", str(cut), "--quiet", "--threads", "2"]) == 0
    assert_same_result(whole, cut)


WRITE_UNDER_A_FAULT = """
import os, resource, signal, sys
import numpy as np
from gbmpp.engine import read_h5, write_h5
path, fault = sys.argv[1], sys.argv[2]
write_h5(path, {"a/x": np.arange(10.0)}, {"k": "old"})
if fault == "full":  # every write to the temporary file fails with ENOSPC
    os.symlink("/dev/full", path + ".tmp")
else:  # a file size limit: the write fails part way through (EFBIG)
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (65536, 65536))
try:
    write_h5(path, {"a/x": np.arange(200_000.0)}, {"k": "new"})
except ValueError as err:
    print("refused:", err)
print("kept:", read_h5(path)[1]["k"], "tmp left:", os.path.lexists(path + ".tmp"))
"""


@pytest.mark.parametrize(
    ("fault", "reason"), [("full", "No space left on device"), ("limit", "File too large")]
)
def test_a_failed_write_is_a_clear_error_and_keeps_the_previous_file(fault, reason, tmp_path):
    """Run in a process of its own: HDF5 writing to the disk itself used to leave a half file
    open in the library and crash the process at exit."""
    if fault == "full" and not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    done = subprocess.run(
        [sys.executable, "-c", WRITE_UNDER_A_FAULT, str(tmp_path / "f.h5"), fault],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr  # no crash, at exit either
    assert f"refused: cannot write {tmp_path / 'f.h5.tmp'}" in done.stdout
    assert reason in done.stdout and "kept: old tmp left: False" in done.stdout


def test_a_full_disk_during_a_test_stops_it_and_the_checkpoint_resumes(specimen, tmp_path):
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    args = ["--specimen", str(specimen), "--quiet", "--strain-rate", "2", "--threads", "1"]
    whole = tmp_path / "whole"
    assert cli.main(["ucs", *args, "--out", str(whole)]) == 0
    cut = tmp_path / "cut"
    ckpt = cut / "checkpoint.h5"
    proc = _start(["ucs", *args, "--out", str(cut), "--checkpoint-every", "0.05"])
    _wait_for(ckpt, proc)
    os.symlink("/dev/full", cut / "checkpoint.h5.tmp")  # the disk is full from now on
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 1 and "No space left on device" in err, err
    assert "Traceback" not in err
    read_checkpoint(ckpt)  # the last good checkpoint is whole
    assert cli.main(["resume", str(cut), "--quiet"]) == 0  # space again: resume
    assert_same_result(whole, cut)
