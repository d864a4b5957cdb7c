"""Lab-test protocols on a GBM specimen: UCS, Brazilian, biaxial; resumable from a checkpoint."""

from gbmpp.protocols.biaxial import biaxial
from gbmpp.protocols.brazilian import brazilian
from gbmpp.protocols.checkpoint import read_checkpoint, write_checkpoint
from gbmpp.protocols.common import Protocol
from gbmpp.protocols.control import Control, Interrupted
from gbmpp.protocols.registry import NAMES, PROTOCOLS, protocol
from gbmpp.protocols.resume import partial_result, resume
from gbmpp.protocols.state import TestState
from gbmpp.protocols.ucs import ucs

__all__ = [
    "NAMES",
    "PROTOCOLS",
    "Control",
    "Interrupted",
    "Protocol",
    "TestState",
    "biaxial",
    "brazilian",
    "partial_result",
    "protocol",
    "read_checkpoint",
    "resume",
    "ucs",
    "write_checkpoint",
]
