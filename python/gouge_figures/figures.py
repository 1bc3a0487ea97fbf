"""The paper's figures (G18 Figs 3-12) from analysed runs.

Each function takes the runs (ordered by normal load), draws one figure, saves it, and returns a
Figure record: the files written and one line on what the figure shows for these runs (numbers
included), which gouge-figures also writes to figures.json. A figure that needs data the runs do
not have (snapshots for Figs 3-5) raises Skip with the reason.
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.colors import ListedColormap
from matplotlib.tri import Triangulation

from . import style
from .data import Run, value
from .snapshots import KIND_NAMES, Snapshot, boundary_segments

MM = style.MM
KPA = style.KPA


class Skip(Exception):
    """The figure cannot be drawn from these runs (the message says why)."""


@dataclass
class Figure:
    name: str
    files: list[Path] = field(default_factory=list)
    shows: str = ""


def _loads_kpa(runs: list[Run]) -> np.ndarray:
    return np.array([r.normal_load * KPA for r in runs])


def _load_axis(ax, runs):
    p = _loads_kpa(runs)
    ax.set_xlabel("normal load P (kPa)")
    if np.all(np.isfinite(p)):
        pad = max(4.0, 0.1 * (p.max() - p.min()))
        ax.set_xlim(p.min() - pad, p.max() + pad)


def _no_data(ax, text="no events"):
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", color="0.4")


# ---- Fig. 6: M/N against M ----


def fig06_mean_slip(runs: list[Run], out: Path, formats: list[str]) -> Figure:
    fig, ax = plt.subplots(figsize=(4.8, 3.8))
    cols = style.colours(len(runs))
    notes = []
    plotted = False
    for k, (r, c) in enumerate(zip(runs, cols)):
        m = r.analysis["moment"]
        cls = np.asarray(m["class"])
        M = np.asarray(m["moment"]) * MM
        mn = np.asarray(m["mean_slip"]) * MM
        offset = 10.0**k
        marker = style.MARKERS[k % len(style.MARKERS)]
        suffix = f" (x{offset:g})" if k else ""
        nc, co = cls == 1, cls == 2
        if nc.any():
            ax.loglog(M[nc], mn[nc] * offset, marker, ls="none", color=c, mfc="none", mew=0.6, label=f"{r.label} NC{suffix}")
            plotted = True
        if co.any():
            ax.loglog(M[co], mn[co] * offset, marker, ls="none", color="k", ms=3, label=f"{r.label} C{suffix}")
            plotted = True
        notes.append(f"{r.label}: {int(nc.sum())} NC and {int(co.sum())} C events")
    thr = value(runs[0].summary["parameters"]["coherent_min_mean_slip"]) * MM
    if plotted:
        ax.axhline(thr, color="0.5", ls=":", lw=0.8, label=f"M/N = {thr:g} mm")
    else:
        _no_data(ax)
    ax.set_xlabel("seismic moment M (mm)")
    ax.set_ylabel("average slip M/N (mm)")
    ax.legend(loc="best", ncol=1 if len(runs) < 3 else 2)
    ax.set_title("Average slip against moment: coloured NC, black C events")
    f = Figure("fig06_mean_slip", style.save(fig, out, "fig06_mean_slip", formats))
    f.shows = "; ".join(notes) + "; C events have M/N growing with M, NC events M/N roughly constant"
    return f


# ---- Fig. 7: PDFs of M ----


def _log_normal_pdf_mm(x_mm, mu_m, sigma, scale):
    mu = mu_m + np.log(MM)
    return scale * np.exp(-((np.log(x_mm) - mu) ** 2) / (2 * sigma**2)) / (x_mm * sigma * np.sqrt(2 * np.pi))


def fig07_moment_pdf(runs: list[Run], out: Path, formats: list[str]) -> Figure:
    fig, axes = plt.subplots(1, 3, figsize=(10.5, 3.4), sharey=True)
    cols = style.colours(len(runs))
    notes = []
    for k, (r, c) in enumerate(zip(runs, cols)):
        pdf = r.analysis["moment"]["pdf"]
        centres = np.asarray(pdf["centres"]) * MM
        sm = r.summary["seismic_moment"]
        n_all = value(sm["events_all"])
        n_c = value(sm["events_c"])
        for ax, cls in zip(axes, ["all", "nc", "c"]):
            d = np.asarray(pdf[f"{cls}_density"]) / MM  # 1/m -> 1/mm
            keep = d > 0
            if keep.any():
                ax.loglog(centres[keep], d[keep], "-" + style.MARKERS[k % len(style.MARKERS)], color=c, ms=3, label=r.label)
        pl = sm["power_law_all"]
        notes.append(
            f"{r.label}: alpha(all) = {value(pl['exponent']):.3f} +- {value(pl['standard_error']):.3f} "
            f"for M >= {value(pl['x_min']) * MM:.3g} mm ({int(value(pl['n_tail']))} events), "
            f"alpha(NC) = {value(sm['power_law_nc']['exponent']):.3f}"
        )
        ln = sm["log_normal_c"]
        mu, sigma = value(ln["mu"]), value(ln["sigma"])
        if np.isfinite(mu) and np.isfinite(sigma) and sigma > 0 and len(centres):
            norm = pdf["_attrs"].get("normalisation", "all")
            scale = n_c / n_all if norm == "all" and n_all > 0 else 1.0
            x = np.geomspace(centres.min(), centres.max(), 200)
            axes[2].loglog(x, _log_normal_pdf_mm(x, mu, sigma, scale), "--", color=c, lw=0.8)
            notes[-1] += f", C log-normal median {value(ln['median']) * MM:.3g} mm, sigma {sigma:.3f}"
    # The M^-3/2 guide, through the middle of the first run's PDF of all events.
    first = runs[0].analysis["moment"]["pdf"]
    cen = np.asarray(first["centres"]) * MM
    dens = np.asarray(first["all_density"]) / MM
    keep = dens > 0
    for ax in axes[:2]:
        if keep.sum() >= 2:
            x = cen[keep]
            x0 = np.sqrt(x.min() * x.max())
            y0 = np.exp(np.interp(np.log(x0), np.log(x), np.log(dens[keep])))
            ax.loglog(x, y0 * (x / x0) ** -1.5, "k:", lw=1.0, label=r"$\propto M^{-3/2}$")
    for k, (ax, title) in enumerate(zip(axes, ["all events", "NC events", "C events (dashed: log-normal fit)"])):
        ax.set_title(title)
        ax.set_xlabel("seismic moment M (mm)")
        style.panel_label(ax, k)
        if not ax.lines:
            _no_data(ax)
        else:
            ax.legend(loc="lower left")
    axes[0].set_ylabel("probability density p(M) (1/mm)")
    f = Figure("fig07_moment_pdf", style.save(fig, out, "fig07_moment_pdf", formats))
    f.shows = "; ".join(notes)
    return f


# ---- Fig. 8: time series ----


def _slip_interval_note(summary: dict) -> str:
    n = int(value(summary["slips"].get("records_per_sample", 1)))
    if n <= 1:
        return ""
    how = "block means" if summary["slips"].get("method", "mean") == "mean" else "every n-th record"
    return f" (every {value(summary['slips']['sample_interval']) * 1e3:g} ms, {how} of {n} records)"


def fig08_time_series(runs: list[Run], out: Path, formats: list[str], marks: dict | None = None) -> Figure:
    n = len(runs)
    fig, axes = plt.subplots(3, n, figsize=(3.6 * n + 0.8, 6.0), sharex="col", squeeze=False)
    cols = style.colours(n)
    notes = []
    for k, (r, c) in enumerate(zip(runs, cols)):
        w = r.analysis["window"]
        t = np.asarray(w["shear_time"])
        mu = np.asarray(w["friction"])
        ek = np.asarray(w["kinetic_energy"])
        h = np.asarray(w["gouge_thickness"]) * MM
        a0, a1, a2 = axes[0, k], axes[1, k], axes[2, k]
        # The series the slip rule used (analysis.interval > 0: block means or every n-th record),
        # drawn over the records in black; the large-slip onsets are marked on it.
        ss = r.analysis.get("slip_series")
        coarse = ss is not None and int(ss["_attrs"].get("records_per_sample", 1)) > 1
        thin = {"color": c, "lw": 0.5, "alpha": 0.6} if coarse else {"color": c}
        a0.plot(t, mu, **thin)
        a1.plot(t, ek, **thin)
        a2.plot(t, h, **thin)
        tm, mum = t, mu
        if coarse:
            tm = np.asarray(ss["shear_time"])
            mum = np.asarray(ss["friction"])
            how = "means" if ss["_attrs"].get("method", "mean") == "mean" else "samples"
            lab = f"{float(ss['_attrs']['sample_interval']) * 1e3:g} ms {how}"
            a0.plot(tm, mum, color="k", lw=0.9, label=lab)
            a1.plot(tm, np.asarray(ss["kinetic_energy"]), color="k", lw=0.9)
            a2.plot(tm, np.asarray(ss["gouge_thickness"]) * MM, color="k", lw=0.9)
        a1.set_yscale("log" if np.all(ek > 0) and ek.max() / max(ek.min(), 1e-300) > 100 else "linear")
        ev = r.analysis["events"]
        large = np.asarray(ev["large"]).astype(bool)
        onset = np.asarray(ev["onset_time"]) - r.shear_start_time
        if large.any():
            a0.plot(onset[large], np.interp(onset[large], tm, mum), "v", color="C3" if coarse else "k", ms=3,
                    label="large slip onset")
        if large.any() or coarse:
            a0.legend(loc="lower right")
        if marks and r.dir in marks:
            for tm, sym, lab in marks[r.dir]:
                a0.plot([tm - r.shear_start_time], [np.interp(tm - r.shear_start_time, t, mu)], sym, color="m", ms=6, label=lab)
            a0.legend(loc="lower right")
        a0.set_title(r.label)
        a2.set_xlabel("shear time (s)")
        if k == 0:
            a0.set_ylabel("friction coefficient (-)")
            a1.set_ylabel("kinetic energy (J)")
            a2.set_ylabel("gouge thickness (mm)")
        for j, ax in enumerate((a0, a1, a2)):
            style.panel_label(ax, 3 * k + j)
        s = r.summary
        notes.append(
            f"{r.label}: {t[-1] - t[0]:.3g} s of shear, {int(value(s['slips']['count']))} slip samples"
            f"{_slip_interval_note(s)}, "
            f"{int(value(s['events']['large']))} large slips, friction {mu.min():.3f}-{mu.max():.3f}"
        )
    f = Figure("fig08_time_series", style.save(fig, out, "fig08_time_series", formats))
    f.shows = "; ".join(notes)
    return f


# ---- Fig. 9: boxplots ----


def fig09_boxplots(runs: list[Run], out: Path, formats: list[str]) -> Figure:
    fig, axes = plt.subplots(1, 3, figsize=(10.5, 3.2))
    p = _loads_kpa(runs)
    pos = p if np.all(np.isfinite(p)) else np.arange(len(runs), dtype=float)
    width = min(0.35 * np.min(np.diff(np.sort(pos))), 3.0) if len(pos) > 1 else 3.0
    names = [("friction", "friction coefficient (-)", 1.0), ("kinetic_energy", "kinetic energy (J)", 1.0),
             ("gouge_thickness", "gouge thickness (mm)", MM)]
    notes = []
    for k, (ax, (key, label, scale)) in enumerate(zip(axes, names)):
        stats = []
        for r in runs:
            b = r.summary["boxplot"][key]
            stats.append({
                "med": value(b["median"]) * scale,
                "q1": value(b["q1"]) * scale,
                "q3": value(b["q3"]) * scale,
                "whislo": value(b["whisker_low"]) * scale,
                "whishi": value(b["whisker_high"]) * scale,
                "fliers": [],
                "mean": value(b["mean"]) * scale,
            })
        ax.bxp(stats, positions=pos, widths=width, showfliers=False, manage_ticks=False,
               medianprops={"color": "C3"}, boxprops={"color": "k"})
        _load_axis(ax, runs)
        ax.set_ylabel(label)
        style.panel_label(ax, k)
        notes.append(f"median {key}: " + ", ".join(f"{s['med']:.4g}" for s in stats))
    fig.suptitle("Boxes: Q1-Q3 and median; whiskers at Q1 - 1.5 IQR and Q3 + 1.5 IQR", fontsize=8)
    f = Figure("fig09_boxplots", style.save(fig, out, "fig09_boxplots", formats))
    f.shows = f"against P = {', '.join(f'{x:g}' for x in p)} kPa: " + "; ".join(notes) + " (thickness in mm)"
    return f


# ---- Fig. 10: CCDFs ----


def fig10_ccdf(runs: list[Run], out: Path, formats: list[str]) -> Figure:
    fig, axes = plt.subplots(1, 4, figsize=(13.0, 3.2))
    spec = [("slips", "friction_drop", "friction coefficient drop (-)", 1.0),
            ("slips", "kinetic_energy_release", "kinetic energy release (J)", 1.0),
            ("slips", "thickness_drop", "gouge thickness drop (mm)", MM),
            ("events", "recurrence_time", "recurrence time (s)", 1.0)]
    cols = style.colours(len(runs))
    notes = []
    for k, (ax, (grp, key, label, scale)) in enumerate(zip(axes, spec)):
        means = []
        for r, c in zip(runs, cols):
            cc = r.analysis[grp]["ccdf"][key]
            v = np.asarray(cc["value"]) * scale
            pr = np.asarray(cc["probability"])
            mean = float(cc["_attrs"]["mean"]) * scale
            means.append(mean)
            if len(v):
                ax.step(v, pr, where="post", color=c, label=f"{r.label} (n = {len(v)})")
                ax.axvline(mean, color=c, ls="--", lw=0.8)
        if ax.lines:
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.legend(loc="lower left")
        else:
            _no_data(ax)
        ax.set_xlabel(label)
        style.panel_label(ax, k)
        notes.append(f"mean {key}: " + ", ".join(f"{m:.3g}" for m in means))
    axes[0].set_ylabel("CCDF (fraction of events >= value)")
    fig.suptitle("CCDFs of the slips; dashed lines: means", fontsize=8)
    f = Figure("fig10_ccdf", style.save(fig, out, "fig10_ccdf", formats))
    f.shows = "; ".join(notes) + " (thickness drop in mm, recurrence in s)"
    return f


# ---- Fig. 11: scatter of the drops ----

PAIRS = [("friction_drop", "kinetic_energy_release"), ("friction_drop", "thickness_drop"),
         ("kinetic_energy_release", "thickness_drop")]
AXIS = {"friction_drop": ("friction drop (-)", 1.0), "kinetic_energy_release": ("KE release (J)", 1.0),
        "thickness_drop": ("thickness drop (mm)", MM)}


def fig11_drop_scatter(runs: list[Run], out: Path, formats: list[str]) -> Figure:
    n = len(runs)
    fig, axes = plt.subplots(n, 3, figsize=(10.0, 2.9 * n + 0.3), squeeze=False)
    cols = style.colours(n)
    notes = []
    for i, (r, c) in enumerate(zip(runs, cols)):
        s = r.analysis["slips"]
        for j, (a, b) in enumerate(PAIRS):
            ax = axes[i, j]
            x = np.asarray(s[a]) * AXIS[a][1]
            y = np.asarray(s[b]) * AXIS[b][1]
            if r.summary["parameters"].get("correlation_selection", "all") == "all":
                keep = np.ones(len(x), dtype=bool)
                for name in AXIS:
                    keep &= np.asarray(s[name]) > 0
            else:
                keep = (x > 0) & (y > 0)
            corr = r.summary["correlations"][f"{a}-{b}"]
            if keep.any():
                ax.loglog(x[keep], y[keep], "o", color=c, ms=2.5, mfc="none", mew=0.6)
            else:
                _no_data(ax)
            ax.set_title(f"{r.label}: r = {value(corr['pearson']):.2f} (n = {int(value(corr['count']))})")
            ax.set_xlabel(AXIS[a][0])
            ax.set_ylabel(AXIS[b][0])
            style.panel_label(ax, 3 * i + j)
        notes.append(f"{r.label}: {len(np.asarray(s['friction_drop']))} slips")
    f = Figure("fig11_drop_scatter", style.save(fig, out, "fig11_drop_scatter", formats))
    f.shows = "; ".join(notes) + "; pairwise log-log scatter of friction drop, KE release and thickness drop"
    return f


# ---- Fig. 12: correlation coefficients against normal load ----


def fig12_correlations(runs: list[Run], out: Path, formats: list[str]) -> Figure:
    fig, ax = plt.subplots(figsize=(4.8, 3.4))
    p = _loads_kpa(runs)
    names = {"friction_drop-kinetic_energy_release": "friction drop - KE release",
             "friction_drop-thickness_drop": "friction drop - thickness drop",
             "kinetic_energy_release-thickness_drop": "KE release - thickness drop"}
    notes = []
    for k, (key, lab) in enumerate(names.items()):
        pe = [value(r.summary["correlations"][key]["pearson"]) for r in runs]
        sp = [value(r.summary["correlations"][key]["spearman"]) for r in runs]
        n = [int(value(r.summary["correlations"][key]["count"])) for r in runs]
        mk = style.MARKERS[k]
        ax.plot(p, pe, "-" + mk, color=f"C{k}", label=f"{lab} (Pearson)")
        ax.plot(p, sp, "--" + mk, color=f"C{k}", mfc="none", label="  Spearman")
        notes.append(f"{lab}: r = " + ", ".join(f"{x:.3f}" for x in pe) + " (n = " + ", ".join(map(str, n)) + ")")
    _load_axis(ax, runs)
    ax.set_ylabel("correlation of log10 values (-)")
    lo = np.nanmin([ln.get_ydata().min() for ln in ax.lines] + [1.0]) if ax.lines else -1.0
    ax.set_ylim(max(-1.05, min(0.0, lo - 0.1)), 1.05)
    ax.legend(loc="lower right", fontsize=6.5)
    f = Figure("fig12_correlations", style.save(fig, out, "fig12_correlations", formats))
    f.shows = "; ".join(notes)
    return f


# ---- Figs 3-5: the model, from snapshots ----


def _with_snapshots(runs: list[Run], prefer_high_load=True):
    order = list(reversed(runs)) if prefer_high_load else list(runs)
    for r in order:
        s = r.snapshots()
        if s is not None and len(s):
            return r, s
    raise Skip("no snapshots in " + ", ".join(str(r.dir) for r in runs) + " (fields.xdmf, *.pvd or snapshots/*.vtu)")


def _stress_map(ax, snap: Snapshot, vmin=None, vmax=None, mask=None):
    tri = Triangulation(snap.points[:, 0] * MM, snap.points[:, 1] * MM, snap.triangles if mask is None else snap.triangles[mask])
    s1 = snap.sigma_1 if snap.sigma_1 is not None else np.zeros(len(snap.triangles))
    s1 = (s1 if mask is None else s1[mask]) * KPA
    pc = ax.tripcolor(tri, facecolors=s1, cmap="jet", vmin=vmin, vmax=vmax, shading="flat")
    ax.set_aspect("equal")
    ax.grid(False)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    return pc


def _gouge_box(snap: Snapshot):
    g = snap.grain_mask()
    if not g.any():
        pts = snap.points
    else:
        pts = snap.points[np.unique(snap.triangles[g])]
    return pts[:, 0].min(), pts[:, 0].max(), pts[:, 1].min(), pts[:, 1].max()


def fig04_deformation(runs: list[Run], out: Path, formats: list[str]) -> Figure:
    r, snaps = _with_snapshots(runs)
    k0 = snaps.nearest(r.shear_start_time)
    k1 = len(snaps) - 1
    start, end = snaps.get(k0), snaps.get(k1)
    extent = np.ptp(end.points, axis=0)
    wide = extent[1] < 0.5 * extent[0]  # a long model: the panels one above the other
    fig, axes = plt.subplots(2, 1, figsize=(8.0, 6.5)) if wide else plt.subplots(1, 2, figsize=(10.0, 4.6))
    s1 = style.finite(end.sigma_1 if end.sigma_1 is not None else [0.0]) * KPA
    vmax = np.percentile(s1, 99) if len(s1) else None
    pc = _stress_map(axes[0], end, vmin=0.0 if vmax else None, vmax=vmax)
    fig.colorbar(pc, ax=axes[0], label=r"$\sigma_1$ (kPa, compression positive)", shrink=0.8)
    axes[0].set_title(f"(a) {r.label}: major principal stress at the end of shear (t = {end.time:.4g} s)")
    for snap, colour, lab in [(start, "k", f"start of shear (t = {start.time:.4g} s)"), (end, "r", f"end (t = {end.time:.4g} s)")]:
        seg = boundary_segments(snap) * MM
        axes[1].add_collection(LineCollection(seg, colors=colour, linewidths=0.4, label=lab))
    axes[1].autoscale()
    axes[1].set_aspect("equal")
    axes[1].grid(False)
    axes[1].legend(loc="upper right")
    axes[1].set_xlabel("x (mm)")
    axes[1].set_ylabel("y (mm)")
    axes[1].set_title("(b) outlines at the start and the end of shear")
    disp = np.abs(end.points - start.points).max() * MM if end.points.shape == start.points.shape else float("nan")
    f = Figure("fig04_deformation", style.save(fig, out, "fig04_deformation", formats))
    f.shows = (f"{r.label}: sigma_1 up to {s1.max() if len(s1) else float('nan'):.3g} kPa at t = {end.time:.4g} s; "
               f"largest node displacement between the outlines {disp:.3g} mm ({snaps.source})")
    return f


def _bracketing_snapshots(r: Run, snaps):
    """The slip event to show with a snapshot before its onset and one after its end: the largest
    (by KE release) whose two snapshots are each within one snapshot interval of it, or, if no event
    is bracketed that closely, the one with the closest pair (largest KE release first)."""
    ev = r.analysis["events"]
    onset = np.asarray(ev["onset_time"])
    end = np.asarray(ev["end_time"])
    dk = np.asarray(ev["kinetic_energy_release"])
    cut = np.asarray(ev["cut"]).astype(bool)
    t = snaps.times
    spacing = float(np.median(np.diff(t))) if len(t) > 1 else np.inf
    best = None
    for i in np.argsort(-dk):
        if cut[i]:
            continue
        before = np.nonzero(t <= onset[i] + 1e-12)[0]
        after = np.nonzero(t >= end[i] - 1e-12)[0]
        if len(before) and len(after):
            kb, ka = before[-1], after[0]
            gap = t[ka] - t[kb]
            if gap - (end[i] - onset[i]) <= 2.0 * spacing * 1.001:
                return (gap, i, kb, ka)
            if best is None or gap < best[0] * 0.999:
                best = (gap, i, kb, ka)
    return best


def fig05_stress_slip(runs: list[Run], out: Path, formats: list[str]) -> tuple[Figure, dict]:
    r, snaps = _with_snapshots(runs)
    sel = _bracketing_snapshots(r, snaps)
    if sel is None:
        raise Skip(f"no slip event of {r.dir} has a snapshot before and after it")
    gap, i, kb, ka = sel
    before, after = snaps.get(kb), snaps.get(ka)
    x0, x1, y0, y1 = _gouge_box(before)
    # A part of the gouge around its middle, as G18 shows: a fifth of its length, but at least 2.5
    # window heights long (a short gouge would otherwise give a tall, narrow map).
    pad = 0.5 * (y1 - y0)
    height = (y1 - y0) + 2.0 * pad
    xc, half = 0.5 * (x0 + x1), min(0.5 * (x1 - x0), max(0.1 * (x1 - x0), 1.25 * height))
    mask_b = _window_mask(before, xc - half, xc + half, y0 - pad, y1 + pad)
    mask_a = _window_mask(after, xc - half, xc + half, y0 - pad, y1 + pad)
    vals = np.concatenate([style.finite(before.sigma_1[mask_b]) if before.sigma_1 is not None else [],
                           style.finite(after.sigma_1[mask_a]) if after.sigma_1 is not None else []]) * KPA
    vmax = np.percentile(vals, 99) if len(vals) else None
    panel = 6.8 * height / (2.0 * half)  # inches of map height for 6.8 inches of width
    fig, axes = plt.subplots(2, 1, figsize=(8.0, 2.0 * panel + 1.4), constrained_layout=True)
    ev = r.analysis["events"]
    for ax, snap, mask, lab in [(axes[0], before, mask_b, "(a) before"), (axes[1], after, mask_a, "(b) after")]:
        pc = _stress_map(ax, snap, vmin=0.0 if vmax else None, vmax=vmax, mask=mask)
        ax.set_xlim((xc - half) * MM, (xc + half) * MM)
        ax.set_ylim((y0 - pad) * MM, (y1 + pad) * MM)
        t0 = r.shear_start_time if np.isfinite(r.shear_start_time) else 0.0
        ax.set_title(f"{lab} the slip at {float(ev['onset_time'][i]) - t0:.4g} s of shear "
                     f"(snapshot at {snap.time - t0:.4g} s of shear)")
        fig.colorbar(pc, ax=ax, label=r"$\sigma_1$ (kPa)", shrink=0.8)
    f = Figure("fig05_stress_slip", style.save(fig, out, "fig05_stress_slip", formats))
    t0 = r.shear_start_time if np.isfinite(r.shear_start_time) else 0.0
    f.shows = (f"{r.label}: sigma_1 in the middle of the gouge ({2 * half * MM:.0f} mm of it) at {before.time - t0:.4g} s and "
               f"{after.time - t0:.4g} s of shear, around the slip at {float(ev['onset_time'][i]) - t0:.4g} s of shear (KE release "
               f"{float(ev['kinetic_energy_release'][i]):.3g} J, friction drop {float(ev['friction_drop'][i]):.3g})")
    marks = {r.dir: [(before.time, "o", "Fig. 5a"), (after.time, "*", "Fig. 5b")]}
    return f, marks


def _window_mask(snap: Snapshot, xa, xb, ya, yb):
    """Triangles with a node inside the box (so that the box is filled to its edges)."""
    p = snap.points[snap.triangles]
    inside = (p[..., 0] >= xa) & (p[..., 0] <= xb) & (p[..., 1] >= ya) & (p[..., 1] <= yb)
    return inside.any(axis=1)


def _dimension(ax, a, b, text, offset, vertical=False):
    (xa, ya), (xb, yb) = a, b
    ax.annotate("", xy=(xb, yb), xytext=(xa, ya), arrowprops={"arrowstyle": "<->", "lw": 0.7})
    xm, ym = 0.5 * (xa + xb), 0.5 * (ya + yb)
    if vertical:
        ax.text(xm + offset, ym, text, rotation=90, va="center", ha="left", fontsize=7)
    else:
        ax.text(xm, ym + offset, text, ha="center", va="bottom", fontsize=7)


def fig03_model(runs: list[Run], out: Path, formats: list[str]) -> Figure:
    r, snaps = _with_snapshots(runs, prefer_high_load=False)
    snap = snaps.get(0)
    pts = snap.points * MM
    kinds = snap.kind if snap.kind is not None else np.where(snap.grain_mask(), 0, 1)
    kinds = np.asarray(kinds, dtype=int)
    palette = ["#d9a441", "#8fb3d9", "#9ccc65", "#666666", "#c58fd9"]
    fig = plt.figure(figsize=(10.0, 7.0))
    gs = fig.add_gridspec(2, 2, height_ratios=[1.2, 1.0])
    ax = fig.add_subplot(gs[0, :])
    tri = Triangulation(pts[:, 0], pts[:, 1], snap.triangles)
    ax.tripcolor(tri, facecolors=kinds.astype(float), cmap=ListedColormap(palette), vmin=-0.5, vmax=4.5, shading="flat")
    ax.set_aspect("equal")
    ax.grid(False)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    present = sorted(set(kinds.tolist()))
    for kcode in present:
        ax.plot([], [], "s", color=palette[kcode], label=KIND_NAMES[kcode] if kcode < len(KIND_NAMES) else str(kcode))
    # Outside the axes, so that it never hides a part of the model (the top bar of a short model).
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)
    notes = []
    # Dimensions: the whole model, each plate (by body), the gouge.
    xmin, xmax, ymin, ymax = pts[:, 0].min(), pts[:, 0].max(), pts[:, 1].min(), pts[:, 1].max()
    span = max(xmax - xmin, ymax - ymin)
    _dimension(ax, (xmin, ymin - 0.04 * span), (xmax, ymin - 0.04 * span), f"{xmax - xmin:.1f} mm", 0.005 * span)
    _dimension(ax, (xmax + 0.02 * span, ymin), (xmax + 0.02 * span, ymax), f"{ymax - ymin:.1f} mm", 0.005 * span, True)
    notes.append(f"model {xmax - xmin:.1f} x {ymax - ymin:.1f} mm")
    if snap.body is not None:
        for b in np.unique(snap.body[kinds == 1]) if (kinds == 1).any() else []:
            nodes = np.unique(snap.triangles[snap.body == b])
            p = pts[nodes]
            w, h = p[:, 0].max() - p[:, 0].min(), p[:, 1].max() - p[:, 1].min()
            _dimension(ax, (p[:, 0].min(), p[:, 1].min()), (p[:, 0].min(), p[:, 1].max()), f"{h:.1f} mm", 0.003 * span, True)
            notes.append(f"plate {w:.1f} x {h:.1f} mm")
    gx0, gx1, gy0, gy1 = (v * MM for v in _gouge_box(snap))
    n_grains = len(np.unique(snap.body[kinds == 0])) if snap.body is not None and (kinds == 0).any() else 0
    notes.append(f"gouge {gx1 - gx0:.1f} mm long, {gy1 - gy0:.2f} mm thick, {n_grains} grains")
    ax.set_title("\n".join(textwrap.wrap("(a) the model as built: " + "; ".join(notes), 100)))
    ax.set_xlim(xmin - 0.03 * span, xmax + 0.06 * span)
    ax.set_ylim(ymin - 0.08 * span, ymax + 0.03 * span)

    # (b) close-up of the teeth and the grains near the middle of the gouge.
    axb = fig.add_subplot(gs[1, 0])
    gap = gy1 - gy0
    xc = 0.5 * (gx0 + gx1)
    half = max(2.5 * gap, 3.0)
    sel = _window_mask(snap, (xc - half) / MM, (xc + half) / MM, (gy0 - 0.5 * gap) / MM, (gy1 + 0.5 * gap) / MM)
    axb.tripcolor(Triangulation(pts[:, 0], pts[:, 1], snap.triangles[sel]), facecolors=kinds[sel].astype(float),
                  cmap=ListedColormap(palette), vmin=-0.5, vmax=4.5, shading="flat", edgecolors="0.3", linewidth=0.1)
    axb.set_xlim(xc - half, xc + half)
    axb.set_ylim(gy0 - 0.6 * gap, gy1 + 0.6 * gap)
    axb.set_aspect("equal")
    axb.grid(False)
    axb.set_xlabel("x (mm)")
    axb.set_ylabel("y (mm)")
    axb.set_title("(b) close-up: teeth of the plates and grains")

    # (c) one grain's mesh against its circle.
    axc = fig.add_subplot(gs[1, 1])
    grain_tris = np.nonzero(kinds == 0)[0]
    if len(grain_tris) and snap.body is not None:
        b = snap.body[grain_tris[0]]
        tris = snap.triangles[snap.body == b]
        nodes = np.unique(tris)
        centre = pts[nodes].mean(axis=0)
        radius = np.max(np.linalg.norm(pts[nodes] - centre, axis=1))
        p = pts[tris]
        area = 0.5 * np.abs((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) - (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1])).sum()
        ratio = area / (np.pi * radius**2)
        axc.triplot(Triangulation(pts[:, 0], pts[:, 1], tris), color="k", lw=0.6)
        axc.add_patch(plt.Circle(centre, radius, fill=False, color="C3", lw=0.8))
        axc.set_title(f"(c) one grain: {len(tris)} triangles, {len(nodes)} nodes,\nd = {2 * radius:.2f} mm, "
                      f"area {100 * ratio:.1f}% of the circle")
        axc.set_xlim(centre[0] - 1.2 * radius, centre[0] + 1.2 * radius)
        axc.set_ylim(centre[1] - 1.2 * radius, centre[1] + 1.2 * radius)
        notes.append(f"grain mesh {len(tris)} triangles, {len(nodes)} nodes, {100 * ratio:.1f}% of the circle")
    else:
        _no_data(axc, "no grain in the snapshot")
    axc.set_aspect("equal")
    axc.grid(False)
    axc.set_xlabel("x (mm)")
    axc.set_ylabel("y (mm)")
    f = Figure("fig03_model", style.save(fig, out, "fig03_model", formats))
    f.shows = f"{r.dir} at t = {snap.time:.4g} s: " + "; ".join(notes)
    return f
