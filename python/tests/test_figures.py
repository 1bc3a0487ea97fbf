"""gouge-figures draws every figure, non-empty, for a tiny run and for a sweep of two, through the
module and through the launcher script, and refuses a run that has not been analysed."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import matplotlib.image as mpimg
import numpy as np

from conftest import PYTHON_DIR, make_run

FIGURES = ["fig03_model", "fig04_deformation", "fig05_stress_slip", "fig06_mean_slip", "fig07_moment_pdf",
           "fig08_time_series", "fig09_boxplots", "fig10_ccdf", "fig11_drop_scatter", "fig12_correlations"]


def figures(*args, launcher=False):
    env = dict(os.environ, PYTHONPATH=str(PYTHON_DIR), MPLBACKEND="Agg")
    cmd = [str(PYTHON_DIR / "gouge-figures")] if launcher else [sys.executable, "-m", "gouge_figures"]
    return subprocess.run(cmd + [str(a) for a in args], capture_output=True, text=True, env=env)


def check_all(out, exts=("png", "pdf")):
    manifest = json.loads((out / "figures.json").read_text())["figures"]
    for name in FIGURES:
        key = name[:5]
        assert "skipped" not in manifest[key], manifest[key]
        for ext in exts:
            p = out / f"{name}.{ext}"
            assert p.is_file() and p.stat().st_size > 5000, p
        img = mpimg.imread(out / f"{name}.png")
        assert img.shape[0] > 150 and img.shape[1] > 150
        # Not a blank page: a good share of the pixels differ from white.
        assert np.mean(np.any(img[..., :3] < 0.95, axis=-1)) > 0.01, name
        assert manifest[key]["shows"]
    return manifest


def test_every_figure_for_a_tiny_run(analysed_run):
    p = figures(analysed_run, "--dpi", "100")
    assert p.returncode == 0, p.stderr
    manifest = check_all(analysed_run / "figures")
    print("\n".join(f"{k}: {v['shows']}" for k, v in manifest.items()))


def test_every_figure_for_a_sweep_of_two(analysed_sweep, tmp_path):
    out = tmp_path / "figs"
    p = figures(analysed_sweep, "-o", out, "--formats", "png", "--dpi", "100", launcher=True)
    assert p.returncode == 0, p.stderr
    manifest = check_all(out, ("png",))
    assert "P = 12 kPa" in manifest["fig09"]["shows"] or "12" in manifest["fig09"]["shows"]
    assert json.loads((out / "figures.json").read_text())["runs"][0].endswith("p12")


def test_figures_without_snapshots_skip_the_maps(tmp_path, gouge):
    from conftest import FROM, run_gouge

    d = make_run(tmp_path / "nosnap", snapshots=None)
    run_gouge(gouge, "analyze", d, "--from", FROM)
    p = figures(d, "--formats", "png", "--dpi", "80", "--only", "fig03,fig04,fig05,fig10")
    assert p.returncode == 0, p.stderr
    manifest = json.loads((d / "figures" / "figures.json").read_text())["figures"]
    assert "no snapshots" in manifest["fig03"]["skipped"]
    assert (d / "figures" / "fig10_ccdf.png").is_file()


def test_time_series_of_a_run_analysed_at_an_interval(tmp_path, gouge):
    """Fig. 8 with analysis.interval > 0: the slip series over the records, and every figure drawn."""
    from conftest import DTS, FROM, run_gouge

    d = make_run(tmp_path / "interval")
    run_gouge(gouge, "analyze", d, "--from", FROM, "--set", f"analysis.interval={4 * DTS!r}")
    p = figures(d, "--formats", "png", "--dpi", "80")
    assert p.returncode == 0, p.stderr
    manifest = check_all(d / "figures", ("png",))
    assert "block means of 4 records" in manifest["fig08"]["shows"], manifest["fig08"]["shows"]


def test_refuses_a_run_not_analysed(tmp_path):
    d = make_run(tmp_path / "raw", snapshots=None)
    p = figures(d)
    assert p.returncode == 1
    assert "gouge analyze" in p.stderr
    p = figures(tmp_path / "nothing")
    assert p.returncode == 1 and "does not exist" in p.stderr
