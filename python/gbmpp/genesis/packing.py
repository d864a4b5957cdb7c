"""Dense disc packings by PFC's bonded-material genesis (Potyondy & Cundall 2004), run on the C++
engine: random placement at half size inside a vessel of four frictionless walls, radius
expansion in stages, an isotropic stress installed by a uniform radius multiplier, and floaters
(discs with fewer than 3 contacts) enlarged until at most 1 % remain.

Python only orchestrates: the engine steps in chunks of hundreds of steps.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from tqdm import tqdm

from gbmpp.engine import MAX_THREADS, Simulation
from gbmpp.genesis.floaters import fix_floaters
from gbmpp.genesis.overlaps import stiffen
from gbmpp.genesis.stress_fire import reduce_to_stress
from gbmpp.genesis.vessel import Vessel
from gbmpp.rocks.model import check_packing_stiffness
from gbmpp.util.validate import finite_positive, integer

CHUNK = 250  # steps between equilibrium checks
# steps at most per relaxation while the stress is brought down: 20,000 discs rarely reach the
# force ratio 1e-3 in 10,000 steps above a few MPa, and the next radius reduction disturbs them
# again; the bonded specimen is relaxed to 1e-4 afterwards (docs/theory.md, "Fine packing")
STRESS_RELAX_STEPS = 16 * CHUNK
EXPANSION_STAGE_STEPS = 4 * CHUNK  # steps per radius-expansion stage (six stages)
MIN_CONTACTS = 3  # a disc with fewer is a floater (PFC convention)
STRESS_REDUCTIONS = 60  # radius reductions at most to bring the stress into its band
# the stress stage's relaxation: local damping (PFC's, every rock's) or FIRE with a secant
# controller (gbmpp.genesis.stress_fire; an experiment, not faster in general: bench/RESULTS.md)
PACKING_RELAXATIONS = ("damped", "fire")


def check_threads(threads: object) -> None:
    """None (share the cores, gbmpp.engine.sharing) or an integer in [1, MAX_THREADS]; else a
    ValueError naming `threads`."""
    if threads is not None:
        integer("threads", threads, 1, MAX_THREADS)


@dataclass
class Packing:
    """A packed assembly in its vessel: the box [0, width] × [0, height] (m), or (sides > 0) the
    regular polygon of that many sides around the disc of diameter width = height."""

    positions: np.ndarray  # (N, 2) m
    radii: np.ndarray  # (N,) m
    width: float
    height: float
    stress: tuple[float, float]  # Pa, (σ_xx, σ_yy) on the vessel walls, compression +
    n_floaters: int
    mean_contacts: float  # contacts per disc (disc–disc counted for both, disc–wall once)
    steps: int
    stage_steps: dict[str, int]  # steps spent in each stage of the procedure
    sides: int = 0  # the vessel: 0 the box, else a regular polygon around a disc of width

    def meta(self) -> dict[str, Any]:
        """Everything but the arrays, as JSON values (the cache's and a specimen file's record)."""
        return {
            "width": self.width,
            "height": self.height,
            "stress": list(self.stress),
            "n_floaters": self.n_floaters,
            "mean_contacts": self.mean_contacts,
            "steps": self.steps,
            "stage_steps": self.stage_steps,
        } | ({"sides": self.sides} if self.sides else {})  # a box's record as before polygons

    @classmethod
    def from_meta(cls, positions: np.ndarray, radii: np.ndarray, meta: dict[str, Any]) -> Packing:
        """The packing of meta() and its arrays."""
        return cls(
            positions,
            radii,
            float(meta["width"]),
            float(meta["height"]),
            (float(meta["stress"][0]), float(meta["stress"][1])),
            int(meta["n_floaters"]),
            float(meta["mean_contacts"]),
            int(meta["steps"]),
            {k: int(v) for k, v in meta["stage_steps"].items()},
            int(meta.get("sides", 0)),
        )

    @property
    def vessel(self) -> Vessel:
        """The walls it was packed in."""
        return Vessel.of(self.width, self.height, self.sides)

    @property
    def porosity(self) -> float:
        """2D porosity 1 − Σπr²/A, A the vessel's area (overlaps neglected: ~1e-6 r)."""
        return 1.0 - float(np.sum(np.pi * self.radii**2)) / self.vessel.area


def uniform_radii(
    area: float, porosity: float, r_min: float, r_max: float, rng: np.random.Generator
) -> np.ndarray:
    """Radii uniform in [r_min, r_max] whose discs fill `area` to the target porosity exactly
    (the count from N = A(1 − n)/(π⟨r²⟩), then one uniform scale, well under 1 %, for the rest)."""
    mean_r2 = (r_min**2 + r_min * r_max + r_max**2) / 3.0
    n = max(2, round(area * (1.0 - porosity) / (np.pi * mean_r2)))
    r = rng.uniform(r_min, r_max, n)
    return r * np.sqrt(area * (1.0 - porosity) / np.sum(np.pi * r**2))


def _contact_counts(sim: Simulation) -> np.ndarray:
    c = sim.contacts()
    active = c["fn"] > 0
    counts = np.bincount(c["i"][active], minlength=sim.n_particles)
    counts += np.bincount(c["j"][active], minlength=sim.n_particles)
    w = sim.wall_contacts()
    counts += np.bincount(w["particle"][w["fn"] > 0], minlength=sim.n_particles)
    return counts


def _wall_stress(sim: Simulation, vessel: Vessel) -> tuple[float, float]:
    return vessel.stress(np.asarray(sim.wall_forces()))


class _Relaxer:
    """Runs the engine in chunks until the force ratio is below a tolerance."""

    def __init__(self, sim: Simulation, bar: tqdm) -> None:
        self.sim, self.bar, self.steps = sim, bar, 0

    def __call__(self, tol: float, max_steps: int, min_steps: int = CHUNK) -> None:
        done = 0
        while done < max_steps:
            self.sim.run(CHUNK)
            done += CHUNK
            self.steps += CHUNK
            self.bar.update(CHUNK)
            if done >= min_steps and self.sim.force_ratio() < tol:
                return

    def minimize(self, tol: float, max_steps: int) -> int:
        """FIRE to the force ratio `tol` (checked every CHUNK steps) or `max_steps`."""
        done = self.sim.minimize(tol, max_steps, CHUNK)
        self.steps += done
        self.bar.update(done)
        return done


def pack_box(width: float, height: float, radii: np.ndarray, **kw: Any) -> Packing:
    """Pack discs of the given radii in a width × height box (PFC's material vessel) at
    `isotropic_stress` (Pa); keyword arguments as pack_vessel's."""
    return pack_vessel(Vessel.box(width, height), radii, **kw)


def pack_polygon(diameter: float, radii: np.ndarray, **kw: Any) -> Packing:
    """Pack discs in the regular polygon of POLYGON_SIDES sides around a disc of `diameter`
    (a Brazilian specimen's vessel); keyword arguments as pack_vessel's."""
    return pack_vessel(Vessel.polygon(diameter), radii, **kw)


def pack_vessel(
    vessel: Vessel,
    radii: np.ndarray,
    *,
    seed: int,
    emod: float,
    kratio: float,
    density: float | np.ndarray,
    isotropic_stress: float,
    thickness: float = 1.0,
    stress_tolerance: float = 0.03,
    packing_stiffness: float = 1.0,
    packing_relaxation: str = "damped",
    threads: int | None = None,
    progress: bool = False,
    label: str = "packing",
) -> Packing:
    """Pack discs of the given radii in `vessel` at `isotropic_stress` (Pa).

    emod, kratio: linear contact stiffness (deformability method) used while packing, friction 0.
    stress_tolerance: relative band on the mean wall stress (the spec is 5 %).
    packing_stiffness: the contacts' stiffness while packing, as a fraction of emod's; below 1
    the packing's overlaps are then scaled to emod's contacts at the same forces (the stress
    stays; docs/theory.md, "Fine packing").
    packing_relaxation: how the stress stage relaxes each state: "damped" (local damping, PFC's,
    what every specimen uses) or "fire" (FIRE minimisation and a secant radius controller,
    gbmpp.genesis.stress_fire; bench/bench_fire_packing.py measures it).
    The vessel keeps its size; the stress is set by the radii. Deterministic for a seed,
    whatever the thread count (default: the cores other gbmpp runs leave free,
    gbmpp.engine.sharing).
    """
    check_threads(threads)
    finite_positive("emod", emod)  # before the stiffness bound divides by it
    finite_positive("isotropic_stress", isotropic_stress)
    check_packing_stiffness(packing_stiffness, emod, isotropic_stress)
    if packing_relaxation not in PACKING_RELAXATIONS:
        raise ValueError(
            f"packing_relaxation = {packing_relaxation!r} is not allowed: it must be one of "
            + ", ".join(repr(v) for v in PACKING_RELAXATIONS)
        )
    rng = np.random.default_rng(seed)
    r = np.asarray(radii, dtype=float).copy()
    n = len(r)
    start = 0.5
    pos = vessel.place(start * r, rng)
    sim = Simulation(
        damping=0.7, thickness=thickness, num_threads=threads, share_cores=threads is None
    )
    sim.add_discs(pos, start * r, density)
    # neighbours close in memory: the random placement would make every step cache-bound (the
    # packing is returned in the input order all the same)
    sim.sort_spatially()
    r = np.array(sim.radii) / start  # in the new row order (exact: start is a power of 2)
    contact_emod, emod = emod, emod * packing_stiffness
    sim.set_linear(emod=emod, kratio=kratio, fric=0.0)
    sim.track_energy = False  # not needed here, and it costs time every step
    for point, normal in zip(vessel.points, vessel.normals, strict=True):
        sim.add_wall(tuple(point), tuple(normal))
    bar = tqdm(desc=label, unit="step", disable=not progress, leave=False, mininterval=1.0)
    relax = _Relaxer(sim, bar)
    # 1. expansion to full size in stages (unjammed until the last ones, where the force ratio
    #    means little, so each stage gets a fixed step count)
    stages: dict[str, int] = {}
    sim.skin = 1.0 * float(r.min())  # the discs move far while expanding: fewer list rebuilds
    for scale in (0.6, 0.7, 0.8, 0.9, 0.95, 1.0):
        sim.set_radii(scale * r)
        relax(0.0, EXPANSION_STAGE_STEPS)
    sim.skin = 0.0  # back to the default, 0.2 R_min
    stages["expansion"] = relax.steps
    # 2. relaxed while jammed at a high stress (stiff: it relaxes fast), then brought down to
    #    the target by uniform radius reductions, a decade of stress at a time, each relaxed
    #    (σ ≈ 2E*·Δk in 2D at coordination ≈ 4). Near jamming the packing is soft and creeps,
    #    so σ0 is approached from above through relaxed states; a wall servo from the start
    #    took 100,000 steps without settling on 10,000 discs.
    target = min(1e-2, stress_tolerance / 30)  # force ratio 1e-3 for the default 3 %
    if packing_relaxation == "fire":
        r = reduce_to_stress(
            sim,
            r,
            lambda: float(np.mean(_wall_stress(sim, vessel))),
            relax.minimize,
            isotropic_stress=isotropic_stress,
            emod=emod,
            stress_tolerance=stress_tolerance,
            force_ratio_tol=target,
            max_changes=STRESS_REDUCTIONS,
        )
    else:
        if packing_stiffness == 1.0:  # soft contacts end the expansion near σ0: no need
            relax(1e-4, 40 * CHUNK)
        grow = 0.5 * isotropic_stress / (2.0 * emod)
        for _ in range(STRESS_REDUCTIONS):
            sigma = float(np.mean(_wall_stress(sim, vessel)))
            if abs(sigma / isotropic_stress - 1) < stress_tolerance:
                break
            if sigma > isotropic_stress:
                step = -0.9 * (sigma - max(isotropic_stress, 0.1 * sigma)) / (2.0 * emod)
                grow = max(0.5 * isotropic_stress / (2.0 * emod), 0.25 * abs(step))
            else:  # undershoot (it unjammed): grow back, doubling until it jams again
                step = grow
                grow *= 2.0
            r *= 1.0 + step
            sim.set_radii(r)
            relax(target, STRESS_RELAX_STEPS)
    stages["stress"] = relax.steps - sum(stages.values())
    sigma = float(np.mean(_wall_stress(sim, vessel)))
    if abs(sigma / isotropic_stress - 1) >= stress_tolerance:  # the reductions did not settle it
        warnings.warn(
            f"{label} (seed {seed}): the mean wall stress is {sigma:.4g} Pa after "
            f"{STRESS_REDUCTIONS} radius reductions, not within {100 * stress_tolerance:.3g} % "
            "of isotropic_stress = "
            f"{isotropic_stress:.4g} Pa; the packing is kept (its stress is in the summary)",
            stacklevel=2,
        )
    if packing_stiffness < 1.0:  # the same forces on the contacts the specimen will have
        stiffen(sim, vessel, packing_stiffness, contact_emod, kratio, label)
    # 3. floaters: wedge each into its cage (moved and grown to touch three neighbours); the few
    #    that cannot be wedged (against a wall, no fitting cage) are left. This is the last step
    #    before bonding: relaxing a near-jamming packing afterwards turns other discs into
    #    rattlers (docs/theory.md, "Figures behind the code")
    for _ in range(6):  # later passes take the ones refused for a neighbour wedged before
        floaters = np.flatnonzero(_contact_counts(sim) < MIN_CONTACTS)
        if len(floaters) <= 0.01 * n:
            break
        if fix_floaters(sim, floaters, vessel) == 0:
            break
        sim.refresh()
    bar.close()
    counts = _contact_counts(sim)
    back = np.argsort(np.array(sim.tags))  # rows were sorted in space: return the input order
    return Packing(
        positions=np.array(sim.positions)[back],
        radii=np.array(sim.radii)[back],
        width=vessel.width,
        height=vessel.height,
        stress=_wall_stress(sim, vessel),
        n_floaters=int(np.count_nonzero(counts < MIN_CONTACTS)),
        mean_contacts=float(counts.mean()),
        steps=relax.steps,
        stage_steps=stages,
        sides=vessel.sides,
    )
