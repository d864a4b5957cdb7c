"""gbmpp vs LAMMPS on the same 2D bonded lattice, both measured in this one run.

LAMMPS runs the deck bench/peers/lammps/in.bpm2d_ucs (BPM package: ``bond_style
bpm/rotational`` between nearest neighbours, ``gran/hooke/history`` for unbonded pairs, top and
bottom rows moved as platens) from the ``lammps[mpi]`` wheel in a throwaway venv (never a gbmpp
dependency). gbmpp then steps the same scene: the same lattice construction with the same atom
count, every pair closer than 1.15 diameters bonded (as ``create_bonds many all all 1 0.0
1.15``), at rest, the rows within 1.2 diameters of the bottom and top held as platens, the top
one moving by the same fraction of a diameter per step as in LAMMPS, and the same number of
steps. Measures, never asserts; the last line is ``ratio gbmpp/lammps per core: X`` (gbmpp 1
thread over LAMMPS 1 rank, particle-steps/s).

The deck perturbs its lattice by ±0.03 lattice units and stays stress-free (its bonds rest at
their initial length and bonded pairs are left out of the pair style). gbmpp's bonded pairs also
carry their linear contact (PFC linearpbond), so the same perturbation would pre-stress the
gbmpp lattice (velocities of m/s while it relaxes, where LAMMPS's stay near zero); the gbmpp
lattice is therefore unperturbed by default, stress-free like LAMMPS's (``--jitter 0.03`` gives
the deck's geometry).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import gbmpp

BENCH = Path(__file__).resolve().parents[1]
REPO = BENCH.parent
DEFAULT_DECK = Path(__file__).resolve().parent / "lammps" / "in.bpm2d_ucs"


sys.path.insert(0, str(BENCH))
import bench_step  # noqa: E402  (a sibling script, not a package)


@dataclass
class Row:
    code: str
    workers: int  # threads (gbmpp) or MPI ranks (LAMMPS)
    n: int
    steps: int
    bonds_per_particle: float
    wall_s: float
    setup_s: float | None = None

    @property
    def rate(self) -> float:
        return self.n * self.steps / self.wall_s


# --------------------------------------------------------------------------- LAMMPS
def make_venv(path: Path) -> None:
    print(f"# creating a venv in {path} and installing lammps[mpi] (a few minutes)", flush=True)
    subprocess.run([sys.executable, "-m", "venv", str(path)], check=True)
    subprocess.run([str(path / "bin" / "pip"), "install", "--quiet", "lammps[mpi]"], check=True)


def mpi_launcher(venv: Path) -> Path:
    for name in ("mpirun", "mpiexec"):
        if (venv / "bin" / name).exists():
            return venv / "bin" / name
    raise SystemExit(f"no mpirun or mpiexec in {venv / 'bin'}: is it the lammps[mpi] wheel?")


def deck_settings(deck: Path) -> tuple[float, bool]:
    """The deck's timestep and whether its thermo output is normalised per atom (LAMMPS's
    default for ``units lj`` unless ``thermo_modify norm no``)."""
    text = deck.read_text()
    dt = re.search(r"^\s*timestep\s+(\S+)", text, re.M)
    units = re.search(r"^\s*units\s+(\S+)", text, re.M)
    norm = re.findall(r"^\s*thermo_modify\s.*\bnorm\s+(yes|no)\b", text, re.M)
    normalised = norm[-1] == "yes" if norm else (units is not None and units.group(1) == "lj")
    if dt is None:
        raise SystemExit(f"{deck}: no timestep command")
    return float(dt.group(1)), normalised


def run_lammps(
    venv: Path,
    deck: Path,
    ranks: int,
    nx: int,
    ny: int,
    steps: int,
    vel: float,
    normalised: bool,
    workdir: Path,
) -> tuple[Row, dict]:
    lmp = [
        str(venv / "bin" / "lmp"),
        "-in",
        str(deck),
        "-log",
        "none",
        "-echo",
        "none",
        "-var",
        "NX",
        str(nx),
        "-var",
        "NY",
        str(ny),
        "-var",
        "NSTEPS",
        str(steps),
        "-var",
        "VEL",
        repr(vel),
    ]
    if ranks > 1:
        lmp = [str(mpi_launcher(venv)), "-np", str(ranks), *lmp]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    env["LD_LIBRARY_PATH"] = os.pathsep.join(
        p for p in (str(venv / "lib"), os.environ.get("LD_LIBRARY_PATH", "")) if p
    )
    out = subprocess.run(lmp, cwd=workdir, env=env, capture_output=True, text=True)
    if out.returncode != 0:
        sys.stderr.write(out.stdout[-3000:] + out.stderr[-3000:])
        raise SystemExit(f"LAMMPS failed (exit {out.returncode}): {' '.join(lmp)}")
    text = out.stdout
    loop = re.search(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    if loop is None:
        raise SystemExit("no 'Loop time' line in the LAMMPS output:\n" + text[-3000:])
    wall, procs, nsteps, atoms = (
        float(loop.group(1)),
        int(loop.group(2)),
        int(loop.group(3)),
        int(loop.group(4)),
    )
    # thermo block: a header line starting with "Step", then rows of numbers (warnings may
    # come between them) up to the Loop time line
    lines = text[: loop.start()].splitlines()
    head = [i for i, line in enumerate(lines) if line.split()[:1] == ["Step"]]
    cols = lines[head[-1]].split() if head else []
    rows = []
    for line in lines[head[-1] + 1 :] if head else []:
        try:
            values = [float(v) for v in line.split()]
        except ValueError:
            continue
        if len(values) == len(cols):
            rows.append(values)
    if "c_tbond" in cols and rows:
        tb = cols.index("c_tbond")
        # c_tbond = sum over atoms of c_nbond (the bonds each atom is part of): 2 per bond;
        # thermo prints it divided by the atom count when normalised
        ends_first, ends_last = (r[tb] / (1 if normalised else atoms) for r in (rows[0], rows[-1]))
    else:
        print("# warning: no c_tbond column in the LAMMPS thermo output")
        ends_first = ends_last = float("nan")
    special = re.search(r"Ave special neighs/atom = (\S+)", text)
    version = re.search(r"^LAMMPS \((.*)\)", text, re.M)
    info = {
        "bonds_per_atom_last": ends_last / 2,
        "special_per_atom": float(special.group(1)) if special else float("nan"),
        "version": version.group(1) if version else "?",
    }
    return Row("lammps", procs, atoms, nsteps, ends_first / 2, wall), info


# --------------------------------------------------------------------------- gbmpp
def lammps_lattice(nx: int, ny: int, n_atoms: int | None) -> np.ndarray:
    """Sites of ``lattice hex 1.1547`` + ``create_atoms`` in ``block 0 NX 0 NY`` in units of the
    disc diameter: 2·NY+1 rows √3/2 apart, alternately NX+1 sites at x = 0…NX and NX at
    x = ½…NX−½. Whether LAMMPS keeps the sites on the upper x and y faces (x = NX, the top row)
    depends on rounding, so they are dropped to match ``n_atoms`` (the count LAMMPS reported)."""

    def sites(top_row: bool, right_col: bool) -> np.ndarray:
        rows = []
        for j in range(2 * ny + (1 if top_row else 0)):
            x = np.arange(nx + 1 if j % 2 == 0 and right_col else nx) + 0.5 * (j % 2)
            rows.append(np.column_stack([x, np.full(x.size, j * np.sqrt(3) / 2)]))
        return np.vstack(rows)

    candidates = [
        sites(t, r) for t, r in ((True, True), (False, True), (True, False), (False, False))
    ]
    if n_atoms is None:
        return candidates[0]
    for pos in candidates:
        if len(pos) == n_atoms:
            return pos
    print(f"# warning: no lattice variant has LAMMPS's {n_atoms} atoms; using {len(candidates[0])}")
    return candidates[0]


def gbmpp_scene(
    sites: np.ndarray, threads: int, jitter: float, strain_per_step: float, seed: int = 134598738
) -> gbmpp.Simulation:
    """bench_step's bonded material on the LAMMPS lattice (diameter a = 1 mm): perturbed by
    ±jitter lattice units (x ±jitter·a, y ±jitter·√3·a, as ``displace_atoms random``), every
    pair closer than 1.15·a bonded, platens = rows within 1.2·a of the bottom and top, the top
    moving down by ``strain_per_step``·a per step (at the automatic timestep of the start)."""
    rng = np.random.default_rng(seed)
    a = 1.0e-3
    pos = (sites + rng.uniform(-jitter, jitter, sites.shape) * np.array([1.0, np.sqrt(3)])) * a
    sim = bench_step.bonded_discs(pos, a, threads, gap=0.15 * a)
    y = sim.positions[:, 1]
    bot = np.flatnonzero(y < y.min() + 1.2 * a)
    top = np.flatnonzero(y > y.max() - 1.2 * a)
    sim.velocities[:] = 0.0
    sim.velocities[top, 1] = -strain_per_step * a / sim.timestep
    sim.fix(np.concatenate([bot, top]))
    return sim


def run_gbmpp(
    sites: np.ndarray,
    threads: int,
    steps: int,
    warmup: int,
    jitter: float,
    strain_per_step: float,
    energy: bool,
) -> Row:
    t0 = time.perf_counter()
    sim = gbmpp_scene(sites, threads, jitter, strain_per_step)
    sim.track_energy = energy
    setup = time.perf_counter() - t0
    sim.run(warmup)
    t0 = time.perf_counter()
    sim.run(steps)
    wall = time.perf_counter() - t0
    bonds = np.count_nonzero(sim.bonds()["state"] == 3)
    return Row("gbmpp", threads, sim.n_particles, steps, bonds / sim.n_particles, wall, setup)


# --------------------------------------------------------------------------- main
def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, default=100, help="deck NX (atoms ≈ 2·NX·NY)")
    ap.add_argument("--ny", type=int, default=100, help="deck NY")
    ap.add_argument("--steps", type=int, default=5000, help="timed steps, both codes")
    ap.add_argument("--vel", type=float, default=0.002, help="deck VEL (platen speed, LJ units)")
    ap.add_argument(
        "--threads",
        type=int,
        nargs="+",
        default=[1, 2],
        help="gbmpp thread counts (1 is always run)",
    )
    ap.add_argument(
        "--ranks",
        type=int,
        nargs="+",
        default=[1],
        help="LAMMPS MPI rank counts, e.g. --ranks 1 2 (1 is always run)",
    )
    ap.add_argument(
        "--warmup",
        type=int,
        default=100,
        help="untimed gbmpp steps first (LAMMPS's Loop time leaves out its setup)",
    )
    ap.add_argument("--repeat", type=int, default=1, help="runs of each point; best one kept")
    ap.add_argument(
        "--jitter",
        type=float,
        default=0.0,
        help="gbmpp lattice perturbation in lattice units (the deck's is 0.03)",
    )
    ap.add_argument("--energy", action="store_true", help="gbmpp energy tracking on")
    ap.add_argument("--venv", type=Path, help="existing venv with lammps[mpi] (else a temp one)")
    ap.add_argument("--deck", type=Path, default=DEFAULT_DECK)
    ap.add_argument(
        "--quick", action="store_true", help="smoke run: NX = NY = 31 (1,953 atoms), 500 steps"
    )
    args = ap.parse_args()
    if args.quick:
        args.nx, args.ny, args.steps = 31, 31, 500
    threads = sorted({1, *args.threads})
    ranks = sorted({1, *args.ranks})
    deck = args.deck.resolve()
    if not deck.exists():
        raise SystemExit(f"no deck at {deck} (give --deck)")
    dt_lmp, normalised = deck_settings(deck)

    print(
        bench_step.header(
            f"gbmpp {gbmpp.__version__} openmp {gbmpp.has_openmp}, energy "
            f"tracking {'on' if args.energy else 'off'}"
        )
    )
    print(
        f"# deck {deck}: NX={args.nx} NY={args.ny} NSTEPS={args.steps} VEL={args.vel}; "
        f"gbmpp warm-up {args.warmup} steps, jitter {args.jitter}, best of {args.repeat}"
    )

    tmp = Path(tempfile.mkdtemp(prefix="vs_lammps_"))
    try:
        venv = args.venv.resolve() if args.venv else tmp / "lmp"
        if args.venv is None:
            make_venv(venv)
        elif not (venv / "bin" / "lmp").exists():
            raise SystemExit(f"{venv / 'bin' / 'lmp'} missing: not a lammps venv")
        table: list[Row] = []
        info: dict = {}
        for p in ranks:
            best = None
            for _ in range(args.repeat):
                row, info = run_lammps(
                    venv, deck, p, args.nx, args.ny, args.steps, args.vel, normalised, tmp
                )
                best = row if best is None or row.wall_s < best.wall_s else best
            table.append(best)
        print(
            f"# LAMMPS {info['version']}; bonds/particle at the start "
            f"{table[-1].bonds_per_particle:.4f}, at the end {info['bonds_per_atom_last']:.4f}, "
            f"'Ave special neighs/atom'/2 {info['special_per_atom'] / 2:.4f}"
        )
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    sites = lammps_lattice(args.nx, args.ny, table[0].n)
    strain_per_step = args.vel * dt_lmp  # platen travel per step, in diameters
    for t in threads:
        best = None
        for _ in range(args.repeat):
            row = run_gbmpp(
                sites, t, args.steps, args.warmup, args.jitter, strain_per_step, args.energy
            )
            best = row if best is None or row.wall_s < best.wall_s else best
        table.append(best)

    print(
        f"{'code':<8}{'threads/ranks':>14}{'N':>9}{'steps':>8}{'bonds/particle':>16}"
        f"{'wall s':>10}{'particle-steps/s':>18}{'setup s':>9}"
    )
    for r in table:
        setup = f"{r.setup_s:9.3f}" if r.setup_s is not None else f"{'-':>9}"
        print(
            f"{r.code:<8}{r.workers:>14}{r.n:>9}{r.steps:>8}{r.bonds_per_particle:>16.3f}"
            f"{r.wall_s:>10.3f}{r.rate / 1e6:>16.2f} M{setup}"
        )

    lmp = {r.workers: r for r in table if r.code == "lammps"}
    gbm = {r.workers: r for r in table if r.code == "gbmpp"}
    for p in ranks[1:]:
        print(f"lammps {p} ranks / 1 rank speed-up: {lmp[p].rate / lmp[1].rate:.2f}")
    for t in threads[1:]:
        print(f"gbmpp {t} threads / 1 thread speed-up: {gbm[t].rate / gbm[1].rate:.2f}")
        if t in lmp:
            print(f"ratio gbmpp {t} threads / lammps {t} ranks: {gbm[t].rate / lmp[t].rate:.2f}")
    print(f"ratio gbmpp/lammps per core: {gbm[1].rate / lmp[1].rate:.2f}")


if __name__ == "__main__":
    main()
