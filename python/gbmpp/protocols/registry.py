"""Every lab test gbmpp runs, by name: the one list the CLI, the sweeps and resume read."""

from __future__ import annotations

import inspect

from gbmpp.protocols.biaxial import PROTOCOL as BIAXIAL
from gbmpp.protocols.brazilian import PROTOCOL as BRAZILIAN
from gbmpp.protocols.common import Protocol
from gbmpp.protocols.ucs import PROTOCOL as UCS

PROTOCOLS: dict[str, Protocol] = {p.name: p for p in (UCS, BRAZILIAN, BIAXIAL)}
NAMES = tuple(PROTOCOLS)  # ("ucs", "brazilian", "biaxial")


def protocol_arguments(name: str) -> list[str]:
    """The arguments a file may give protocol `name` (its run's keywords but the specimen, the
    progress bar and the checkpoint control), e.g. ``strain_rate``."""
    internal = {"spec", "progress", "control"}
    return [p for p in inspect.signature(protocol(name).run).parameters if p not in internal]


def protocol(name: str) -> Protocol:
    """The protocol called `name`, or a ValueError listing the known ones."""
    if name not in PROTOCOLS:
        raise ValueError(
            f"test = {name!r} is not a known protocol: one of {', '.join(sorted(PROTOCOLS))}"
        )
    return PROTOCOLS[name]
