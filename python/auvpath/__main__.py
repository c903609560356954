"""``python -m auvpath``: the command line (see :mod:`auvpath.cli`)."""

import sys

from auvpath.cli import main

sys.exit(main())
