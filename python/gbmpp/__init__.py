"""gbmpp: a grain-based model (GBM) of brittle rock — 2D bonded discs, C++ core, Python front end.

Units are SI (m, kg, s, N, Pa); discs have an out-of-plane thickness (default 1 m, as PFC2D).
Forces in contact tables are compression-positive.
"""

from gbmpp import rocks
from gbmpp._core import SimulationError, has_openmp
from gbmpp.bonds import ParallelBond
from gbmpp.joints import SmoothJoint
from gbmpp.rocks import GrainSize, LinearContact, Mineral, Rock
from gbmpp.simulation import Simulation
from gbmpp.specimen import Specimen, make_specimen

__version__ = "0.1.0"

__all__ = [
    "GrainSize",
    "LinearContact",
    "Mineral",
    "ParallelBond",
    "Rock",
    "Simulation",
    "SimulationError",
    "SmoothJoint",
    "Specimen",
    "__version__",
    "has_openmp",
    "make_specimen",
    "rocks",
]
