"""The engine face: the only package that talks to the C++ core (``gbmpp._core``).

``Simulation`` holds the discs, walls, bonds and joints and steps them; ``ParallelBond``,
``SmoothJoint`` and ``FlatJoint`` are the link parameters in PFC's names; ``write_h5`` and
``read_h5`` are the plain HDF5 files of the engine's writer.
"""

from gbmpp.engine.files import read_h5, read_h5_annotated, write_h5
from gbmpp.engine.links import FlatJoint, ParallelBond, SmoothJoint
from gbmpp.engine.simulation import (
    MAX_STEPS,
    MAX_THREADS,
    SOURCE_COMMIT,
    Simulation,
    SimulationError,
    has_openmp,
)
from gbmpp.engine.vocabulary import (
    CRACK_COUNTS,
    BondState,
    CrackFamily,
    CrackMode,
    FlatElementState,
    JointState,
    count_cracks,
)

__all__ = [
    "CRACK_COUNTS",
    "BondState",
    "CrackFamily",
    "CrackMode",
    "FlatElementState",
    "FlatJoint",
    "JointState",
    "count_cracks",
    "MAX_STEPS",
    "MAX_THREADS",
    "SOURCE_COMMIT",
    "ParallelBond",
    "Simulation",
    "SimulationError",
    "SmoothJoint",
    "has_openmp",
    "read_h5",
    "read_h5_annotated",
    "write_h5",
]
