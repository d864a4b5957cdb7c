"""Checkpoint and restart (issue 7): a saved specimen reloads to the same engine state; a test
stopped mid-run and resumed from its checkpoint ends with exactly the arrays of an
uninterrupted run, for 1 or 2 threads; damaged files give a clear error."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
from conftest import assert_same_result, small_rock

from gbmpp.engine import Simulation
from gbmpp.genesis.specimen import make_specimen
from gbmpp.io.specimen_file import load_specimen, save_specimen
from gbmpp.protocols import (
    Control,
    Interrupted,
    biaxial,
    loading,
    read_checkpoint,
    resume,
    ucs,
    write_checkpoint,
)
from gbmpp.protocols.ucs import start_ucs

FAST = {"strain_rate": 4.0, "max_strain": 0.003, "chunk": 100, "ramp_steps": 500}


@pytest.fixture(scope="module")
def specimen_file(tmp_path_factory):
    spec = make_specimen(small_rock(), width=0.015, height=0.03, seed=3)
    return save_specimen(spec, tmp_path_factory.mktemp("spec") / "specimen.h5"), spec


def _quiet(fn, *args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # quasi-static notes: not what is tested here
        return fn(*args, **kw)


def _same_summary(a: dict, b: dict) -> bool:
    """Equal summaries but for the wall time, NaN equal to NaN (a threshold a short test does
    not reach): compared as their JSON text, which writes every float exactly."""
    drop = {"wall_time_s", "run"}  # the run record: versions, argv, threads, time
    text = [
        json.dumps({k: v for k, v in s.items() if k not in drop}, sort_keys=True) for s in (a, b)
    ]
    return text[0] == text[1]


def _engine_arrays(sim) -> dict[str, np.ndarray]:
    b, j, c = sim.bonds(), sim.joints(), sim.cracks()
    return {
        "pos": np.array(sim.positions),
        "vel": np.array(sim.velocities),
        "spin": np.array(sim.spins),
        "rot": np.array(sim.rotations),
        "force": np.array(sim.forces),
        "moment": np.array(sim.moments),
        **{f"bond_{k}": np.array(v) for k, v in b.items()},
        **{f"joint_{k}": np.array(v) for k, v in j.items()},
        **{f"crack_{k}": np.array(v) for k, v in c.items()},
        "walls": np.array(sim.wall_forces()),
    }


def _assert_same(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> None:
    assert a.keys() == b.keys()
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


def test_specimen_round_trip(specimen_file):
    path, spec = specimen_file
    back = load_specimen(path)
    assert back.summary() == spec.summary()
    assert back.n_grains == spec.n_grains and back.grains.edges.keys() == spec.grains.edges.keys()
    for p, q in zip(back.grains.polygons, spec.grains.polygons, strict=True):
        np.testing.assert_array_equal(p, q)
    _assert_same(_engine_arrays(back.sim), _engine_arrays(spec.sim))
    assert back.rock == spec.rock
    # the same steps on both give the same state, bit for bit
    spec2 = load_specimen(path)
    spec2.sim.run(300)
    back.sim.run(150)
    mid = back.sim.step
    write_checkpoint_state = path.with_name("mid.h5")
    back.sim.save_checkpoint(write_checkpoint_state, {}, {"format": "x"})
    again = Simulation()
    again.load_checkpoint(write_checkpoint_state)
    assert again.step == mid
    again.run(150)
    _assert_same(_engine_arrays(again), _engine_arrays(spec2.sim))


@pytest.mark.parametrize("threads", [1, 2])
def test_interrupted_ucs_resumes_to_the_same_result(specimen_file, tmp_path, threads):
    path, _ = specimen_file
    whole = _quiet(ucs, load_specimen(path, threads=1), **FAST)
    ckpt = tmp_path / "checkpoint.h5"
    control = Control(checkpoint=ckpt, every_s=1e9, every_chunks=3, stop_after_chunks=7)
    with pytest.raises(Interrupted) as stop:
        _quiet(ucs, load_specimen(path, threads=threads), control=control, **FAST)
    assert stop.value.checkpoint == ckpt and control.written == 3  # chunks 3, 6 and the stop
    state = read_checkpoint(ckpt, threads=threads)
    assert state.test == "ucs" and len(state.load.history["step"]) == 8  # first sample + 7
    rest = _quiet(resume, state)
    for k in whole.history:
        np.testing.assert_array_equal(rest.history[k], whole.history[k], err_msg=k)
    for k in whole.cracks:
        np.testing.assert_array_equal(rest.cracks[k], whole.cracks[k], err_msg=k)
    assert len(whole.cracks["step"]) > 0, "the run must crack to test the crack log"
    assert len(whole.history["step"]) > 16, "the resumed part must be longer than the first"
    _assert_same(_engine_arrays(rest.specimen.sim), _engine_arrays(whole.specimen.sim))
    assert _same_summary(rest.summary, whole.summary)
    assert len(rest.snapshots) == len(whole.snapshots)


@pytest.mark.parametrize("threads", [1, 2])
def test_a_density_scaled_ucs_resumes_to_the_same_result(
    specimen_file, tmp_path, monkeypatch, threads
):
    # the rescaling rule reads only the state, so a resumed test rescales where the whole one did
    path, _ = specimen_file
    rescalings: list[int] = []
    real = loading.rescale_if_spread

    def counted(sim):
        record = real(sim)
        if record is not None:
            rescalings.append(sim.step)
        return record

    monkeypatch.setattr(loading, "rescale_if_spread", counted)
    args = {**FAST, "density_scaling": True}
    whole = _quiet(ucs, load_specimen(path, threads=1), **args)
    done = list(rescalings)
    assert done, "the test must rescale during loading for this to test the rule"
    ckpt = tmp_path / "checkpoint.h5"
    control = Control(checkpoint=ckpt, every_s=1e9, every_chunks=3, stop_after_chunks=7)
    rescalings.clear()
    with pytest.raises(Interrupted):
        _quiet(ucs, load_specimen(path, threads=threads), control=control, **args)
    before_stop = len(rescalings)
    rest = _quiet(resume, read_checkpoint(ckpt, threads=threads))
    assert rescalings == done
    assert len(done) > before_stop, "a rescaling must fall in the resumed part"
    for k in whole.history:
        np.testing.assert_array_equal(rest.history[k], whole.history[k], err_msg=k)
    _assert_same(_engine_arrays(rest.specimen.sim), _engine_arrays(whole.specimen.sim))
    np.testing.assert_array_equal(rest.specimen.sim.densities, whole.specimen.sim.densities)


def test_biaxial_interrupted_in_consolidation_resumes(specimen_file, tmp_path):
    path, _ = specimen_file
    kw = FAST | {"max_strain": 0.002}
    whole = _quiet(biaxial, load_specimen(path), 5e6, **kw)
    ckpt = tmp_path / "checkpoint.h5"
    with pytest.raises(Interrupted):
        _quiet(biaxial, load_specimen(path), 5e6, control=Control(ckpt, stop_after_chunks=2), **kw)
    state = read_checkpoint(ckpt)
    assert state.stage == "consolidation" and state.stage_data["chunk"] == 2
    rest = _quiet(resume, state)
    for k in whole.history:
        np.testing.assert_array_equal(rest.history[k], whole.history[k], err_msg=k)


def test_checkpoint_write_is_atomic_and_damage_is_reported(specimen_file, tmp_path):
    path, _ = specimen_file
    spec = load_specimen(path)
    state = start_ucs(spec, **{k: v for k, v in FAST.items()}, stop_fraction=0.8, snapshots=())
    ckpt = write_checkpoint(tmp_path / "c.h5", state)
    good = ckpt.read_bytes()
    # a failed write (a dataset the engine refuses) leaves the previous file as it was
    with pytest.raises(ValueError, match="engine/"):
        spec.sim.save_checkpoint(ckpt, {"engine/x": np.zeros(1)}, {})
    assert ckpt.read_bytes() == good
    assert read_checkpoint(ckpt).load.height0 == state.load.height0
    truncated = tmp_path / "truncated.h5"
    truncated.write_bytes(good[: len(good) // 2])
    with pytest.raises(ValueError, match="truncated.h5"):
        read_checkpoint(truncated)
    garbage = tmp_path / "garbage.h5"
    garbage.write_bytes(np.random.default_rng(0).bytes(4096))
    with pytest.raises(ValueError, match="garbage.h5"):
        read_checkpoint(garbage)
    with pytest.raises(ValueError, match="expected 'gbmpp checkpoint 1'"):
        read_checkpoint(path)  # a specimen file is not a test checkpoint
    with pytest.raises(ValueError, match="no such file"):
        read_checkpoint(tmp_path / "missing.h5")


def test_cli_sigterm_then_resume_gives_the_uninterrupted_result(specimen_file, tmp_path, capsys):
    import json
    import os
    import signal
    import subprocess
    import sys
    import time

    from gbmpp import cli

    spec_path, _ = specimen_file
    args = ["--specimen", str(spec_path), "--quiet", "--strain-rate", "1", "--threads", "1"]
    whole = tmp_path / "whole"
    assert cli.main(["ucs", *args, "--out", str(whole)]) == 0
    assert not (whole / "checkpoint.h5").exists()  # a finished test leaves no checkpoint

    cut = tmp_path / "cut"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "gbmpp.cli",
            "ucs",
            *args,
            "--out",
            str(cut),
            "--checkpoint-every",
            "0.2",
        ],
        env=env,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 120
    while not (cut / "checkpoint.h5").exists() and proc.poll() is None:
        assert time.monotonic() < deadline, "no checkpoint appeared"
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 128 + signal.SIGTERM, err
    assert "gbmpp resume" in err and "Traceback" not in err
    partial = json.loads((cut / "summary.json").read_text())
    assert partial["stop"] == "interrupted"

    assert cli.main(["resume", str(cut), "--quiet", "--threads", "2"]) == 0
    assert "ucs: peak" in capsys.readouterr().out
    assert_same_result(whole, cut)
    assert not (cut / "checkpoint.h5").exists()
    assert cli.main(["resume", str(cut)]) == 1  # nothing left to resume: one clear line
    assert "no such file" in capsys.readouterr().err


def test_same_seed_same_specimen_and_result_for_1_and_2_threads():
    runs = []
    for threads in (1, 2):
        spec = make_specimen(small_rock(), width=0.015, height=0.03, seed=4, threads=threads)
        res = _quiet(ucs, spec, **FAST)
        runs.append((spec, res))
    (a, ra), (b, rb) = runs
    assert a.summary() == b.summary()
    _assert_same(_engine_arrays(a.sim), _engine_arrays(b.sim))
    for k in ra.history:
        np.testing.assert_array_equal(ra.history[k], rb.history[k], err_msg=k)
    assert _same_summary(ra.summary, rb.summary)


def test_stop_in_the_first_chunks_keeps_partial_results(specimen_file, tmp_path):
    from gbmpp.protocols import partial_result

    path, _ = specimen_file
    for run in (
        lambda c: biaxial(load_specimen(path), 5e6, control=c, **FAST),  # consolidating
        lambda c: ucs(load_specimen(path), control=c, **FAST),
    ):  # 2 samples
        with pytest.raises(Interrupted) as stop:
            _quiet(run, Control(stop_after_chunks=1))
        res = partial_result(stop.value.state)
        assert res.summary["stop"] == "interrupted" and "too short" in res.warnings[0]
        res.save(tmp_path / stop.value.state.test, report=False)
        assert (tmp_path / stop.value.state.test / "summary.json").exists()
