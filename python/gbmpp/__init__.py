"""gbmpp: a grain-based model (GBM) of brittle rock — 2D bonded discs, C++ core, Python front end.

Units are SI (m, kg, s, N, Pa); discs have an out-of-plane thickness (default 1 m, as PFC2D).
Forces in contact tables are compression-positive.

The package is layered, each layer importing only those below it (pyproject.toml's
import-linter contract): ``util`` → ``engine`` (the C++ core's only user) → ``rocks`` →
``genesis`` → ``analysis`` → ``viz`` → ``io`` → ``protocols`` → ``studies`` → ``cli``.
"""

from gbmpp import rocks, viz
from gbmpp._version import __version__
from gbmpp.engine import (
    BondState,
    CrackFamily,
    CrackMode,
    FlatElementState,
    FlatJoint,
    JointState,
    ParallelBond,
    Simulation,
    SimulationError,
    SmoothJoint,
    has_openmp,
)
from gbmpp.genesis import Specimen, make_specimen
from gbmpp.io import LoadedResult, TestResult, load, load_specimen, save_specimen
from gbmpp.protocols import Control, Interrupted, biaxial, brazilian, ucs
from gbmpp.rocks import GrainSize, LinearContact, LinkScatter, Mineral, Rock, Scatter

__all__ = [
    "BondState",
    "Control",
    "CrackFamily",
    "CrackMode",
    "FlatElementState",
    "FlatJoint",
    "GrainSize",
    "Interrupted",
    "JointState",
    "LinearContact",
    "LinkScatter",
    "LoadedResult",
    "Mineral",
    "ParallelBond",
    "Rock",
    "Scatter",
    "Simulation",
    "SimulationError",
    "SmoothJoint",
    "Specimen",
    "TestResult",
    "__version__",
    "biaxial",
    "brazilian",
    "has_openmp",
    "load",
    "load_specimen",
    "make_specimen",
    "rocks",
    "save_specimen",
    "ucs",
    "viz",
]
