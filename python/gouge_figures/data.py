"""Reading what `gouge run` and `gouge analyze` leave in a run directory.

A run directory holds config.toml, log.txt, timeseries.h5 (the time series), analysis.h5 and
summary.json (written by `gouge analyze`, layouts in docs/analysis.md) and, optionally, snapshots
(see snapshots.py). A sweep directory holds run directories. Every quantity is in SI units in the
files; the figures convert (moments to mm, stresses to kPa) where the paper does.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np


class FiguresError(Exception):
    """Something a user can fix: a missing run, a run not analysed yet."""


def is_run_dir(path: Path) -> bool:
    return (Path(path) / "timeseries.h5").is_file()


def find_runs(args: list[str]) -> list[Path]:
    """The run directories named by the arguments: run directories, or directories of runs."""
    runs: list[Path] = []
    for a in args:
        p = Path(a)
        if not p.exists():
            raise FiguresError(f"'{a}' does not exist")
        if is_run_dir(p):
            runs.append(p)
            continue
        inner = sorted(d for d in p.iterdir() if d.is_dir() and is_run_dir(d))
        if not inner:
            raise FiguresError(f"'{a}' is neither a run directory (no timeseries.h5) nor a directory of runs")
        runs.extend(inner)
    return runs


def value(entry) -> float:
    """The number of a summary.json quantity {"value": v, "unit": u} (NaN for null)."""
    if isinstance(entry, dict):
        entry = entry.get("value")
    return float("nan") if entry is None else float(entry)


def _read_group(group: h5py.Group) -> dict:
    out = {}
    for name, obj in group.items():
        if isinstance(obj, h5py.Dataset):
            out[name] = obj[()]
        else:
            out[name] = _read_group(obj)
    out["_attrs"] = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in group.attrs.items()}
    return out


@dataclass
class Run:
    """One analysed run: its summary, the arrays of analysis.h5, and where its files are."""

    dir: Path
    summary: dict
    analysis: dict
    snapshot_source: object = None  # snapshots.Snapshots or None, filled on demand
    _snapshots_loaded: bool = field(default=False, repr=False)

    @property
    def normal_load(self) -> float:
        return value(self.summary["run"]["normal_load"])

    @property
    def label(self) -> str:
        p = self.normal_load
        return f"P = {p / 1e3:g} kPa" if np.isfinite(p) else self.dir.name

    @property
    def shear_start_time(self) -> float:
        return value(self.summary["run"]["shear_start_time"])

    def timeseries(self, names: list[str]) -> dict:
        with h5py.File(self.dir / "timeseries.h5", "r") as f:
            rows = min(f[n].shape[0] for n in names)
            return {n: f[n][:rows] for n in names}

    def snapshots(self):
        if not self._snapshots_loaded:
            from . import snapshots

            self.snapshot_source = snapshots.open_snapshots(self.dir)
            self._snapshots_loaded = True
        return self.snapshot_source


def load_run(path: Path) -> Run:
    path = Path(path)
    summary_path = path / "summary.json"
    h5_path = path / "analysis.h5"
    if not summary_path.is_file() or not h5_path.is_file():
        raise FiguresError(f"'{path}' has not been analysed (no summary.json or analysis.h5): run `gouge analyze {path}` first")
    with open(summary_path) as f:
        summary = json.load(f)
    if summary.get("kind") != "gouge analysis":
        raise FiguresError(f"{summary_path} was not written by `gouge analyze`")
    with h5py.File(h5_path, "r") as f:
        analysis = _read_group(f)
    return Run(dir=path, summary=summary, analysis=analysis)


def load_runs(args: list[str]) -> list[Run]:
    """The analysed runs named by `args`, ordered by normal load."""
    runs = [load_run(p) for p in find_runs(args)]
    runs.sort(key=lambda r: (not np.isfinite(r.normal_load), r.normal_load))
    return runs
