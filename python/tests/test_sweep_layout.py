"""A directory in the layout `gouge sweep` leaves (docs/sweep.md) -- sweep.json, sweep.log, logs/,
the lock file, finished run directories named after the swept values and a case not started yet
(config.toml only) -- is taken whole by `gouge analyze` and by gouge-figures' run discovery, which
pick the run directories and leave the rest alone."""

from __future__ import annotations

import json

from conftest import FROM, make_run, run_gouge
from gouge_figures.data import find_runs


def sweep_layout(root):
    (root / "logs").mkdir(parents=True)
    (root / "logs" / "normal_load=12e3.log").write_text("# gouge sweep: gouge run ...\n")
    (root / "sweep.log").write_text("[info] sweep: 2/3 done, 0 running, 1 pending\n")
    (root / ".sweep.lock").write_text("")
    (root / "sweep.json").write_text(json.dumps({"kind": "gouge sweep manifest", "cases": []}))
    make_run(root / "normal_load=12e3", 12e3, seed=5, snapshots=None)
    make_run(root / "normal_load=44e3", 44e3, seed=6, snapshots=None)
    pending = root / "normal_load=28e3"
    pending.mkdir()
    (pending / "config.toml").write_text("[model]\npreset = \"synthetic\"\n")
    return root


def test_a_sweep_directory_is_analysed_whole(tmp_path, gouge):
    root = sweep_layout(tmp_path / "sweep")
    assert [p.name for p in find_runs([str(root)])] == ["normal_load=12e3", "normal_load=44e3"]
    run_gouge(gouge, "analyze", root, "--from", FROM)
    table = json.loads((root / "sweep_summary.json").read_text())
    assert table["kind"] == "gouge sweep"
    assert table["normal_load"]["values"] == [12e3, 44e3]
    assert (root / "normal_load=12e3" / "summary.json").is_file()
    assert not (root / "normal_load=28e3" / "summary.json").exists()
    assert (root / "sweep.json").read_text().startswith('{"kind": "gouge sweep manifest"')
