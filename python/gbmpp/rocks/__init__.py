"""Rocks: minerals, grain-size distributions and micro-parameters (``Rock``, ``Mineral``), the
rock file format (TOML), the presets, and the grain-size heterogeneity index."""

from gbmpp.rocks.model import GrainSize, LinearContact, Mineral, Rock, load_rock, loads_rock
from gbmpp.rocks.presets import get, ldb_granite, names

__all__ = [
    "GrainSize",
    "LinearContact",
    "Mineral",
    "Rock",
    "get",
    "ldb_granite",
    "load_rock",
    "loads_rock",
    "names",
]
