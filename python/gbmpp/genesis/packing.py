"""Dense disc packings by PFC's bonded-material genesis (Potyondy & Cundall 2004), run on the C++
engine: random placement at half size inside a vessel of four frictionless walls, radius
expansion in stages, an isotropic stress installed by a uniform radius multiplier, and floaters
(discs with fewer than 3 contacts) enlarged until at most 1 % remain.

Python only orchestrates: the engine steps in chunks of hundreds of steps.
"""

from __future__ import annotations

import itertools
import os
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.spatial import cKDTree
from tqdm import tqdm

from gbmpp.engine import MAX_THREADS, Simulation
from gbmpp.genesis.overlaps import stiffen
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


def check_threads(threads: object) -> None:
    """None (all cores) or an integer in [1, MAX_THREADS]; else a ValueError naming `threads`."""
    if threads is not None:
        integer("threads", threads, 1, MAX_THREADS)


@dataclass
class Packing:
    """A packed assembly in the box [0, width] × [0, height] (m)."""

    positions: np.ndarray  # (N, 2) m
    radii: np.ndarray  # (N,) m
    width: float
    height: float
    stress: tuple[float, float]  # Pa, (σ_xx, σ_yy) on the vessel walls, compression +
    n_floaters: int
    mean_contacts: float  # contacts per disc (disc–disc counted for both, disc–wall once)
    steps: int
    stage_steps: dict[str, int]  # steps spent in each stage of the procedure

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
        }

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
        )

    @property
    def porosity(self) -> float:
        """2D porosity 1 − Σπr²/(width·height) (overlaps neglected: they are ~1e-6 r)."""
        return 1.0 - float(np.sum(np.pi * self.radii**2)) / (self.width * self.height)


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


def _wall_stress(sim: Simulation, width: float, height: float) -> tuple[float, float]:
    f = np.abs(sim.wall_forces())  # walls 0, 1: left, right; 2, 3: bottom, top
    return (0.5 * (f[0, 0] + f[1, 0]) / height, 0.5 * (f[2, 1] + f[3, 1]) / width)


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


def _wedge_all(
    centres: np.ndarray,
    radii: np.ndarray,
    p0: np.ndarray,
    r0: np.ndarray,
    normals: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Discs tangent to three members (Apollonius, externally), batched: centres (B, 3, 2),
    radii (B, 3); Newton on |p − c_k| − r_k = ρ from (p0 (B, 2), r0 (B,)). A member with a
    non-zero row in `normals` (B, 3, 2) is a wall line through c_k with that unit normal
    pointing to the discs: its condition is (p − c_k)·n_k = ρ. Returns p (B, 2), ρ (B,) and a
    (B,) converged flag."""
    if normals is None:
        normals = np.zeros_like(centres)
    wall = np.any(normals != 0, axis=2)  # (B, 3)
    p, rho = p0.astype(float).copy(), r0.astype(float).copy()
    ok = np.ones(len(p), dtype=bool)

    def residual(p: np.ndarray, rho: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        d = p[:, None, :] - centres  # (B, 3, 2)
        dist = np.linalg.norm(d, axis=2)
        dist = np.where(dist > 0, dist, 1.0)
        along = np.einsum("bkj,bkj->bk", d, normals)
        f = np.where(wall, along, dist - radii) - rho[:, None]
        grad = np.where(wall[:, :, None], normals, d / dist[:, :, None])
        return f, grad, dist

    for _ in range(30):
        f, grad, dist = residual(p, rho)
        ok &= np.all((dist > 0) | wall, axis=1)
        jac = np.concatenate([grad, -np.ones((len(p), 3, 1))], axis=2)
        det_ok = np.abs(np.linalg.det(jac)) > 1e-12
        ok &= det_ok
        jac[~det_ok] = np.eye(3)
        delta = np.linalg.solve(jac, -f[:, :, None])[:, :, 0]
        p += delta[:, :2]
        rho += delta[:, 2]
        if np.all(np.max(np.abs(delta), axis=1) < 1e-12 * r0):
            break
    # converged means tangent to all three, to 1e-9 of the radius
    f, _, _ = residual(p, rho)
    tangent = np.max(np.abs(f), axis=1) < 1e-9 * r0
    return p, rho, ok & tangent & np.all(np.isfinite(p), axis=1) & np.isfinite(rho)


def _fix_floaters(sim: Simulation, floaters: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> int:
    """Wedge each floater into its cage: move it and grow it (never shrink, at most 1.6×) so that
    it just touches three of its 8 nearest neighbours and its nearest wall, and overlaps nothing
    else, which loads the network far less than growing it in place. Returns how many were
    wedged."""
    pos = np.array(sim.positions)
    r = np.array(sim.radii)
    n, nf = len(pos), len(floaters)
    k = min(n, 12)
    _, idx = cKDTree(pos).query(pos[floaters], k=k)
    idx = idx[:, 1:]  # (F, k − 1), the floater itself dropped (it is its own nearest)
    # The nearest vessel wall can be a cage member too: it is appended after the real discs,
    # one member per floater (a point on the wall line and its inward normal)
    wall_n = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
    wall_d = np.column_stack(
        [
            pos[floaters, 0] - lo[0],
            hi[0] - pos[floaters, 0],
            pos[floaters, 1] - lo[1],
            hi[1] - pos[floaters, 1],
        ]
    )
    near_wall = np.argmin(wall_d, axis=1)
    foot = pos[floaters] - wall_d[np.arange(nf), near_wall][:, None] * wall_n[near_wall]
    pos_all = np.vstack([pos, foot])
    r_all = np.concatenate([r, np.zeros(nf)])
    normal_all = np.vstack([np.zeros_like(pos), wall_n[near_wall]])
    # the wall right after the 8 nearest discs: among the cage candidates
    idx = np.column_stack([idx[:, :8], n + np.arange(nf), idx[:, 8:]])
    m = min(9, idx.shape[1])
    trios = np.array([t for t in itertools.combinations(range(m), 3)])  # (T, 3)
    nt = len(trios)
    members = idx[:, trios]  # (F, T, 3)
    p, rho, ok = _wedge_all(
        pos_all[members].reshape(-1, 3, 2),
        r_all[members].reshape(-1, 3),
        np.repeat(pos[floaters], nt, axis=0),
        np.repeat(r[floaters], nt),
        normal_all[members].reshape(-1, 3, 2),
    )
    p, rho, ok = p.reshape(nf, nt, 2), rho.reshape(nf, nt), ok.reshape(nf, nt)
    r_f, x_f = r[floaters][:, None], pos[floaters][:, None, :]
    ok &= (rho >= r_f) & (rho <= 1.6 * r_f) & (np.linalg.norm(p - x_f, axis=2) <= 1.5 * r_f)
    # inside the vessel (a wall member is tangent: allow its round-off)
    ok &= np.minimum(np.min(p - lo, axis=2), np.min(hi - p, axis=2)) >= rho * (1 - 1e-9)
    # no overlap with the other nearest discs (the trio itself is tangent; walls: above)
    disc_idx = np.where(idx < n, idx, 0)
    gaps = (
        np.linalg.norm(p[:, :, None, :] - pos[disc_idx][:, None, :, :], axis=3)
        - r[disc_idx][:, None, :]
        - rho[:, :, None]
    )  # (F, T, k)
    gaps[:, :, idx[0] >= n] = np.inf  # the wall column (checked against the vessel above)
    in_trio = np.zeros((nt, idx.shape[1]), dtype=bool)
    in_trio[np.arange(nt)[:, None], trios] = True
    ok &= np.all((gaps >= -1e-12 * r_f[:, :, None]) | in_trio[None], axis=2)
    rho = np.where(ok, rho, np.inf)
    best = np.argmin(rho, axis=1)
    found = np.flatnonzero(np.isfinite(rho[np.arange(nf), best]))
    # accept one at a time against everything accepted so far: neighbouring floaters must not
    # be wedged into the same hole, and a moved disc must clear discs beyond its 11 nearest
    tree = cKDTree(pos)
    reach = 2.0 * r.max()
    moved = np.zeros(len(pos), dtype=bool)
    wedged = 0
    for f in found:
        i = floaters[f]
        # contacts at about the genesis overlap; against a wall 10× less, since the wall stress
        # was just brought to σ0 and the genesis overlap there would raise it again
        grow = 1e-7 if np.any(idx[f, trios[best[f]]] >= n) else 1e-6
        new_p, new_r = p[f, best[f]], rho[f, best[f]] * (1 + grow)
        near = np.array(tree.query_ball_point(new_p, new_r + reach), dtype=np.int64)
        near = near[near != i]
        trio = idx[f, trios[best[f]]]
        trio = trio[trio < n]  # a wall member is no disc
        others = near[~np.isin(near, trio) | moved[near]]
        if len(others) and np.any(
            np.linalg.norm(pos[others] - new_p, axis=1) - r[others] < new_r * (1 - 1e-5)
        ):
            continue
        if np.any(moved[trio]):  # a cage member moved: its tangency no longer holds
            continue
        pos[i], r[i] = new_p, new_r
        moved[i] = True
        wedged += 1
    sim.positions[:] = pos
    sim.set_radii(r)
    sim.velocities[floaters] = 0.0
    return wedged


def pack_box(
    width: float,
    height: float,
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
    threads: int | None = None,
    progress: bool = False,
    label: str = "packing",
) -> Packing:
    """Pack discs of the given radii in a width × height vessel at `isotropic_stress` (Pa).

    emod, kratio: linear contact stiffness (deformability method) used while packing, friction 0.
    stress_tolerance: relative band on the mean wall stress (the spec is 5 %).
    packing_stiffness: the contacts' stiffness while packing, as a fraction of emod's; below 1
    the packing's overlaps are then scaled to emod's contacts at the same forces (the stress
    stays; docs/theory.md, "Fine packing").
    The vessel keeps its size; the stress is set by the radii. Deterministic for a seed,
    whatever the thread count (default: all cores).
    """
    check_threads(threads)
    finite_positive("emod", emod)  # before the stiffness bound divides by it
    finite_positive("isotropic_stress", isotropic_stress)
    check_packing_stiffness(packing_stiffness, emod, isotropic_stress)
    rng = np.random.default_rng(seed)
    r = np.asarray(radii, dtype=float).copy()
    n = len(r)
    start = 0.5
    pos = np.column_stack(
        [rng.uniform(start * r, width - start * r), rng.uniform(start * r, height - start * r)]
    )
    sim = Simulation(damping=0.7, thickness=thickness, num_threads=threads or os.cpu_count() or 1)
    sim.add_discs(pos, start * r, density)
    # neighbours close in memory: the random placement would make every step cache-bound (the
    # packing is returned in the input order all the same)
    sim.sort_spatially()
    r = np.array(sim.radii) / start  # in the new row order (exact: start is a power of 2)
    contact_emod, emod = emod, emod * packing_stiffness
    sim.set_linear(emod=emod, kratio=kratio, fric=0.0)
    sim.track_energy = False  # not needed here, and it costs time every step
    sim.add_wall((0.0, 0.0), (1.0, 0.0))
    sim.add_wall((width, 0.0), (-1.0, 0.0))
    sim.add_wall((0.0, 0.0), (0.0, 1.0))
    sim.add_wall((0.0, height), (0.0, -1.0))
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
    if packing_stiffness == 1.0:  # soft contacts end the expansion near σ0: no need
        relax(1e-4, 40 * CHUNK)
    grow = 0.5 * isotropic_stress / (2.0 * emod)
    for _ in range(STRESS_REDUCTIONS):
        sigma = float(np.mean(_wall_stress(sim, width, height)))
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
        relax(min(1e-2, stress_tolerance / 30), STRESS_RELAX_STEPS)  # 1e-3 for the default 3 %
    stages["stress"] = relax.steps - sum(stages.values())
    sigma = float(np.mean(_wall_stress(sim, width, height)))
    if abs(sigma / isotropic_stress - 1) >= stress_tolerance:  # the reductions did not settle it
        warnings.warn(
            f"{label} (seed {seed}): the mean wall stress is {sigma:.4g} Pa after "
            f"{STRESS_REDUCTIONS} radius reductions, not within {100 * stress_tolerance:.3g} % "
            "of isotropic_stress = "
            f"{isotropic_stress:.4g} Pa; the packing is kept (its stress is in the summary)",
            stacklevel=2,
        )
    if packing_stiffness < 1.0:  # the same forces on the contacts the specimen will have
        stiffen(sim, width, height, packing_stiffness, contact_emod, kratio, label)
    # 3. floaters: wedge each into its cage (moved and grown to touch three neighbours); the few
    #    that cannot be wedged (against a wall, no fitting cage) are left. This is the last step
    #    before bonding: relaxing a near-jamming packing afterwards turns other discs into
    #    rattlers (docs/theory.md, "Figures behind the code")
    for _ in range(6):  # later passes take the ones refused for a neighbour wedged before
        floaters = np.flatnonzero(_contact_counts(sim) < MIN_CONTACTS)
        if len(floaters) <= 0.01 * n:
            break
        if _fix_floaters(sim, floaters, np.zeros(2), np.array([width, height])) == 0:
            break
        sim.refresh()
    bar.close()
    counts = _contact_counts(sim)
    back = np.argsort(np.array(sim.tags))  # rows were sorted in space: return the input order
    return Packing(
        positions=np.array(sim.positions)[back],
        radii=np.array(sim.radii)[back],
        width=width,
        height=height,
        stress=_wall_stress(sim, width, height),
        n_floaters=int(np.count_nonzero(counts < MIN_CONTACTS)),
        mean_contacts=float(counts.mean()),
        steps=relax.steps,
        stage_steps=stages,
    )
