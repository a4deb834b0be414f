"""``python -m robostack.cli``: the same as the ``robostack`` console script."""

import sys

from robostack.cli import main

sys.exit(main())
