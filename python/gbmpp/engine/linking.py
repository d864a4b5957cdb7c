"""The link tables of a simulation: parallel bonds and smooth joints installed between tag pairs,
their state as numpy columns, and the crack log their failures write."""

from __future__ import annotations

import numpy as np

from gbmpp import _core
from gbmpp.engine.convert import ArrayLike, real
from gbmpp.engine.links import ParallelBond, SmoothJoint
from gbmpp.engine.vocabulary import count_cracks
from gbmpp.util.validate import float_array, tag_array


class LinkTables:
    """Bond and joint methods of gbmpp.engine.Simulation (a base class of it)."""

    _core: _core.Simulation
    radii: np.ndarray

    def add_parallel_bonds(self, tags_a: ArrayLike, tags_b: ArrayLike, bond: ParallelBond) -> int:
        """Install parallel bonds between the tag pairs; they start unloaded. Returns the count."""
        a, b = tag_array("tags_a", tags_a), tag_array("tags_b", tags_b)
        if a.shape != b.shape or a.ndim != 1:
            raise ValueError(f"tags_a {a.shape} and tags_b {b.shape} must be 1-D and equally long")
        radii = self.radii
        r_a = radii[self._core.rows_of(a.tolist())]
        r_b = radii[self._core.rows_of(b.tolist())]
        kn, ks = bond.stiffness(r_a, r_b)
        per_bond = [
            np.full(len(a), float(v))
            for v in (
                bond.pb_ten,
                bond.pb_coh,
                np.tan(np.radians(bond.pb_fa)),
                bond.pb_rmul,
                bond.pb_mcf,
            )
        ]
        self._core.add_parallel_bonds(a, b, kn, ks, *per_bond)
        return len(a)

    def add_smooth_joints(
        self,
        tags_a: ArrayLike,
        tags_b: ArrayLike,
        joint: SmoothJoint,
        normals: ArrayLike,
        bonded: ArrayLike | None = None,
    ) -> int:
        """Install smooth joints between the tag pairs, with joint normals ``normals`` (J, 2) (or
        one (2,) normal for all): unit length not required, sign free (each is flipped to point
        from the first particle's side to the second's). Joints start unloaded; a joint pair
        never also gets a linear contact. ``bonded`` (J,) bools, if given, says per joint whether
        it starts bonded (sj_state 3) or unbonded (0) in place of ``joint.bonded``. Returns the
        count."""
        a, b = tag_array("tags_a", tags_a), tag_array("tags_b", tags_b)
        if a.shape != b.shape or a.ndim != 1:
            raise ValueError(f"tags_a {a.shape} and tags_b {b.shape} must be 1-D and equally long")
        nrm = float_array("normals", normals)
        if nrm.shape == (2,):
            nrm = np.tile(nrm, (len(a), 1))
        if nrm.shape != (len(a), 2):
            raise ValueError(f"normals must have shape ({len(a)}, 2) or (2,), got {nrm.shape}")
        n = len(a)
        per_joint = [
            np.full(n, float(v))
            for v in (
                joint.sj_kn,
                joint.sj_ks,
                joint.sj_fric,
                np.tan(np.radians(joint.sj_da)),
                joint.sj_ten,
                joint.sj_coh,
                np.tan(np.radians(joint.sj_fa)),
                joint.sj_rmul,
            )
        ]
        if bonded is None:
            state = np.full(n, 1 if joint.bonded else 0, dtype=np.uint8)
        else:
            flags = np.asarray(bonded)
            if flags.shape != (n,) or flags.dtype != np.bool_:
                raise ValueError(
                    f"bonded must be {n} bools (one per joint), got shape "
                    f"{flags.shape} of {flags.dtype}"
                )
            state = flags.astype(np.uint8)
        self._core.add_smooth_joints(a, b, *per_joint, np.ascontiguousarray(nrm), state)
        return n

    def joints(self) -> dict[str, np.ndarray]:
        """Copy of the joint table: tags, joint normal (nx, ny), area, closure un and dilation [m],
        forces fn (compression +) and fs along ẑ × n̂ [N], state (JointState: PFC's sj_state),
        slip flag."""
        return dict(self._core.joints())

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
        (BondState: PFC's pb_state; failed bonds leave at the next rebuild)."""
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
