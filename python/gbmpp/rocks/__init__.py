"""Rocks: minerals, grain-size distributions and micro-parameters (``Rock``, ``Mineral``), the
rock file format (TOML), the presets, the grain-size heterogeneity index and the per-link
property scatter (``Scatter``, ``LinkScatter``)."""

from gbmpp.rocks.model import GrainSize, LinearContact, Mineral, Rock, load_rock, loads_rock
from gbmpp.rocks.presets import get, ldb_granite, names
from gbmpp.rocks.scatter import LinkScatter, Scatter

__all__ = [
    "GrainSize",
    "LinearContact",
    "LinkScatter",
    "Mineral",
    "Rock",
    "Scatter",
    "get",
    "ldb_granite",
    "load_rock",
    "loads_rock",
    "names",
]
