"""Running a test from the command line: checkpoints every so often, SIGINT/SIGTERM honoured
between chunks with a final checkpoint and the partial results, the one-line report."""

from __future__ import annotations

import signal
import sys
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

from gbmpp.engine import SimulationError
from gbmpp.io import TestResult
from gbmpp.protocols import Control, Interrupted, TestState, partial_result


@contextmanager
def stop_on_signals(request: Callable[[int], None]) -> Iterator[None]:
    """SIGINT and SIGTERM ask the test to stop at its next chunk (a consistent state for the
    checkpoint); a second signal stops at once."""
    asked: list[int] = []

    def handler(signum: int, _frame: object) -> None:
        if asked:
            raise KeyboardInterrupt
        asked.append(signum)
        request(signum)

    old = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def report_line(res: TestResult, out: Path) -> str:
    s = res.summary
    files = f"wrote {out}/summary.json, history.csv, cracks.csv, report.png"
    if s["test"] == "brazilian":
        return f"BTS {s['tensile_strength_pa'] / 1e6:.2f} MPa, {s['cracks']} cracks; {files}"

    def mpa(key: str) -> str:
        v = s[key]
        return "n/a" if v is None or v != v else f"{v / 1e6:.1f} MPa"

    return (
        f"{s['test']}: peak {mpa('peak_stress_pa')}, "
        f"E {s['youngs_modulus_pa'] / 1e9:.1f} GPa, "
        f"nu {s['poisson_ratio']:.3f}, sigma_ci {mpa('crack_initiation_pa')}, "
        f"sigma_cd {mpa('crack_damage_pa')}, {s['cracks']} cracks; {files}"
    )


def watch(run: Callable[[Control], TestResult], out: Path, every_s: float, command: str) -> int:
    """Run a test under checkpointing and signal handling; save its results (or, when stopped,
    the partial ones) to `out`."""
    ckpt = out / "checkpoint.h5"
    if command != "resume":
        ckpt.unlink(missing_ok=True)  # an earlier test's: never resume the wrong one
    control = Control(checkpoint=ckpt, every_s=every_s)

    def keep(state: TestState, reason: str) -> str:
        """Save the partial results; never let that hide the stop or the failure."""
        try:
            res = partial_result(state, reason)
            res.save(out, report=len(res.history["step"]) >= 5)
            return f"partial results in {out}"
        except (ValueError, OSError) as err:
            return f"the partial results could not be written ({err})"

    with warnings.catch_warnings(record=True) as caught, stop_on_signals(control.request_stop):
        warnings.simplefilter("always")
        try:
            res = run(control)
        except SimulationError as err:
            if getattr(err, "state", None) is not None:  # keep what the run had computed
                print(f"gbmpp {command}: {keep(err.state, 'failed')}", file=sys.stderr)
            raise
        except Interrupted as stop:
            kept = keep(stop.state, "interrupted")
            print(
                f"gbmpp {command}: stopped by signal {stop.signum}: checkpoint in {ckpt}, "
                f"{kept}; continue with: gbmpp resume {out}",
                file=sys.stderr,
            )
            return 128 + stop.signum
    for w in caught:
        print(f"warning: {w.message}", file=sys.stderr)
    res.save(out)
    ckpt.unlink(missing_ok=True)  # the test is complete: its checkpoint is stale
    print(report_line(res, out))
    return 0
