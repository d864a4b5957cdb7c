"""``python -m gbmpp.cli``: the gbmpp command."""

import sys

from gbmpp.cli.main import main

sys.exit(main())
