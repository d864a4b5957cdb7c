"""Lab-test protocols on a GBM specimen: UCS (and, next, Brazilian and biaxial)."""

from gbmpp.protocols.ucs import ucs

__all__ = ["ucs"]
