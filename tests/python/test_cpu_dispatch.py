"""Genesis and a test do not depend on numpy's SIMD dispatch (issue 23 step 1): the same
specimen and UCS result, bit for bit, with every dispatch target this CPU has disabled
(NPY_DISABLE_CPU_FEATURES: numpy then runs its baseline code, as on a CPU without them). Another
x86-64 machine with the same packages differs from this one in what numpy dispatches to and in
which libm variants glibc picks; this test covers the first."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from gbmpp.util.provenance import numpy_simd, run_record

HERE = Path(__file__).resolve().parent
FOUND = numpy_simd()
RUN = """
import sys, warnings
import numpy as np
sys.path.insert(0, {here!r})
from conftest import small_rock
from gbmpp.genesis.specimen import make_specimen
from gbmpp.protocols import ucs

spec = make_specimen(small_rock(), width=0.02, height=0.04, seed=3, threads=1)
sim = spec.sim
out = {{"positions": np.array(sim.positions), "radii": np.array(sim.radii),
        "grains": np.array(sim.grains), "H": np.array([spec.heterogeneity_index])}}
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    res = ucs(spec, strain_rate=4.0)
out.update({{"h_" + k: np.asarray(v) for k, v in res.history.items()}})
out.update({{"c_" + k: np.asarray(v) for k, v in res.cracks.items()}})
np.savez(sys.argv[1], **out)
"""


def _run(path: Path, disabled: list[str]) -> dict[str, np.ndarray]:
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    env.pop("NPY_DISABLE_CPU_FEATURES", None)
    if disabled:
        env["NPY_DISABLE_CPU_FEATURES"] = " ".join(disabled)
    code = RUN.format(here=str(HERE))
    subprocess.run([sys.executable, "-c", code, str(path)], env=env, check=True, timeout=600)
    with np.load(path) as f:
        return dict(f)


@pytest.mark.skipif(not FOUND, reason="this CPU has no SIMD dispatch target of numpy's to disable")
def test_specimen_and_result_do_not_depend_on_numpys_dispatch(tmp_path):
    default = _run(tmp_path / "default.npz", [])
    baseline = _run(tmp_path / "baseline.npz", FOUND)
    assert default.keys() == baseline.keys()
    for name in default:
        np.testing.assert_array_equal(default[name], baseline[name], err_msg=name)
    assert len(default["c_x"]) > 0  # the test cracked: the comparison reaches the chaotic part


def test_the_run_record_names_the_dispatch_in_use():
    code = "from gbmpp.util.provenance import numpy_simd, run_record; print(' '.join(numpy_simd()))"
    env = {**os.environ, "NPY_DISABLE_CPU_FEATURES": " ".join(FOUND)}
    off = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert off.returncode == 0 and off.stdout.split() == []
    assert all(isinstance(f, str) for f in FOUND)
    run = run_record(1, "abc")  # every summary's run record carries them
    assert run["numpy_simd"] == FOUND and run["libc"].startswith("glibc") and run["cpu"]
