"""gbmpp: a grain-based model (GBM) of brittle rock — 2D bonded discs, C++ core, Python front end.

Units are SI (m, kg, s, N, Pa); discs have an out-of-plane thickness (default 1 m, as PFC2D).
Forces in contact tables are compression-positive.
"""

__version__ = "0.1.0"

from gbmpp import rocks  # noqa: E402 (the version comes first: modules below read it)
from gbmpp._core import SimulationError, has_openmp  # noqa: E402
from gbmpp.bonds import ParallelBond  # noqa: E402
from gbmpp.checkpoint import load_specimen, save_specimen  # noqa: E402
from gbmpp.joints import SmoothJoint  # noqa: E402
from gbmpp.protocols import Control, Interrupted, biaxial, brazilian, ucs  # noqa: E402
from gbmpp.results import TestResult  # noqa: E402
from gbmpp.rocks import GrainSize, LinearContact, Mineral, Rock  # noqa: E402
from gbmpp.simulation import Simulation  # noqa: E402
from gbmpp.specimen import Specimen, make_specimen  # noqa: E402

__all__ = [
    "Control",
    "GrainSize",
    "Interrupted",
    "LinearContact",
    "Mineral",
    "ParallelBond",
    "Rock",
    "Simulation",
    "SimulationError",
    "SmoothJoint",
    "Specimen",
    "TestResult",
    "__version__",
    "biaxial",
    "brazilian",
    "has_openmp",
    "load_specimen",
    "make_specimen",
    "rocks",
    "save_specimen",
    "ucs",
]
