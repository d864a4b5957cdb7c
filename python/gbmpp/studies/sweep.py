"""Many specimens, one table: a sweep runs lab tests on a list of (rock, seed, test) tasks in a
local process pool or on a Dask distributed cluster and gathers one row per task.

Each task is one specimen: genesis (through the shared packing cache) and one test, in a worker.
A task that raises is tried again up to ``retries`` times; one that still fails gets a row with
``status = "failed"`` and the error, so a table always has a row for every task, in task order.
Results do not depend on where a task ran: a task draws nothing from its worker.

A finished row also carries the test's sampled history under ``HISTORY`` (column → (n,) array,
the protocol's units); the table leaves it out and `write_histories` files it, so a threshold
can be picked again later without re-running the specimen.
"""

from __future__ import annotations

import concurrent.futures as cf
import math
import multiprocessing
import os
import threading
import time
import traceback
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gbmpp.analysis import THRESHOLD_STRESSES
from gbmpp.engine import CRACK_COUNTS, CrackFamily, CrackMode
from gbmpp.genesis import DEFAULT_DIAMETER, DEFAULT_HEIGHT, DEFAULT_WIDTH, make_specimen
from gbmpp.genesis.grains import METHODS
from gbmpp.genesis.specimen import VESSELS
from gbmpp.protocols import NAMES, protocol
from gbmpp.rocks import Rock
from gbmpp.studies.tables import HISTORY

try:  # optional: gbmpp[cluster]
    import distributed
except ImportError:  # pragma: no cover - the test extras install it
    distributed = None  # type: ignore[assignment]

TESTS = NAMES


@dataclass(frozen=True)
class Task:
    """One specimen and one test. ``rock`` is a Rock.to_dict() table (a task must pickle and
    travel to a Dask worker); ``size`` holds width/height (m) or diameter (m); ``params`` the
    protocol's keyword arguments; ``labels`` extra columns copied into the row (e.g. the level)."""

    name: str
    rock: Mapping[str, Any]
    test: str
    seed: int
    size: Mapping[str, float] = field(default_factory=dict)
    params: Mapping[str, Any] = field(default_factory=dict)
    labels: Mapping[str, Any] = field(default_factory=dict)
    grain_seed: int | None = None  # make_specimen's grain_seed (None: drawn from the seed)
    disc_vessel: str = "box"  # make_specimen's vessel for a disc test (VESSELS)
    grain_method: str = "voids"  # make_specimen's grain_method (METHODS)

    def __post_init__(self) -> None:
        if self.test not in TESTS:
            raise ValueError(f"test = {self.test!r} is not allowed: use one of {TESTS}")
        for name, value, allowed in (
            ("disc_vessel", self.disc_vessel, VESSELS),
            ("grain_method", self.grain_method, METHODS),
        ):
            if value not in allowed:
                raise ValueError(f"{name} = {value!r} is not allowed: use one of {allowed}")


def _number(value: Any, otherwise: float) -> float:
    """`value` when it is a finite number, else `otherwise` (a key that does not apply to the
    test is NaN, or null in a summary.json read back)."""
    if isinstance(value, int | float) and math.isfinite(value):
        return float(value)
    return otherwise


def result_row(
    task: Task, summary: Mapping[str, Any], history: Mapping[str, np.ndarray]
) -> dict[str, Any]:
    """The table row of a finished test: thresholds, moduli, strengths and crack counts (at the
    end and at peak, by family and mode), the specimen's realised H."""
    th = summary.get("thresholds", {})
    peak = int(th.get("peak_index", 0))

    def at_peak(*cols: str) -> float:  # the sum of history columns at the peak's sample
        return sum(
            float(history[c][peak]) if len(history.get(c, ())) > peak else math.nan for c in cols
        )

    return {
        "name": task.name,
        "test": task.test,
        "seed": task.seed,
        **dict(task.labels),
        "status": "ok",
        "error": "",
        "n_particles": summary["n_particles"],
        "n_grains": summary["n_grains"],
        "n_bonds": summary["n_bonds"],
        "n_joints": summary["n_joints"],
        "grain_seed": summary.get("grain_seed"),
        "H": summary["heterogeneity_index"],
        "mean_grain_size_m": summary["mean_grain_size_m"],
        "peak_stress_pa": summary["peak_stress_pa"],
        "youngs_modulus_pa": summary.get("youngs_modulus_pa", math.nan),
        "poisson_ratio": summary.get("poisson_ratio", math.nan),
        "crack_initiation_pa": summary.get("crack_initiation_pa", math.nan),
        "crack_damage_pa": summary.get("crack_damage_pa", math.nan),
        "youngs_modulus_tangent50_pa": th.get("E_tangent50", math.nan),
        "poisson_ratio_tangent50": th.get("nu_tangent50", math.nan),
        **{f"{k}_pa": th.get(k, math.nan) for k in THRESHOLD_STRESSES},
        "tensile_strength_pa": summary.get("tensile_strength_pa", math.nan),
        "max_stress_pa": _number(summary.get("max_stress_pa"), summary["peak_stress_pa"]),
        **{k: summary[k] for k in CRACK_COUNTS},
        **{
            f"cracks_at_peak_{f.name}": at_peak(*(f"cracks_{f.name}_{m.name}" for m in CrackMode))
            for f in CrackFamily
        },
        **{
            f"cracks_at_peak_{m.name}": at_peak(*(f"cracks_{f.name}_{m.name}" for f in CrackFamily))
            for m in CrackMode
        },
        "steps": summary["steps"],
        "wall_time_s": summary["wall_time_s"],
    }


def specimen_shape(test: str, size: Mapping[str, float]) -> dict[str, Any]:
    """make_specimen's shape arguments for `test` from a sweep's [specimen] sizes (m), with the
    genesis defaults for those not given."""
    if protocol(test).shape == "disc":
        return {"shape": "disc", "diameter": size.get("diameter", DEFAULT_DIAMETER)}
    return {
        "width": size.get("width", DEFAULT_WIDTH),
        "height": size.get("height", DEFAULT_HEIGHT),
    }


def run_task(task: Task, packing_cache: str | None = None, threads: int = 1) -> dict[str, Any]:
    """Build the task's specimen and run its test (in whichever process calls it)."""
    rock = Rock.from_dict(task.rock, f"task {task.name} rock")
    test = protocol(task.test)
    shape = specimen_shape(task.test, task.size)
    spec = make_specimen(
        rock,
        seed=task.seed,
        grain_seed=task.grain_seed,
        threads=threads,
        packing_cache=packing_cache,
        vessel=task.disc_vessel if shape.get("shape") == "disc" else "box",
        grain_method=task.grain_method,
        **shape,
    )
    run = test.run
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the quasi-static notes are in the summary
        res = run(spec, **dict(task.params))
    row = result_row(task, res.summary, res.history)
    row[HISTORY] = {k: np.asarray(v, dtype=float) for k, v in res.history.items()}
    return row


def failed_row(task: Task, error: str) -> dict[str, Any]:
    return {
        "name": task.name,
        "test": task.test,
        "seed": task.seed,
        **dict(task.labels),
        "status": "failed",
        "error": error,
    }


def _describe(err: BaseException) -> str:
    last = traceback.format_exception_only(type(err), err)[-1].strip()
    return last.replace("\n", " ")


Runner = Callable[[Task, str | None, int], dict[str, Any]]


def run_local(
    tasks: Sequence[Task],
    *,
    workers: int | None = None,
    threads: int = 1,
    retries: int = 1,
    packing_cache: str | Path | None = None,
    on_done: Callable[[int, dict[str, Any]], None] | None = None,
    runner: Runner = run_task,
) -> list[dict[str, Any]]:
    """Run the tasks in a pool of `workers` processes (default: cores // threads), each task on
    `threads` OpenMP threads. Rows come back in task order; `on_done(index, row)` is called as
    each one finishes (progress, logs)."""
    cache = None if packing_cache is None else str(packing_cache)
    workers = workers or max(1, (os.cpu_count() or 1) // max(1, threads))
    rows: list[dict[str, Any] | None] = [None] * len(tasks)
    tries = [0] * len(tasks)

    def finish(k: int, row: dict[str, Any]) -> None:
        rows[k] = row
        if on_done is not None:
            on_done(k, row)

    # spawn, not fork: a forked child of a process that has run OpenMP threads can deadlock
    ctx = multiprocessing.get_context("spawn")
    todo = list(range(len(tasks)))
    while todo:  # a worker that dies (killed, out of memory) breaks the pool: start another
        with cf.ProcessPoolExecutor(
            max_workers=workers,
            mp_context=ctx,
            initializer=exit_with_parent,
            initargs=(os.getpid(),),
        ) as pool:
            pending = {pool.submit(runner, tasks[k], cache, threads): k for k in todo}
            todo = []
            while pending:
                done, _ = cf.wait(pending, return_when=cf.FIRST_COMPLETED)
                for fut in done:
                    k = pending.pop(fut)
                    error: BaseException
                    try:
                        row = fut.result()
                    except cf.process.BrokenProcessPool as err:
                        broken, error = True, err
                    except Exception as err:  # noqa: BLE001 - any failure is the task's row
                        broken, error = False, err
                    else:
                        finish(k, row)  # outside the try: a failing callback is not the task's
                        continue
                    tries[k] += 1
                    if tries[k] > retries:
                        finish(
                            k, failed_row(tasks[k], f"{_describe(error)} (after {tries[k]} tries)")
                        )
                    elif broken:
                        todo.append(k)
                    else:
                        pending[pool.submit(runner, tasks[k], cache, threads)] = k
    return [r for r in rows if r is not None]


def exit_with_parent(parent: int, poll_s: float = 1.0) -> None:
    """A pool worker's initializer: exit once the process that started the pool is gone. A
    sweep killed by SIGTERM or SIGKILL runs no clean-up, and its workers would otherwise finish
    their tasks for nobody, holding the cores (a resumed sweep runs those tasks again)."""

    # the pool's workers are the children of the process that made it under "spawn" (run_local's
    # context); under "forkserver" their parent is the server and they would exit at once
    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(poll_s)
        os._exit(1)

    threading.Thread(target=watch, name="gbmpp-exit-with-parent", daemon=True).start()


def run_dask(
    tasks: Sequence[Task],
    address: str,
    *,
    threads: int = 1,
    retries: int = 1,
    packing_cache: str | Path | None = None,
    on_done: Callable[[int, dict[str, Any]], None] | None = None,
    runner: Runner = run_task,
) -> list[dict[str, Any]]:
    """Run the tasks on the Dask distributed scheduler at `address` (e.g. tcp://host:8786), one
    task per specimen, Dask retrying a failed task `retries` times. The packing cache must be a
    folder every worker can reach (a shared file system), or None."""
    if distributed is None:
        raise ValueError(
            "a scheduler address needs the dask distributed package: pip install 'gbmpp[cluster]'"
        ) from None
    cache = None if packing_cache is None else str(packing_cache)
    rows: list[dict[str, Any] | None] = [None] * len(tasks)
    with distributed.Client(address, timeout="30s") as client:
        futures = {
            client.submit(
                runner, t, cache, threads, key=f"gbmpp-{k}-{t.name}", retries=retries, pure=False
            ): k
            for k, t in enumerate(tasks)
        }
        for fut in distributed.as_completed(list(futures)):
            k = futures[fut]
            try:
                row = fut.result()
            except Exception as err:  # noqa: BLE001 - reported in its row, never dropped
                row = failed_row(tasks[k], f"{_describe(err)} (after {retries + 1} tries)")
            rows[k] = row
            if on_done is not None:
                on_done(k, row)
    return [r for r in rows if r is not None]


def run_tasks(
    tasks: Sequence[Task], *, scheduler: str | None = None, **kw: Any
) -> list[dict[str, Any]]:
    """A local pool, or the Dask cluster at `scheduler` when one is given (which sizes itself:
    `workers` is then ignored)."""
    if scheduler:
        kw.pop("workers", None)
        return run_dask(tasks, scheduler, **kw)
    return run_local(tasks, **kw)
