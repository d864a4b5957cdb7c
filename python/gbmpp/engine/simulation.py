"""The Python face of the engine: a thin class over ``gbmpp._core.Simulation``.

State arrays (``positions``, ``velocities``, ...) are zero-copy numpy views of the engine's
memory: writing through a writeable view changes the simulation. Views taken before particles
are added or removed keep pointing at the old (retired, still valid) memory, so take them again.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from gbmpp import _core
from gbmpp._core import SimulationError, has_openmp, source_commit
from gbmpp.engine.convert import ArrayLike, as_column, as_vec2, real
from gbmpp.engine.linking import LinkTables
from gbmpp.engine.sharing import PROCESS_SHARE
from gbmpp.util.validate import finite_positive, float_array, integer, tag_array

__all__ = [
    "MAX_STEPS",
    "MAX_THREADS",
    "SOURCE_COMMIT",
    "Simulation",
    "SimulationError",
    "has_openmp",
]

# the git commit the compiled engine was built from ("-dirty": with uncommitted changes;
# "unknown": built without git)
SOURCE_COMMIT: str = source_commit

MAX_THREADS = 4096  # far beyond any machine this runs on: a larger count is a typo
MAX_STEPS = 2**62  # the engine counts steps in 64 bits


def _view(name: str, doc: str) -> property:
    """A read property returning the core's numpy view `name` (taken anew at every access:
    views taken before discs are added or removed point at retired memory)."""
    return property(lambda self: getattr(self._core, name), doc=doc)


class Simulation(LinkTables):
    """A 2D discrete-element simulation of discs, straight walls and (later) bonds.

    Args:
        thickness: out-of-plane disc thickness t [m] (mass = ρ·π·R²·t).
        damping: local (Cundall) damping α in [0, 1); 0.7 is the PFC rock default.
        gravity: body acceleration (gx, gy) [m/s²].
        num_threads: OpenMP threads (default 1); results are identical for any count.
        share_cores: instead of a fixed count, step with the cores other gbmpp processes leave
            free, read again between ``run`` calls (gbmpp.engine.sharing); setting
            ``num_threads`` later fixes the count.
    """

    def __init__(
        self,
        *,
        thickness: float = 1.0,
        damping: float = 0.7,
        gravity: ArrayLike = (0.0, 0.0),
        num_threads: int | None = None,
        share_cores: bool = False,
    ) -> None:
        if share_cores and num_threads is not None:
            raise ValueError(
                f"num_threads = {num_threads} with share_cores = True is not allowed: "
                "a shared simulation picks its own count (give one or the other)"
            )
        self._core = _core.Simulation()
        self._core.thickness = real("thickness", thickness)
        self._core.damping = real("damping", damping)
        self._core.gravity = as_vec2(gravity, "gravity")
        self._sharing = bool(share_cores)
        if num_threads is not None:
            self.num_threads = num_threads
        elif self._sharing:
            self._core.num_threads = PROCESS_SHARE.refresh(1, True, force=True)

    # ------------------------------------------------------------------ building
    def add_discs(self, positions: ArrayLike, radius: ArrayLike, density: ArrayLike) -> np.ndarray:
        """Append discs. ``positions`` (N, 2) m; ``radius`` and ``density`` (kg/m³) scalars or (N,).

        Returns the (N,) tags of the new discs.
        """
        pos = float_array("positions", positions)
        if pos.ndim == 1 and pos.shape == (2,):
            pos = pos.reshape(1, 2)
        if pos.ndim != 2 or pos.shape[1] != 2:
            raise ValueError(f"positions must have shape (N, 2), got shape {pos.shape}")
        n = pos.shape[0]
        r = as_column(radius, n, "radius")
        rho = as_column(density, n, "density")
        first = self._core.add_discs(np.ascontiguousarray(pos), r, rho)
        return np.arange(first, first + n, dtype=np.int64)

    def add_wall(
        self,
        point: ArrayLike,
        normal: ArrayLike,
        velocity: ArrayLike = (0.0, 0.0),
        fric: float = 0.0,
    ) -> int:
        """Add an infinite straight wall through ``point`` whose ``normal`` points at the discs.

        The wall moves at the prescribed ``velocity`` [m/s]; ``fric`` is the disc–wall friction.
        Returns the wall index.
        """
        return self._core.add_wall(
            as_vec2(point, "point"),
            as_vec2(normal, "normal"),
            as_vec2(velocity, "velocity"),
            real("fric", fric),
        )

    def set_linear(
        self,
        *,
        kn: float | None = None,
        ks: float | None = None,
        emod: float | None = None,
        kratio: float | None = None,
        fric: float = 0.0,
    ) -> None:
        """Linear contact model (PFC ``linear``): give ``kn``/``ks`` [N/m], or ``emod`` [Pa] and
        ``kratio`` for the deformability method (kn = 2·min(R1,R2)·t·E*/(R1+R2), ks = kn/κ*)."""
        direct = kn is not None or ks is not None
        deform = emod is not None or kratio is not None
        if direct == deform:
            raise ValueError(
                "set_linear needs either kn (and ks) or emod and kratio, not both and not neither"
            )
        if direct:
            if kn is None:
                raise ValueError("kn is missing: give kn (N/m, > 0) with ks")
            self._core.set_linear_direct(
                real("kn", kn), real("ks", 0.0 if ks is None else ks), real("fric", fric)
            )
        else:
            if emod is None or kratio is None:
                raise ValueError("the deformability method needs both emod (Pa) and kratio")
            self._core.set_linear_deformability(
                real("emod", emod), real("kratio", kratio), real("fric", fric)
            )

    def set_radii(self, radius: ArrayLike) -> None:
        """Set every disc's radius [m] (N,); masses and inertias follow."""
        self._core.set_radii(as_column(radius, self.n_particles, "radius"))

    def set_density(self, density: ArrayLike) -> None:
        """Set every disc's density [kg/m³] (scalar or (N,)); masses and inertias follow."""
        self._core.set_density(as_column(density, self.n_particles, "density"))

    def servo_wall(self, wall: int, force: float, vmax: float, gain: float = 0.5) -> None:
        """Servo-control a wall (PFC ``wall servo``): each step its normal velocity becomes
        v = gain·(force − push)/(Σk_n·Δt), capped at ``vmax`` [m/s], where push [N] is how hard
        the particles push it back along its normal. ``force`` = σ_target × length × thickness."""
        self._core.set_wall_servo(
            int(wall),
            True,
            real("servo force", force),
            real("servo vmax", vmax),
            real("servo gain", gain),
        )

    def stop_servo(self, wall: int) -> None:
        """End servo control of a wall and stop it."""
        self._core.set_wall_servo(int(wall), False)

    def clear_walls(self) -> None:
        """Remove every wall (e.g. the genesis vessel)."""
        self._core.clear_walls()

    def force_ratio(self) -> float:
        """Equilibrium measure: mean |unbalanced force| of the free particles over the mean
        |force| of the active contacts, bonds and joints (PFC's ratio-average)."""
        return self._core.force_ratio()

    def set_wall_velocity(self, wall: int, velocity: ArrayLike) -> None:
        self._core.set_wall_velocity(int(wall), as_vec2(velocity, "velocity"))

    def fix(self, rows: ArrayLike, *, vx: bool = True, vy: bool = True, spin: bool = True) -> None:
        """Prescribe the velocity components of the given particle rows (they keep their value)."""
        flags = (1 if vx else 0) | (2 if vy else 0) | (4 if spin else 0)
        self._core.set_fixity(tag_array("rows", rows), flags)  # whole numbers, as tags are

    def remove(self, mask: ArrayLike) -> None:
        """Remove the particles where ``mask`` (N,) is true."""
        m = np.asarray(mask)
        if m.dtype != np.bool_:
            raise ValueError(
                f"mask must be a boolean array of shape ({self.n_particles},), got {m.dtype}"
            )
        self._core.remove(m)

    # ------------------------------------------------------------------ parameters
    @property
    def damping(self) -> float:
        return self._core.damping

    @damping.setter
    def damping(self, alpha: float) -> None:
        self._core.damping = real("damping", alpha)

    @property
    def thickness(self) -> float:
        """Out-of-plane thickness t of every disc [m] (fixed at construction)."""
        return self._core.thickness

    @property
    def safety(self) -> float:
        """Automatic timestep = safety × the stability limit; in (0, 1]."""
        return self._core.safety

    @safety.setter
    def safety(self, s: float) -> None:
        self._core.safety = real("safety", s)

    @property
    def track_energy(self) -> bool:
        """Accumulate work, dissipation and strain energy every step. It costs time (bench/
        RESULTS.md gives the figure) and changes no motion: leave it off unless the energies
        are read."""
        return self._core.track_energy

    @track_energy.setter
    def track_energy(self, on: bool) -> None:
        self._core.track_energy = bool(on)

    @property
    def num_threads(self) -> int:
        return self._core.num_threads

    @num_threads.setter
    def num_threads(self, n: int) -> None:
        self._core.num_threads = integer("threads", n, 1, MAX_THREADS)
        self._sharing = False  # a count given is kept

    @property
    def shares_cores(self) -> bool:
        """Whether the thread count follows the cores other gbmpp runs leave free."""
        return self._sharing

    @property
    def timestep(self) -> float:
        """Timestep of the next step [s] (automatic unless set)."""
        return self._core.timestep()

    @timestep.setter
    def timestep(self, dt: float) -> None:
        """Set a fixed timestep [s]; 0 restores the automatic one. Above the limit: ValueError."""
        self._core.set_timestep(real("timestep", dt))

    def sort_spatially(self) -> None:
        """Reorder the particle rows along a Morton curve so neighbours sit close in memory (the
        step then hits the cache; bench/RESULTS.md gives the speed-up against N). Tags, contact
        history, bonds and joints are kept; rows change, so take row indices and views again."""
        self._core.sort_spatially()

    def refresh(self) -> None:
        """Bring the neighbour lists and forces up to date without stepping."""
        self._core.refresh()

    def stability_limit(self) -> float:
        """Lower bound of the critical timestep of the current contacts [s] (Gershgorin)."""
        return self._core.stability_limit()

    def unit_mass_stiffness(self) -> np.ndarray:
        """(N, 3) N/m: the Gershgorin rows of the current springs (DOFs x, y, θ) as if every disc
        had unit mass, θ weighed in radii; 0 for a fixed DOF. Disc k alone would be stable below
        2·√(m_k / its largest row), what density scaling equalises
        (gbmpp.engine.density_scaling)."""
        return np.asarray(self._core.unit_mass_stiffness())

    @property
    def timestep_flags(self) -> tuple[int, float]:
        """(list rebuilds at which a fixed timestep was above the new stability limit, the
        largest timestep/limit ratio seen). Each stops the run with a SimulationError (the state
        of the last good step is kept) and restores the automatic timestep: how far below the
        true critical timestep the bound is depends on the contacts, so no excess is trusted
        (docs/theory.md, "Stability limit and timestep")."""
        return int(self._core.timestep_exceedances), float(self._core.max_timestep_ratio)

    @property
    def skin(self) -> float:
        return self._core.skin

    @skin.setter
    def skin(self, s: float) -> None:
        self._core.skin = real("skin", s)

    # ------------------------------------------------------------------ running
    def run(self, n_steps: int) -> None:
        """Advance ``n_steps`` timesteps in C++ (the GIL is released). First, at most once a
        second, the process's heartbeat in the core-sharing registry, and a shared simulation's
        new thread count."""
        n = integer("n_steps", n_steps, 0, MAX_STEPS)
        self._take_share()
        self._core.run(n)

    def _take_share(self) -> None:
        """The heartbeat, and a shared simulation's new thread count (gbmpp.engine.sharing)."""
        threads = PROCESS_SHARE.refresh(self._core.num_threads, self._sharing)
        if threads != self._core.num_threads:
            self._core.num_threads = threads

    def minimize(self, force_ratio_tol: float, max_steps: int, check_every: int = 250) -> int:
        """Step towards a static equilibrium with FIRE (Bitzek et al. 2006) at the current
        timestep, local damping off meanwhile: until force_ratio() < force_ratio_tol at a check
        (every ``check_every`` steps) or ``max_steps``. Returns the steps taken. Whether it
        needs fewer steps than damping depends on the scene (docs/theory.md, "Fine packing").
        FIRE's energy removal is not booked in energy(). The sharing registry is read first,
        as for run."""
        tol = finite_positive("force_ratio_tol", force_ratio_tol)
        n = integer("max_steps", max_steps, 0, MAX_STEPS)
        every = integer("check_every", check_every, 1, MAX_STEPS)
        self._take_share()
        return int(self._core.minimize(tol, n, every))

    @property
    def step(self) -> int:
        return self._core.step

    @property
    def time(self) -> float:
        return self._core.time

    @property
    def n_particles(self) -> int:
        return self._core.n_particles

    @property
    def n_rebuilds(self) -> int:
        """Neighbour-list rebuilds so far."""
        return self._core.n_rebuilds

    # ------------------------------------------------------------------ state views
    # zero-copy views of the engine's arrays, one row per disc (rows change at a spatial sort
    # or a removal; tags do not); writing through a writeable view changes the simulation
    positions = _view("positions", "(N, 2) m, centre positions, writeable view.")
    velocities = _view("velocities", "(N, 2) m/s, velocities at t − Δt/2, writeable view.")
    spins = _view("spins", "(N,) rad/s, angular velocities at t − Δt/2, writeable view.")
    rotations = _view("rotations", "(N,) rad, rotation angles, writeable view.")
    forces = _view("forces", "(N, 2) N, resultant forces at t, read-only view.")
    moments = _view("moments", "(N,) N·m, resultant moments at t, read-only view.")
    radii = _view("radii", "(N,) m, read-only view (use set_radii).")
    masses = _view("masses", "(N,) kg, read-only view.")
    densities = _view("densities", "(N,) kg/m³, read-only view (use set_density).")
    inertias = _view("inertias", "(N,) kg·m², moments of inertia about the disc axis, read-only.")
    grains = _view("grains", "(N,) int32 grain id per disc, −1 for none, writeable view.")
    minerals = _view("minerals", "(N,) int32 mineral id per disc, −1 for none, writeable view.")
    tags = _view("tags", "(N,) int64 stable particle tags, read-only view.")
    fixity = _view("fixity", "(N,) uint8 fixity bits (1 vx, 2 vy, 4 spin), read-only (use fix).")

    # ------------------------------------------------------------------ outputs
    def energy(self) -> dict[str, float]:
        """Energies [J]: kinetic and strain at the last velocity update; work and dissipation
        totals since the start."""
        return dict(self._core.energy())

    def wall_forces(self) -> np.ndarray:
        """(n_walls, 2) N, force the particles exert on each wall."""
        return self._core.wall_forces()

    def wall(self, index: int) -> dict:
        """State of one wall: point, normal, velocity, force [N], fric, contact_stiffness [N/m],
        n_active (its disc contacts), servo (on or off)."""
        return dict(self._core.wall_state(int(index)))

    def contacts(self) -> dict[str, np.ndarray]:
        """Copy of the disc–disc contact table (rows i < j; fn compression-positive)."""
        return dict(self._core.contacts())

    def wall_contacts(self) -> dict[str, np.ndarray]:
        """Copy of the disc–wall contact table: particle row, wall index, fn, fs [N]."""
        return dict(self._core.wall_contacts())

    # ------------------------------------------------------------------ files
    def save_checkpoint(
        self, path: str | Path, datasets: Mapping[str, np.ndarray], attributes: Mapping[str, str]
    ) -> Path:
        """Write the whole engine state (group ``engine/``) with the caller's datasets and
        string attributes to one HDF5 file, atomically (a temporary file, then a rename)."""
        _core.checkpoint_write(str(path), self._core, dict(datasets), dict(attributes))
        return Path(path)

    def load_checkpoint(self, path: str | Path) -> tuple[dict[str, np.ndarray], dict[str, str]]:
        """Replace this simulation's state by the one in a file written by save_checkpoint;
        returns the caller's (datasets, attributes). A damaged file raises ValueError naming
        what is wrong and leaves the simulation as it was."""
        return _core.checkpoint_read(str(path), self._core)
