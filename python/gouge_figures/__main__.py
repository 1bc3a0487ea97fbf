"""python -m gouge_figures: see gouge_figures.cli."""

import sys

from .cli import main

sys.exit(main())
