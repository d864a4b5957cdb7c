"""``python -m gbmpp``: the gbmpp command."""

import sys

from gbmpp.cli.main import main

sys.exit(main())
