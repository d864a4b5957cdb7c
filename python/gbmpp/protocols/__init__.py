"""Lab-test protocols on a GBM specimen: UCS, Brazilian, biaxial."""

from gbmpp.protocols.biaxial import biaxial
from gbmpp.protocols.brazilian import brazilian
from gbmpp.protocols.ucs import ucs

__all__ = ["biaxial", "brazilian", "ucs"]
