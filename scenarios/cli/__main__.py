"""``python -m motionlab.scenarios.cli``: the same as the ``motionlab`` console script."""

import sys

from motionlab.scenarios.cli import main

if __name__ == "__main__":  # importing the module (pdoc, IDEs) must not run the CLI
    sys.exit(main())
