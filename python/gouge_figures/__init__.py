"""gouge-figures: the figures of Gao et al. (2018) from runs analysed by `gouge analyze`.

    /usr/bin/python3 -m gouge_figures RUN_DIR... [-o DIR] [--formats png,pdf] [--only fig06,fig07]

(with PYTHONPATH=python, or through the python/gouge-figures launcher). See docs/analysis.md.
"""

from .cli import main

__all__ = ["main"]
