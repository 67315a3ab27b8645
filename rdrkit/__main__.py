"""``python -m rdrkit``: the same command line as the ``rdrkit`` script."""

import sys

from rdrkit.cli import main

sys.exit(main())
