"""gbmpp: a grain-based model (GBM) of brittle rock — 2D bonded discs, C++ core, Python front end.

Units are SI (m, kg, s, N, Pa); discs have an out-of-plane thickness (default 1 m, as PFC2D).
Forces in contact tables are compression-positive.
"""

from gbmpp._core import SimulationError, has_openmp
from gbmpp.bonds import ParallelBond
from gbmpp.joints import SmoothJoint
from gbmpp.simulation import Simulation

__version__ = "0.1.0"

__all__ = [
    "ParallelBond",
    "Simulation",
    "SimulationError",
    "SmoothJoint",
    "__version__",
    "has_openmp",
]
