"""``python -m eventwalk.cli``."""

import sys

from eventwalk.cli import main

sys.exit(main())
