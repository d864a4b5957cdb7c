"""Lab-test protocols on a GBM specimen: UCS, Brazilian, biaxial; resumable from a checkpoint."""

from gbmpp.protocols.biaxial import biaxial
from gbmpp.protocols.brazilian import brazilian
from gbmpp.protocols.resume import partial_result, resume
from gbmpp.protocols.state import Control, Interrupted, TestState
from gbmpp.protocols.ucs import ucs

__all__ = ["Control", "Interrupted", "TestState", "biaxial", "brazilian", "partial_result",
           "resume", "ucs"]
