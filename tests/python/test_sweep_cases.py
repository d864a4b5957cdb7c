"""Sweep files' parameter-study cases ([cases.scale]), the disc tests' vessel, the grain
method, and a killed sweep's workers."""

from __future__ import annotations

import dataclasses
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from test_sweep import tiny_rock

from gbmpp import make_specimen
from gbmpp.studies import resume
from gbmpp.studies.study import sweep_from_dict
from gbmpp.studies.sweep import Task, run_task


def test_scale_cases_multiply_each_minerals_own_value():
    """[cases.scale] multiplies the named micro-parameters, each mineral's bond its own (the
    contrast between the minerals stays), after any [cases.set]; the factors label the row."""
    scale = {"bond": {"pb_emod": 16.0}, "joint": {"sj_kn": 0.5, "sj_ks": 0.5}}
    cases = [{"name": "base"}, {"name": "g16", "scale": scale}]
    cases.append({"name": "set-then-scale", "set": {"joint": {"sj_kn": 1e13}}, "scale": scale})
    spec = sweep_from_dict({"cases": cases})
    base, scaled, both = (c.rock for c in spec.cases)
    for m0, m1 in zip(base.minerals, scaled.minerals, strict=True):
        assert m1.bond.pb_emod == 16.0 * m0.bond.pb_emod  # the same product on both sides
        assert dataclasses.replace(m1.bond, pb_emod=m0.bond.pb_emod) == m0.bond
    assert (scaled.joint.sj_kn, scaled.joint.sj_ks) == (
        0.5 * base.joint.sj_kn,
        0.5 * base.joint.sj_ks,
    )
    assert both.joint.sj_kn == 0.5e13
    assert spec.cases[1].labels["scale.bond.pb_emod"] == 16.0
    assert spec.cases[1].labels["scale.joint.sj_ks"] == 0.5


@pytest.mark.parametrize(
    ("scale", "match"),
    [
        ({"bond": {"pb_emod": 0.0}}, r"scale.bond.pb_emod = 0.0 is not allowed"),
        ({"bond": {"pb_emod": float("nan")}}, r"scale.bond.pb_emod = nan is not allowed"),
        ({"joint": {"bonded": 2.0}}, r"scale.joint.bonded: the rock's \[joint\] has no number"),
        ({"joint": {"sj_kx": 2.0}}, r"scale.joint.sj_kx: the rock's \[joint\] has no number"),
        ({"porosity": 2.0}, r"scale: unknown key\(s\) \['porosity'\]"),
        ({"bond": 2.0}, r"scale.bond must be a table, got float"),
        ({"contact": {"fric": -1.0}}, r"scale.contact.fric = -1.0 is not allowed"),
        ({"joint": {"sj_ten": True}}, r"scale.joint.sj_ten = True is not allowed"),
    ],
)
def test_bad_scale_cases(scale, match):
    with pytest.raises(ValueError, match=match):
        sweep_from_dict({"cases": [{"name": "a", "scale": scale}]}, "s.toml")


def test_a_disc_vessel_reaches_the_disc_tests_alone_and_keeps_the_box_keys(monkeypatch):
    """[specimen] disc_vessel = "polygon": the Brazilian tasks carry it (and a column saying
    so), the UCS tasks keep the box; a box task's resume key is the one it had before the
    field existed (a study that spans the change resumes)."""
    data = {"seeds": [1], "tests": ["ucs", "brazilian"], "specimen": {"disc_vessel": "polygon"}}
    ucs, disc = sweep_from_dict(data).tasks()
    assert (ucs.disc_vessel, disc.disc_vessel) == ("box", "polygon")
    assert "disc_vessel" not in ucs.labels and disc.labels["disc_vessel"] == "polygon"
    # a box task's key, pinned as gbmpp computed it before disc_vessel existed (at defa7cc)
    monkeypatch.setattr(resume, "__version__", "pinned")
    old = Task("c/ucs/1", {"name": "r", "porosity": 0.16}, "ucs", 1, {"width": 0.05})
    old = dataclasses.replace(old, params={"strain_rate": 2.0}, labels={"case": "c"}, grain_seed=7)
    assert resume.task_key(old) == "d5e53ed71e9630d9165f6c14"
    assert resume.task_key(disc) != resume.task_key(dataclasses.replace(disc, disc_vessel="box"))
    with pytest.raises(ValueError, match=r"specimen.disc_vessel = 'circle' is not allowed"):
        sweep_from_dict({"specimen": {"disc_vessel": "circle"}}, "s.toml")
    with pytest.raises(ValueError, match=r"disc_vessel = 'round' is not allowed"):
        dataclasses.replace(disc, disc_vessel="round")


def test_a_polygon_vessel_task_builds_the_polygon_specimen():
    rock = tiny_rock()
    size = {"diameter": 0.02}
    task = Task("p", rock.to_dict(), "brazilian", 3, size, {}, {}, None, "polygon")
    row = run_task(task)
    spec = make_specimen(rock, shape="disc", diameter=0.02, seed=3, vessel="polygon")
    assert row["status"] == "ok" and row["n_particles"] == spec.n_particles
    box = make_specimen(rock, shape="disc", diameter=0.02, seed=3)
    assert row["n_particles"] != box.n_particles  # it is another packing


def test_a_grain_method_reaches_every_task_and_keeps_the_voids_keys():
    """[specimen] grains = "laguerre": every task carries it (and a column saying so); a voids
    task's key is the one it had before the field existed (the pinned key above holds)."""
    data = {"seeds": [1], "tests": ["ucs", "brazilian"], "specimen": {"grains": "laguerre"}}
    tasks = sweep_from_dict(data).tasks()
    assert [t.grain_method for t in tasks] == ["laguerre", "laguerre"]
    assert all(t.labels["grains"] == "laguerre" for t in tasks)
    voids = dataclasses.replace(tasks[0], grain_method="voids")
    assert resume.task_key(tasks[0]) != resume.task_key(voids)
    plain = sweep_from_dict({"seeds": [1]}).tasks()[0]
    assert plain.grain_method == "voids" and "grains" not in plain.labels
    with pytest.raises(ValueError, match=r"specimen.grains = 'hexagons' is not allowed"):
        sweep_from_dict({"specimen": {"grains": "hexagons"}}, "s.toml")
    with pytest.raises(ValueError, match=r"grain_method = 'squares' is not allowed"):
        dataclasses.replace(voids, grain_method="squares")


def test_a_laguerre_task_builds_the_laguerre_specimen():
    rock = tiny_rock()
    size = {"width": 0.015, "height": 0.03}
    task = Task("l", rock.to_dict(), "ucs", 4, size, {}, {}, None, "box", "laguerre")
    row = run_task(task)
    lag = make_specimen(rock, width=0.015, height=0.03, seed=4, grain_method="laguerre")
    voids = make_specimen(rock, width=0.015, height=0.03, seed=4)
    assert row["status"] == "ok" and row["n_grains"] == lag.n_grains
    assert row["n_joints"] == lag.n_joints != voids.n_joints  # other grains, other boundaries


_PID_DIR = "GBMPP_TEST_PID_DIR"


def report_and_sleep(task, cache, threads):
    """A runner that leaves its pid in $GBMPP_TEST_PID_DIR and never finishes on its own."""
    (Path(os.environ[_PID_DIR]) / f"{os.getpid()}.pid").write_text(task.name)
    time.sleep(600)


def _alive(pid: int) -> bool:
    """The process runs (a zombie, dead but not reaped by its new parent, is not alive)."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except (FileNotFoundError, ProcessLookupError):
        return False


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux's /proc")
def test_workers_exit_when_the_sweep_is_killed(tmp_path):
    """SIGKILL (or SIGTERM) of the sweep runs no clean-up: its pool workers must notice on
    their own and exit, not hold the cores for tasks nobody will read."""
    script = (
        "import sys; sys.path.insert(0, sys.argv[1])\n"
        "from test_sweep import _tasks\n"
        "from test_sweep_cases import report_and_sleep\n"
        "from gbmpp.studies.sweep import run_local\n"
        "run_local(_tasks()[:2], workers=2, retries=0, runner=report_and_sleep)\n"
    )
    env = os.environ | {_PID_DIR: str(tmp_path)}
    sweep = subprocess.Popen([sys.executable, "-c", script, str(Path(__file__).parent)], env=env)
    try:
        deadline = time.monotonic() + 120  # two spawned workers importing gbmpp on busy cores
        while len(list(tmp_path.glob("*.pid"))) < 2 and time.monotonic() < deadline:
            time.sleep(0.2)
        pids = [int(p.stem) for p in tmp_path.glob("*.pid")]
        assert len(pids) == 2 and all(_alive(p) for p in pids)
    finally:
        sweep.kill()
        sweep.wait()
    deadline = time.monotonic() + 30  # they poll every second
    while any(_alive(p) for p in pids) and time.monotonic() < deadline:
        time.sleep(0.2)
    left = [p for p in pids if _alive(p)]
    for p in left:  # a failing run must not leave them sleeping on the cores
        os.kill(p, signal.SIGKILL)
    assert not left
