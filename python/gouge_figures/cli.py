"""The gouge-figures command line: which runs, which figures, where they go."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from . import figures, style
from .data import FiguresError, find_runs, load_runs

ALL = ["fig03", "fig04", "fig05", "fig06", "fig07", "fig08", "fig09", "fig10", "fig11", "fig12"]


def default_output(args: list[str], runs) -> Path:
    """RUN/figures for one run; SWEEP/figures for a directory of runs; else the common parent's figures/."""
    if len(args) == 1:
        return Path(args[0]) / "figures"
    parent = Path(os.path.commonpath([str(r.dir.resolve().parent) for r in runs]))
    return parent / "figures"


def parse(argv):
    p = argparse.ArgumentParser(
        prog="gouge-figures",
        description="Draw the paper's figures (G18 Figs 3-12) from runs analysed by `gouge analyze`.",
    )
    p.add_argument("runs", nargs="+", metavar="RUN_DIR", help="run directories, or a directory of runs (a sweep)")
    p.add_argument("-o", "--output", help="where the figures go (default: RUN_DIR/figures or SWEEP/figures)")
    p.add_argument("--formats", default="png,pdf", help="comma-separated file formats (default: png,pdf)")
    p.add_argument("--dpi", type=float, default=200.0, help="resolution of raster formats (default: 200)")
    p.add_argument("--only", default="", help="comma-separated figures to draw, e.g. fig06,fig10 (default: all)")
    return p.parse_args(argv)


def main(argv=None) -> int:
    a = parse(sys.argv[1:] if argv is None else argv)
    style.apply()
    style.plt.rcParams["savefig.dpi"] = a.dpi
    try:
        find_runs(a.runs)
        runs = load_runs(a.runs)
    except FiguresError as e:
        print(f"gouge-figures: error: {e}", file=sys.stderr)
        return 1
    out = Path(a.output) if a.output else default_output(a.runs, runs)
    formats = [f.strip() for f in a.formats.split(",") if f.strip()]
    wanted = [w.strip() for w in a.only.split(",") if w.strip()] or ALL
    unknown = [w for w in wanted if w not in ALL]
    if unknown:
        print(f"gouge-figures: error: unknown figure(s) {', '.join(unknown)}; choose from {', '.join(ALL)}", file=sys.stderr)
        return 1
    manifest = {}
    marks = None
    steps = [
        ("fig03", lambda: figures.fig03_model(runs, out, formats)),
        ("fig04", lambda: figures.fig04_deformation(runs, out, formats)),
        ("fig05", None),
        ("fig06", lambda: figures.fig06_mean_slip(runs, out, formats)),
        ("fig07", lambda: figures.fig07_moment_pdf(runs, out, formats)),
        ("fig08", None),
        ("fig09", lambda: figures.fig09_boxplots(runs, out, formats)),
        ("fig10", lambda: figures.fig10_ccdf(runs, out, formats)),
        ("fig11", lambda: figures.fig11_drop_scatter(runs, out, formats)),
        ("fig12", lambda: figures.fig12_correlations(runs, out, formats)),
    ]
    for key, draw in steps:
        if key not in wanted:
            continue
        try:
            if key == "fig05":
                fig, marks = figures.fig05_stress_slip(runs, out, formats)
            elif key == "fig08":
                fig = figures.fig08_time_series(runs, out, formats, marks)
            else:
                fig = draw()
        except figures.Skip as e:
            manifest[key] = {"skipped": str(e)}
            print(f"{key}: skipped: {e}")
            continue
        manifest[key] = {"name": fig.name, "files": [str(p) for p in fig.files], "shows": fig.shows}
        print(f"{key}: {', '.join(str(p) for p in fig.files)}\n       {fig.shows}")
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "figures.json", "w") as f:
        json.dump({"runs": [str(r.dir) for r in runs], "figures": manifest}, f, indent=2)
    print(f"wrote {out / 'figures.json'}")
    return 0
