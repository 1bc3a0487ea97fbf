"""One style for every figure: fonts, sizes, the colour and marker of each normal load, saving."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*"]
MM = 1e3  # m -> mm
KPA = 1e-3  # Pa -> kPa

RC = {
    "font.size": 9,
    "axes.labelsize": 9,
    "axes.titlesize": 9,
    "legend.fontsize": 7.5,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "axes.grid": True,
    "grid.alpha": 0.25,
    "grid.linewidth": 0.5,
    "lines.linewidth": 1.0,
    "lines.markersize": 3.5,
    "savefig.dpi": 200,
    "figure.constrained_layout.use": True,
    "figure.dpi": 100,
}


def apply():
    plt.rcParams.update(RC)


def colours(n: int):
    """One colour per run, ordered by normal load (low: blue, high: red)."""
    cmap = plt.get_cmap("coolwarm")
    if n == 1:
        return [cmap(0.15)]
    return [cmap(0.05 + 0.9 * k / (n - 1)) for k in range(n)]


def panel_label(ax, k: int):
    ax.text(0.02, 0.96, f"({chr(ord('a') + k)})", transform=ax.transAxes, va="top", ha="left", fontweight="bold")


def save(fig, out_dir: Path, name: str, formats: list[str]) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for fmt in formats:
        p = out_dir / f"{name}.{fmt}"
        fig.savefig(p)
        paths.append(p)
    plt.close(fig)
    return paths


def finite(a) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    return a[np.isfinite(a)]
