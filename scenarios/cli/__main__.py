"""``python -m motionlab.scenarios.cli``: the same as the ``motionlab`` console script."""

import sys

from motionlab.scenarios.cli import main

sys.exit(main())
