"""The link tables of a simulation: parallel bonds and smooth joints installed between tag pairs,
their state as numpy columns, and the crack log their failures write."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from gbmpp import _core
from gbmpp.engine.convert import ArrayLike, real
from gbmpp.engine.links import FlatJoint, ParallelBond, SmoothJoint
from gbmpp.engine.vocabulary import count_cracks
from gbmpp.util.validate import float_array, tag_array

# per-link factors a caller may give (property scatter: gbmpp.rocks.scatter): the link's tension
# and cohesion strengths and both its stiffnesses are multiplied by them
FACTOR_NAMES = ("tension", "cohesion", "stiffness")


def link_factors(factors: Mapping[str, ArrayLike] | None, n: int) -> dict[str, np.ndarray]:
    """(n,) factors per name of FACTOR_NAMES (ones where not given); each finite and > 0."""
    out = {name: np.ones(n) for name in FACTOR_NAMES}
    if factors is None:
        return out
    if not isinstance(factors, Mapping) or not set(factors) <= set(FACTOR_NAMES):
        raise ValueError(
            f"factors = {factors!r} is not allowed: give a mapping with keys from {FACTOR_NAMES}"
        )
    for name, value in factors.items():
        f = float_array(f"factors[{name!r}]", value)
        if f.shape != (n,):
            raise ValueError(
                f"factors[{name!r}] must have shape ({n},) (one per link), got {f.shape}"
            )
        bad = ~(np.isfinite(f) & (f > 0))
        if np.any(bad):
            k = int(np.flatnonzero(bad)[0])
            raise ValueError(
                f"factors[{name!r}][{k}] = {float(f[k])!r} is not allowed: every factor must "
                "be finite and > 0"
            )
        out[name] = f
    return out


def pair_tags(tags_a: ArrayLike, tags_b: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """The two (L,) tag arrays of L links, checked 1-D and equally long."""
    a, b = tag_array("tags_a", tags_a), tag_array("tags_b", tags_b)
    if a.shape != b.shape or a.ndim != 1:
        raise ValueError(f"tags_a {a.shape} and tags_b {b.shape} must be 1-D and equally long")
    return a, b


def bonded_states(bonded: ArrayLike | None, default: bool, n: int, what: str) -> np.ndarray:
    """(n,) uint8 start states, 1 bonded and 0 not: `default` for all, or `bonded`'s n bools."""
    if bonded is None:
        return np.full(n, 1 if default else 0, dtype=np.uint8)
    flags = np.asarray(bonded)
    if flags.shape != (n,) or flags.dtype != np.bool_:
        raise ValueError(
            f"bonded must be {n} bools (one per {what}), got shape {flags.shape} of {flags.dtype}"
        )
    return flags.astype(np.uint8)


class LinkTables:
    """Bond and joint methods of gbmpp.engine.Simulation (a base class of it)."""

    _core: _core.Simulation
    radii: np.ndarray

    def add_parallel_bonds(
        self,
        tags_a: ArrayLike,
        tags_b: ArrayLike,
        bond: ParallelBond,
        factors: Mapping[str, ArrayLike] | None = None,
    ) -> int:
        """Install parallel bonds between the tag pairs; they start unloaded. ``factors``, if
        given, maps ``tension``, ``cohesion`` and ``stiffness`` to (B,) per-bond multipliers of
        pb_ten, pb_coh and of both pb_kn and pb_ks (property scatter). Returns the count."""
        a, b = pair_tags(tags_a, tags_b)
        f = link_factors(factors, len(a))
        kn, ks = self._stiffness(bond, a, b)
        per_bond = [
            np.full(len(a), float(v))
            for v in (np.tan(np.radians(bond.pb_fa)), bond.pb_rmul, bond.pb_mcf)
        ]
        ten, coh = bond.pb_ten * f["tension"], bond.pb_coh * f["cohesion"]
        k = f["stiffness"]
        self._core.add_parallel_bonds(a, b, kn * k, ks * k, ten, coh, *per_bond)
        return len(a)

    def add_smooth_joints(
        self,
        tags_a: ArrayLike,
        tags_b: ArrayLike,
        joint: SmoothJoint,
        normals: ArrayLike,
        bonded: ArrayLike | None = None,
        factors: Mapping[str, ArrayLike] | None = None,
    ) -> int:
        """Install smooth joints between the tag pairs, with joint normals ``normals`` (J, 2) (or
        one (2,) normal for all): unit length not required, sign free (each is flipped to point
        from the first particle's side to the second's). Joints start unloaded; a joint pair
        never also gets a linear contact. ``bonded`` (J,) bools, if given, says per joint whether
        it starts bonded (sj_state 3) or unbonded (0) in place of ``joint.bonded``. ``factors``, if
        given, maps ``tension``, ``cohesion`` and ``stiffness`` to (J,) per-joint multipliers of
        sj_ten, sj_coh and of both sj_kn and sj_ks (property scatter). Returns the count."""
        a, b = pair_tags(tags_a, tags_b)
        nrm = float_array("normals", normals)
        if nrm.shape == (2,):
            nrm = np.tile(nrm, (len(a), 1))
        if nrm.shape != (len(a), 2):
            raise ValueError(f"normals must have shape ({len(a)}, 2) or (2,), got {nrm.shape}")
        n = len(a)
        f = link_factors(factors, n)
        kn, ks = self._stiffness(joint, a, b)

        def column(v: float) -> np.ndarray:
            return np.full(n, float(v))

        k = f["stiffness"]
        per_joint = [
            kn * k,
            ks * k,
            column(joint.sj_fric),
            column(np.tan(np.radians(joint.sj_da))),
            joint.sj_ten * f["tension"],
            joint.sj_coh * f["cohesion"],
            column(np.tan(np.radians(joint.sj_fa))),
            column(joint.sj_rmul),
        ]
        state = bonded_states(bonded, joint.bonded, n, "joint")
        self._core.add_smooth_joints(a, b, *per_joint, np.ascontiguousarray(nrm), state)
        return n

    def add_flat_joints(
        self,
        tags_a: ArrayLike,
        tags_b: ArrayLike,
        joint: FlatJoint,
        bonded: ArrayLike | None = None,
        factors: Mapping[str, ArrayLike] | None = None,
    ) -> int:
        """Install flat joints between the tag pairs; they start unloaded at the current
        geometry (the interface takes its normal from the centre line, as PFC's). ``bonded``
        (F,) bools, if given, says per joint whether its elements start bonded in place of
        ``joint.bonded``. ``factors`` as for add_parallel_bonds (fj_ten, fj_coh; fj_kn and
        fj_ks). A pair holds one link: not also a bond or smooth joint. Returns the count."""
        a, b = pair_tags(tags_a, tags_b)
        n = len(a)
        f = link_factors(factors, n)
        kn, ks = self._stiffness(joint, a, b)
        state = bonded_states(bonded, joint.bonded, n, "flat joint")

        def column(v: float) -> np.ndarray:
            return np.full(n, float(v))

        k = f["stiffness"]
        self._core.add_flat_joints(
            a,
            b,
            kn * k,
            ks * k,
            joint.fj_ten * f["tension"],
            joint.fj_coh * f["cohesion"],
            column(np.tan(np.radians(joint.fj_fa))),
            column(joint.fj_fric),
            np.full(n, int(joint.fj_nr), dtype=np.int32),
            column(joint.fj_rmul),
            column(joint.fj_gap0),
            state,
        )
        return n

    def flat_joints(self) -> dict[str, np.ndarray]:
        """Copy of the flat-joint table, per joint (F,): tags, resultant normal force fn
        (compression +) and shear force fs along ẑ × n̂ [N] and moment [N·m] on the second disc,
        n_elements, half-length radius R̄ and installation gap gap0 [m], centre gap [m, open +],
        relative rotation [rad], the parameters in PFC's names (fj_kn, fj_ks [Pa/m], fj_ten,
        fj_coh [Pa], tan_fj_fa, fj_fric); per element (F, 8): element_fn, element_fs [N] and
        element_state (FlatElementState: PFC's fj_state; slots past n_elements are 0)."""
        return dict(self._core.flat_joints())

    def joints(self) -> dict[str, np.ndarray]:
        """Copy of the joint table: tags, joint normal (nx, ny), area, closure un and dilation [m],
        forces fn (compression +) and fs along ẑ × n̂ [N], state (JointState: PFC's sj_state),
        slip flag, and each joint's parameters in PFC's names (sj_kn, sj_ks [Pa/m], sj_fric,
        tan_sj_da, sj_ten, sj_coh [Pa], tan_sj_fa)."""
        return dict(self._core.joints())

    def _stiffness(
        self, link: ParallelBond | SmoothJoint | FlatJoint, a: np.ndarray, b: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """(k_n, k_s) per link [Pa/m] for the links between tags a and b."""
        radii = self.radii
        return link.stiffness(
            radii[self._core.rows_of(a.tolist())], radii[self._core.rows_of(b.tolist())]
        )

    def bond_contacts(self, bond: ParallelBond, gap: float = 0.0) -> int:
        """Bond every pair with gap below ``gap`` [m] (PFC ``bond gap``); returns the count."""
        a, b = self.pairs_within_gap(gap)
        return self.add_parallel_bonds(a, b, bond) if len(a) else 0

    def pairs_within_gap(self, gap: float) -> tuple[np.ndarray, np.ndarray]:
        """(P,) and (P,) int64 tags, a < b, of the pairs whose gap d − R_a − R_b is below
        ``gap`` [m] and that have no intact bond and no joint yet: candidates for bonding."""
        a, b = self._core.pairs_within_gap(real("gap", gap))
        return np.asarray(a), np.asarray(b)

    def rows_of(self, tags: ArrayLike) -> np.ndarray:
        """(K,) current rows of the particles with these tags (rows change at a spatial sort)."""
        return np.asarray(self._core.rows_of(tag_array("tags", tags).tolist()))

    def index_of(self, tag: int) -> int:
        """Current row of one tag; a ValueError names a tag that does not exist."""
        return int(self._core.index_of(int(tag_array("tag", tag)[0])))

    def bonds(self) -> dict[str, np.ndarray]:
        """Copy of the bond table: tags, forces (F̄n compression-positive), moment, state
        (BondState: PFC's pb_state; failed bonds leave at the next rebuild), cross-section
        (radius, area, inertia) and each bond's parameters in PFC's names (pb_kn, pb_ks [Pa/m],
        pb_ten, pb_coh [Pa], tan_pb_fa, pb_mcf)."""
        return dict(self._core.bonds())

    def cracks(self) -> dict[str, np.ndarray]:
        """Crack events as numpy columns: step, time [s], x, y [m], tag_a, tag_b, family
        (CrackFamily), mode (CrackMode), angle of the crack line [rad], grain and mineral ids of
        both particles, energy released [J]."""
        return dict(self._core.cracks())

    def crack_counts(self) -> dict[str, int]:
        """Cracks so far: every count of gbmpp.engine.vocabulary.CRACK_COUNTS (``cracks``,
        ``cracks_shear``, ``cracks_smooth_joint``, ``cracks_smooth_joint_shear``, ...)."""
        c = self._core.cracks()
        return count_cracks(c["family"], c["mode"])
