"""``python -m drivetrain_mbs.cli``: the ``drivetrain-mbs`` command."""

import sys

from . import main

sys.exit(main())
