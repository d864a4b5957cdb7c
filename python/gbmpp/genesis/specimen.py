"""A grain-based specimen: a bonded fine packing overlaid with polygonal grains. Contacts inside a
grain get that mineral's link (a parallel bond or a flat joint); contacts across grains get the
rock's grain-boundary link: a smooth joint whose normal is the normal of the grain edge the
centre line crosses (the nearest shared edge otherwise), or a flat joint."""

from __future__ import annotations

import math
import numbers
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gbmpp.engine import FlatJoint, Simulation
from gbmpp.genesis.boundaries import joint_normals, microcracked
from gbmpp.genesis.cache import cached_pack_box, rock_packing_inputs
from gbmpp.genesis.geometry import Outline, containing_polygon
from gbmpp.genesis.grains import METHODS, GrainStructure, build_grains
from gbmpp.genesis.packing import Packing, check_threads, uniform_radii
from gbmpp.genesis.relaxation import relax_specimen
from gbmpp.genesis.vessel import POLYGON_SIDES, Vessel
from gbmpp.rocks import LinearContact, Rock
from gbmpp.rocks.heterogeneity import design_heterogeneity, realised_heterogeneity

SHAPES = ("rectangle", "disc")
# the fine packing's vessel: "box" (PFC's material vessel, a disc cut from its bounding square)
# or "polygon" (a disc only: a regular polygon around it, docs/theory.md "Fine packing")
VESSELS = ("box", "polygon")
POLYGON_STREAM = 2  # the polygon's radii come from the stream (seed, 2): the other draws stay
# the lab specimens' default size, m: a 50 × 100 mm UCS or biaxial prism (ISRM's 1:2, at the
# 50 mm of a PFC2D LdB specimen) and a 50 mm Brazilian disc
DEFAULT_WIDTH = 0.05
DEFAULT_HEIGHT = 0.10
DEFAULT_DIAMETER = 0.05
BOND_GAP = 1e-5  # × R_min: pairs closer than this get a bond or joint (PFC "bond gap")
# make_specimen's stages, in order, as Specimen.timings names them
GENESIS_STAGES = ("fine packing", "grains", "ownership", "links", "relaxation")
MAX_PARTICLES = 5e6  # beyond this the genesis runs for days: most likely a unit slip


@dataclass
class Specimen:
    """A bonded GBM specimen ready for a lab test (walls not yet added)."""

    rock: Rock
    outline: Outline
    seed: int
    sim: Simulation
    grains: GrainStructure
    packing: Packing
    particle_grain: np.ndarray  # (N,) grain index per disc
    particle_mineral: np.ndarray  # (N,) mineral index per disc
    n_bonds: int
    n_joints: int
    n_centre_line_normals: int  # joints whose grain edge was unusable (along the centre line)
    n_microcracked_joints: int = 0  # joints that start unbonded (rock.microcrack_fraction)
    heterogeneity: dict[str, dict[str, float]] = field(default_factory=dict)
    grain_seed: int | None = None  # the grain structure's seed (None: not recorded, older files)
    # s of wall time per genesis stage (GENESIS_STAGES; empty for a specimen read from a file).
    # Not in summary(): it varies from run to run where the specimen does not
    timings: dict[str, float] = field(default_factory=dict)

    @property
    def n_particles(self) -> int:
        return self.sim.n_particles

    @property
    def n_grains(self) -> int:
        return self.grains.n_grains

    @property
    def heterogeneity_index(self) -> float:
        """gbmpp's H = s/d̄ of the realised grains."""
        return self.heterogeneity["realised"]["H"]

    @property
    def mean_grain_size(self) -> float:
        """Realised rock mean grain size d̄ = Σ(φᵢ/d̄ᵢ)/Σ(φᵢ/d̄ᵢ²), m."""
        return self.heterogeneity["realised"]["mean_grain_size_m"]

    def area_fractions(self) -> dict[str, dict[str, float]]:
        """Requested against realised area fraction per mineral."""
        real = self.grains.area_fractions(len(self.rock.minerals))
        return {
            m.name: {"requested": m.fraction, "realised": float(real[k])}
            for k, m in enumerate(self.rock.minerals)
        }

    def summary(self) -> dict[str, Any]:
        return {
            "rock": self.rock.name,
            "shape": self.outline.kind,
            "width_m": self.outline.width,
            "height_m": self.outline.height,
            "seed": self.seed,
            "grain_seed": self.grain_seed,
            "n_particles": self.n_particles,
            "n_grains": self.n_grains,
            "n_bonds": self.n_bonds,
            "n_joints": self.n_joints,
            "n_microcracked_joints": self.n_microcracked_joints,
            "porosity": self.packing.porosity,
            "genesis_stress_pa": list(self.packing.stress),
            "floaters": self.packing.n_floaters,
            "contacts_per_particle": self.packing.mean_contacts,
            "heterogeneity": self.heterogeneity,
            "area_fractions": self.area_fractions(),
        }


def _draws(
    rock: Rock, outline: Outline, seed: int, polygon: bool = False
) -> tuple[np.ndarray, dict[str, Any], int]:
    """The genesis's draws from `seed`, in order: the fine packing's radii (n,), m, its
    pack_box inputs, then the grain structure's seed. A polygon vessel's radii (its own count)
    come from a stream of their own, so that its packing seed and grains are the box's."""
    rng = np.random.default_rng(seed)
    radii = uniform_radii(
        outline.width * outline.height, rock.porosity, rock.radius_min, rock.radius_max, rng
    )
    inputs = rock_packing_inputs(rock, rng)
    if rock.packing_stiffness != 1:  # the fine packing's alone (the grains keep theirs); absent
        inputs["packing_stiffness"] = rock.packing_stiffness  # at 1: the keys of earlier caches
    grain_seed = int(rng.integers(2**31))
    if polygon:
        own = np.random.default_rng([seed, POLYGON_STREAM])
        area = Vessel.polygon(outline.width).area
        radii = uniform_radii(area, rock.porosity, rock.radius_min, rock.radius_max, own)
    return radii, inputs, grain_seed


def default_grain_seed(rock: Rock, seed: int, width: float, height: float) -> int:
    """The grain seed make_specimen draws for `rock` and `seed` on a specimen whose outline's
    bounding box is width × height (m; a disc: diameter × diameter). Pass it as grain_seed with
    another rock (another radius_min) to keep these grains."""
    return _draws(rock, Outline.rectangle(float(width), float(height)), seed)[2]


def _check_seed(name: str, value: object, also: str = "") -> None:
    """A seed is an integer >= 0 (not a bool); `also` names what else the caller allows."""
    if not (isinstance(value, int | np.integer) and not isinstance(value, bool) and value >= 0):
        raise ValueError(f"{name} = {value!r} is not allowed: it must be {also}an integer >= 0")


def _check_size(name: str, value: float, rock: Rock) -> None:
    # bools are not lengths; a huge int would make math.isfinite raise OverflowError
    number = isinstance(value, numbers.Real) and not isinstance(value, bool | np.bool_)
    try:
        x = float(value) if number else math.nan
    except OverflowError:
        x = math.inf
    if not (math.isfinite(x) and x > 0):
        raise ValueError(f"{name} = {value!r} is not allowed: it must be a finite length > 0 m")
    d_max = max(m.grain_size.d_max for m in rock.minerals)
    if value < 3 * d_max:
        raise ValueError(
            f"{name} = {value} m is not allowed: it must be at least 3 of the largest "
            f"grains (3 × {d_max} m)"
        )


def make_specimen(
    rock: Rock,
    *,
    shape: str = "rectangle",
    width: float = DEFAULT_WIDTH,
    height: float = DEFAULT_HEIGHT,
    diameter: float = DEFAULT_DIAMETER,
    seed: int = 1,
    grain_seed: int | None = None,
    grain_method: str = "voids",
    threads: int | None = None,
    progress: bool = False,
    packing_cache: str | Path | None = None,
    vessel: str = "box",
) -> Specimen:
    """Build a GBM specimen of `rock`: a rectangle width × height (UCS, biaxial) or a disc of
    `diameter` (Brazilian), in m. Deterministic for a seed.

    packing_cache: a folder where the fine packing and the grain-disc packing are kept and looked
    up (gbmpp.genesis.cache): specimens that differ only in micro-parameters share both, and
    those that differ in grain sizes share the fine one. The specimen is the same with or
    without it.
    vessel: the fine packing's, "box" or (a disc only) "polygon", which packs 1/1.27 of the
    discs the box does; the grains are the box's either way (VESSELS)."""
    if not isinstance(rock, Rock):
        raise ValueError(
            f"rock = {rock!r} is not allowed: give a gbmpp.Rock (e.g. "
            "gbmpp.rocks.get('ldb-granite'))"
        )
    if not isinstance(shape, str) or shape not in SHAPES:
        raise ValueError(f"shape = {shape!r} is not allowed: use one of {SHAPES}")
    if not isinstance(vessel, str) or vessel not in VESSELS:
        raise ValueError(f"vessel = {vessel!r} is not allowed: use one of {VESSELS}")
    if vessel == "polygon" and shape != "disc":
        raise ValueError(f"vessel = 'polygon' is not allowed for shape = {shape!r}: a disc only")
    if not isinstance(grain_method, str) or grain_method not in METHODS:
        raise ValueError(f"grain method = {grain_method!r} is not allowed: use one of {METHODS}")
    _check_seed("seed", seed)
    if grain_seed is not None:
        _check_seed("grain_seed", grain_seed, "None or ")
    check_threads(threads)
    if shape == "rectangle":
        _check_size("width", width, rock)
        _check_size("height", height, rock)
        outline = Outline.rectangle(float(width), float(height))
    else:
        _check_size("diameter", diameter, rock)
        outline = Outline.disc(float(diameter))
    box_w, box_h = outline.width, outline.height
    mean_r2 = (rock.radius_min**2 + rock.radius_min * rock.radius_max + rock.radius_max**2) / 3
    n_expected = box_w * box_h * (1 - rock.porosity) / (np.pi * mean_r2)
    if n_expected > MAX_PARTICLES:
        raise ValueError(
            f"a {box_w} × {box_h} m specimen with radius_min = {rock.radius_min} m "
            f"needs {n_expected:.3g} discs: at most {MAX_PARTICLES:.0e} are allowed "
            "(check the units: metres)"
        )

    timings: dict[str, float] = {}
    mark = time.perf_counter()

    def lap(stage: str) -> None:
        nonlocal mark
        now = time.perf_counter()
        timings[stage] = now - mark
        mark = now

    # fine packing (the specimen's discs), then the disc cut for a Brazilian specimen
    radii, inputs, drawn = _draws(rock, outline, seed, vessel == "polygon")
    packing = cached_pack_box(
        packing_cache,
        box_w,
        box_h,
        radii,
        sides=POLYGON_SIDES if vessel == "polygon" else 0,
        **inputs,
        threads=threads,
        progress=progress,
        label="specimen packing",
    )
    pos, rad = packing.positions, packing.radii
    if shape == "disc":
        keep = outline.contains(pos)
        pos, rad = pos[keep], rad[keep]
    lap("fine packing")

    grain_seed = drawn if grain_seed is None else int(grain_seed)
    if not rock.grain_structure:  # a bonded-particle model: the outline is its only "grain"
        grains = single_grain(outline)
    else:
        grains = build_grains(
            rock,
            outline,
            seed=grain_seed,
            method=grain_method,
            progress=progress,
            threads=threads,
            packing_cache=packing_cache,
        )
    lap("grains")
    owner = containing_polygon(pos, grains.polygons)
    lost = np.flatnonzero(owner < 0)
    if len(lost):  # on the outline's edge, outside every clipped polygon: the nearest seed
        d2 = ((pos[lost, None, :] - grains.seeds[None, :, :]) ** 2).sum(axis=2)
        owner[lost] = np.argmin(d2 - grains.seed_radii[None, :] ** 2, axis=1)
    mineral = grains.mineral[owner]
    lap("ownership")

    sim = Simulation(damping=0.7, num_threads=threads, share_cores=threads is None)
    # the lab tests report no energies: skip their bookkeeping (the motion is identical, tested);
    # set spec.sim.track_energy = True to have them
    sim.track_energy = False
    first = sim.add_discs(pos, rad, np.array([rock.minerals[k].density for k in mineral]))[0]
    # rows along a Morton curve: neighbours close in memory (faster steps); the per-disc
    # arrays follow the new row order
    sim.sort_spatially()
    tags = np.array(sim.tags)
    order = tags - first
    pos, rad, owner, mineral = pos[order], rad[order], owner[order], mineral[order]
    set_contacts(sim, rock.contact)
    sim.grains[:] = owner
    sim.minerals[:] = mineral
    a, b = sim.pairs_within_gap(BOND_GAP * rock.radius_min)
    row = np.empty(tags.max() + 1, dtype=np.int64)
    row[tags] = np.arange(len(tags))
    ga, gb = owner[row[a]], owner[row[b]]
    inside = ga == gb
    n_bonds = 0
    for k, m in enumerate(rock.minerals):
        sel = inside & (mineral[row[a]] == k)
        if np.any(sel):
            n = int(sel.sum())
            factors = None if m.scatter.empty else m.scatter.factors(seed, "bond", k, n)
            if isinstance(m.bond, FlatJoint):
                n_bonds += sim.add_flat_joints(a[sel], b[sel], m.bond, factors=factors)
            else:
                n_bonds += sim.add_parallel_bonds(a[sel], b[sel], m.bond, factors)
    across = ~inside
    normals, fallback = joint_normals(
        grains, ga[across], gb[across], pos[row[a[across]]], pos[row[b[across]]]
    )
    cracked = microcracked(seed, rock.microcrack_fraction, ga[across], gb[across])
    scatter = rock.joint_scatter
    n_across = int(across.sum())
    joint_factors = None if scatter.empty else scatter.factors(seed, "joint", 0, n_across)
    if not np.any(across) or rock.joint is None:  # a BPM has no boundary
        n_joints = 0
    elif isinstance(rock.joint, FlatJoint):  # its interface turns with the centre line
        n_joints = sim.add_flat_joints(
            a[across],
            b[across],
            rock.joint,
            bonded=rock.joint.bonded & ~cracked,
            factors=joint_factors,
        )
    else:
        n_joints = sim.add_smooth_joints(
            a[across],
            b[across],
            rock.joint,
            normals,
            bonded=rock.joint.bonded & ~cracked,
            factors=joint_factors,
        )
    lap("links")
    # the vessel is gone: relax the locked-in genesis stress into the bonds
    relax_specimen(sim, rock.specimen_relaxation)
    lap("relaxation")

    spec = Specimen(
        rock,
        outline,
        seed,
        sim,
        grains,
        packing,
        owner,
        mineral,
        n_bonds,
        n_joints,
        fallback,
        int(cracked.sum()),
        grain_seed=grain_seed,
        timings=timings,
    )
    whole = ~grains.clipped
    # a BPM's grains are its discs: H over the disc diameters
    sizes, kinds = (
        (grains.equivalent_diameter[whole], grains.mineral[whole])
        if rock.grain_structure
        else (2 * rad, np.zeros(len(rad), dtype=int))
    )
    spec.heterogeneity = {
        "design": design_heterogeneity(rock),
        "realised": realised_heterogeneity(
            sizes, kinds, grains.area_fractions(len(rock.minerals)), len(rock.minerals)
        ),
    }
    return spec


def set_contacts(sim: Simulation, contact: LinearContact) -> None:
    """The linear contacts of `contact`'s convention (docs/theory.md, "Contact-stiffness
    conventions")."""
    if contact.convention == "pfc2d-3":  # per-ball k = 2tE_c, two in series: k_n = tE_c
        kn = sim.thickness * contact.emod
        sim.set_linear(kn=kn, ks=kn / contact.kratio, fric=contact.fric)
    else:
        sim.set_linear(emod=contact.emod, kratio=contact.kratio, fric=contact.fric)


def single_grain(outline: Outline) -> GrainStructure:
    """The grain structure of a bonded-particle model: one grain, the outline, of mineral 0
    (clipped: it is no grain whose size means anything)."""
    centre = outline.vertices.mean(axis=0)
    return GrainStructure(
        polygons=[outline.vertices.copy()],
        mineral=np.zeros(1, dtype=np.int64),
        area=np.array([outline.area]),
        clipped=np.ones(1, dtype=bool),
        edges={},
        seeds=centre.reshape(1, 2),
        seed_radii=np.zeros(1),
        outline=outline,
        method="none",
    )
