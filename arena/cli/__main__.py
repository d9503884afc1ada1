"""``python -m arena.cli``: the ``arena`` command."""

import sys

from .main import main

sys.exit(main())
