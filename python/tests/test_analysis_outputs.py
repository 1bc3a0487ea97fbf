"""`gouge analyze` against numpy/scipy: the seismic moment, PDFs, power-law fit, boxplot
statistics, slips, CCDFs, recurrence rule and correlations of analysis.h5 and summary.json,
recomputed here from timeseries.h5 with the definitions of PHYSICS.md section 6 (written
independently of the C++ code), and the refusals of bad run directories."""

from __future__ import annotations

import json

import h5py
import numpy as np
import pytest
from scipy import stats

from conftest import DTS, FROM, NS, SPACING, V, make_run, run_gouge


def load(run):
    with open(run / "summary.json") as f:
        summary = json.load(f)
    h5 = h5py.File(run / "analysis.h5", "r")
    return summary, h5


def val(q):
    return np.nan if q["value"] is None else q["value"]


def window(run, start):
    """The shear records from `start` s of shear, read straight from timeseries.h5."""
    with h5py.File(run / "timeseries.h5", "r") as f:
        names = f["phase"].attrs["phase_names"].split(",")
        phase = f["phase"][:]
        t = f["time"][:]
        shear = phase == names.index("shear")
        t0 = t[shear][0]
        keep = shear & (t - t0 >= start - 1e-9)
        return {k: f[k][:][keep] for k in ["time", "friction_top", "kinetic_energy", "gouge_thickness",
                                          "sensor_top_x"]}, t0


def reference_moments(x):
    delta = 1.8 * V * DTS
    dx = np.diff(x, axis=0)
    s = np.where(dx - delta >= 0, dx, 0.0)
    n = (s - delta >= 0).sum(axis=1)
    m = s.sum(axis=1)
    x0 = x[0]
    with np.errstate(invalid="ignore", divide="ignore"):
        X = (s * x0).sum(axis=1) / m
        R = np.sqrt((s * (X[:, None] - x0) ** 2).sum(axis=1) / m)
        C = np.sqrt(12) * R / (n * SPACING)
        ms = m / n
    cls = np.where(n == 0, 0, np.where((C < 2) & (ms > 3e-6), 2, 1))
    return m, n, X, R, C, cls


def test_seismic_moment_matches_numpy(analysed_run):
    summary, h5 = load(analysed_run)
    w, _ = window(analysed_run, FROM)
    m, n, X, R, C, cls = reference_moments(w["sensor_top_x"])
    g = h5["moment"]
    np.testing.assert_allclose(g["moment"][:], m, rtol=1e-12, atol=1e-18)
    np.testing.assert_array_equal(g["active"][:], n)
    ev = n > 0
    np.testing.assert_allclose(g["centroid"][:][ev], X[ev], rtol=1e-12)
    np.testing.assert_allclose(g["gyration"][:][ev], R[ev], rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(g["coherence"][:][ev], C[ev], rtol=1e-9, atol=1e-12)
    np.testing.assert_array_equal(g["class"][:], cls)
    print(f"moment events: {ev.sum()} (NC {(cls == 1).sum()}, C {(cls == 2).sum()}); "
          f"summary: {val(summary['seismic_moment']['events_all'])}")
    assert val(summary["seismic_moment"]["events_all"]) == ev.sum()
    assert val(summary["seismic_moment"]["events_c"]) == (cls == 2).sum() > 0
    assert val(summary["seismic_moment"]["events_nc"]) == (cls == 1).sum() > 0
    assert val(summary["seismic_moment"]["noise_threshold"]) == pytest.approx(1.8 * V * DTS, rel=1e-12)


def test_moment_pdf_and_fits(analysed_run):
    summary, h5 = load(analysed_run)
    g = h5["moment"]
    cls = g["class"][:]
    M = g["moment"][:]
    edges = g["pdf/edges"][:]
    n_all = (cls > 0).sum()
    for name, sel in [("all", cls > 0), ("nc", cls == 1), ("c", cls == 2)]:
        counts, _ = np.histogram(M[sel], bins=edges)
        np.testing.assert_array_equal(g[f"pdf/{name}_count"][:], counts)
        np.testing.assert_allclose(g[f"pdf/{name}_density"][:], counts / (n_all * np.diff(edges)), rtol=1e-12)
    # The density of all events integrates to 1.
    assert np.sum(g["pdf/all_density"][:] * np.diff(edges)) == pytest.approx(1.0, rel=1e-12)
    # Power law: the closed-form MLE at the reported cut-off, and the cut-off minimises the KS distance.
    pl = summary["seismic_moment"]["power_law_all"]
    xmin = val(pl["x_min"])
    x = np.sort(M[cls > 0])
    tail = x[x >= xmin]
    alpha = 1 + len(tail) / np.sum(np.log(tail / xmin))
    assert val(pl["exponent"]) == pytest.approx(alpha, rel=1e-12)
    assert val(pl["standard_error"]) == pytest.approx((alpha - 1) / np.sqrt(len(tail)), rel=1e-12)
    min_tail = val(summary["parameters"]["power_law_min_tail"])

    def ks(i):
        t = x[i:]
        a = 1 + len(t) / np.sum(np.log(t / t[0]))
        model = 1 - (t / t[0]) ** (1 - a)
        k = np.arange(len(t))
        return max(np.max(np.abs(model - k / len(t))), np.max(np.abs(model - (k + 1) / len(t))))

    cands = [i for i in range(len(x) - int(min_tail) + 1) if i == 0 or x[i] != x[i - 1]]
    best = min(cands, key=ks)
    print(f"power law: alpha = {val(pl['exponent']):.4f} (numpy {alpha:.4f}), x_min = {xmin:.4g} m "
          f"(numpy KS scan {x[best]:.4g} m), n_tail = {len(tail)}")
    assert xmin == pytest.approx(x[best], rel=1e-12)
    assert val(pl["ks_distance"]) == pytest.approx(ks(best), rel=1e-9)
    # Log-normal of the C events: scipy's MLE with the location fixed at 0.
    c = M[cls == 2]
    shape, _, scale = stats.lognorm.fit(c, floc=0)
    ln = summary["seismic_moment"]["log_normal_c"]
    assert val(ln["sigma"]) == pytest.approx(shape, rel=1e-6)
    assert val(ln["median"]) == pytest.approx(scale, rel=1e-6)


def test_boxplots_match_numpy(analysed_run):
    summary, _ = load(analysed_run)
    w, _ = window(analysed_run, FROM)
    for key, data in [("friction", w["friction_top"]), ("kinetic_energy", w["kinetic_energy"]),
                      ("gouge_thickness", w["gouge_thickness"])]:
        b = summary["boxplot"][key]
        q1, q2, q3 = np.quantile(data, [0.25, 0.5, 0.75])
        iqr = q3 - q1
        for name, expected in [("q1", q1), ("median", q2), ("q3", q3), ("iqr", iqr), ("whisker_low", q1 - 1.5 * iqr),
                               ("whisker_high", q3 + 1.5 * iqr), ("mean", data.mean()), ("min", data.min()),
                               ("max", data.max())]:
            assert val(b[name]) == pytest.approx(expected, rel=1e-12, abs=1e-300), (key, name)
        inside = data[(data >= q1 - 1.5 * iqr) & (data <= q3 + 1.5 * iqr)]
        assert val(b["data_low"]) == pytest.approx(inside.min(), rel=1e-12)
        assert val(b["outliers"]) == len(data) - len(inside)
        assert b["q1"]["unit"] == {"friction": "1", "kinetic_energy": "J", "gouge_thickness": "m"}[key]


def reference_slips(w):
    dmu = -np.diff(w["friction_top"])
    dk = np.diff(w["kinetic_energy"])
    dh = -np.diff(w["gouge_thickness"])
    mark = (dmu > 3e-5) & (dk > 3e-8)
    return dmu, dk, dh, mark


def reference_recurrence(t, dmu, mark, gap=1, large=3e-4):
    idx = np.nonzero(mark)[0]
    events = []  # (first, last, sum dmu)
    for k in idx:
        if events and k - events[-1][1] - 1 <= gap:
            events[-1][1] = k
            events[-1][2] += dmu[k]
        else:
            events.append([k, k, dmu[k]])
    n_int = len(dmu)
    big = [e for e in events if e[2] >= large]
    big = big[1:]  # drop the first
    big = [e for e in big if e[1] + gap < n_int - 1]  # drop an event cut by the end
    onsets = np.array([t[e[0]] for e in big])
    return np.diff(onsets), len(events)


def test_slips_ccdfs_and_recurrence(analysed_run):
    summary, h5 = load(analysed_run)
    w, _ = window(analysed_run, FROM)
    dmu, dk, dh, mark = reference_slips(w)
    s = h5["slips"]
    np.testing.assert_allclose(s["friction_drop"][:], dmu[mark], rtol=1e-12)
    np.testing.assert_allclose(s["kinetic_energy_release"][:], dk[mark], rtol=1e-12)
    np.testing.assert_allclose(s["thickness_drop"][:], dh[mark], rtol=1e-9, atol=1e-18)
    assert val(summary["slips"]["count"]) == mark.sum() > 10
    for key, data in [("friction_drop", dmu[mark]), ("kinetic_energy_release", dk[mark]),
                      ("thickness_drop", dh[mark])]:
        pos = np.sort(data[data > 0])
        n = len(pos)
        c = s["ccdf"][key]
        np.testing.assert_allclose(c["value"][:], pos, rtol=1e-9, atol=1e-18)
        np.testing.assert_allclose(c["probability"][:], (n - np.arange(n)) / n, rtol=1e-15)
        # CCDF(y) = fraction of values >= y, checked pointwise at distinct values.
        for y in np.unique(pos)[:: max(1, n // 7)]:
            frac = np.mean(pos >= y)
            first = np.searchsorted(pos, y, side="left")
            assert c["probability"][first] == pytest.approx(frac, rel=1e-12)
        assert val(summary["slips"][key]["mean"]) == pytest.approx(pos.mean(), rel=1e-9)
        assert val(summary["slips"][key]["excluded"]) == len(data) - n
    tr, n_events = reference_recurrence(w["time"], dmu, mark)
    np.testing.assert_allclose(h5["events/recurrence_time"][:], tr, rtol=1e-9, atol=1e-12)
    assert val(summary["events"]["count"]) == n_events
    assert val(summary["recurrence_time"]["mean"]) == pytest.approx(tr.mean(), rel=1e-9)
    print(f"slips {mark.sum()}, events {n_events}, recurrence times {len(tr)}, mean {tr.mean():.4g} s "
          f"(summary {val(summary['recurrence_time']['mean']):.4g} s)")
    # The sensitivity table: merge gap x large-drop threshold.
    sens = summary["recurrence_time"]["sensitivity"]
    for gi, g in enumerate(sens["merge_gap"]):
        for di, d in enumerate(sens["large_friction_drop"]):
            t, _ = reference_recurrence(w["time"], dmu, mark, int(g), d)
            expected = t.mean() if len(t) else None
            got = sens["mean"][gi][di]
            if expected is None:
                assert got is None
            else:
                assert got == pytest.approx(expected, rel=1e-9)
            assert sens["count"][gi][di] == len(t)


def test_correlations_match_scipy(analysed_run):
    summary, _ = load(analysed_run)
    w, _ = window(analysed_run, FROM)
    dmu, dk, dh, mark = reference_slips(w)
    a, b, c = dmu[mark], dk[mark], dh[mark]
    ok = (a > 0) & (b > 0) & (c > 0)
    values = {"friction_drop": a[ok], "kinetic_energy_release": b[ok], "thickness_drop": c[ok]}
    for key, entry in summary["correlations"].items():
        x, y = key.split("-")
        r = stats.pearsonr(np.log10(values[x]), np.log10(values[y]))[0]
        rho = stats.spearmanr(values[x], values[y])[0]  # ranks: the same for the values and their logs
        print(f"{key}: pearson {val(entry['pearson']):.6f} (scipy {r:.6f}), spearman {val(entry['spearman']):.6f} "
              f"(scipy {rho:.6f}), n = {val(entry['count'])}")
        assert val(entry["pearson"]) == pytest.approx(r, rel=1e-9)
        assert val(entry["spearman"]) == pytest.approx(rho, rel=1e-9)
        assert val(entry["count"]) == ok.sum()


def test_inertial_number_and_units(analysed_run):
    summary, h5 = load(analysed_run)
    i = summary["inertial_number"]
    expected = (V / 0.52) * 1.4e-3 / np.sqrt(28e3 / 1150.0)
    assert i["value"] == pytest.approx(expected, rel=1e-12)
    assert i["inputs"]["normal_load"] == {"value": 28e3, "unit": "Pa"}

    # Every dataset of analysis.h5 has a unit and a description; every summary number has a unit.
    def visit(name, obj):
        if isinstance(obj, h5py.Dataset):
            assert "unit" in obj.attrs and "description" in obj.attrs, name

    h5.visititems(visit)

    def walk(node, path):
        if isinstance(node, dict):
            if "value" in node:
                assert "unit" in node, path
            for k, v in node.items():
                walk(v, f"{path}.{k}")

    walk(summary, "")
    assert summary["parameters"]["from"] == {"value": FROM, "unit": "s"}
    assert summary["window"]["start_time"]["value"] == pytest.approx(h5.attrs["window_start_time"])


def test_sweep_table(analysed_sweep):
    with open(analysed_sweep / "sweep_summary.json") as f:
        t = json.load(f)
    assert t["normal_load"]["values"] == [12e3, 44e3]
    s12 = json.load(open(analysed_sweep / "p12" / "summary.json"))
    s44 = json.load(open(analysed_sweep / "p44" / "summary.json"))
    q = t["quantities"]["boxplot.kinetic_energy.median"]
    assert q["unit"] == "J"
    assert q["values"] == [val(s12["boxplot"]["kinetic_energy"]["median"]), val(s44["boxplot"]["kinetic_energy"]["median"])]
    csv = (analysed_sweep / "sweep_summary.csv").read_text().splitlines()
    assert len(csv) == 3 and csv[0].startswith("run,")


def test_refuses_bad_run_directories(gouge, scratch):
    p = run_gouge(gouge, "analyze", scratch / "missing", check=False)
    assert p.returncode == 1 and "does not exist" in p.stderr
    d = make_run(scratch / "noshear", snapshots=None, rows=4)
    p = run_gouge(gouge, "analyze", d, check=False)
    assert p.returncode == 1 and "has not reached the shear phase" in p.stderr, p.stderr
    d = make_run(scratch / "old", snapshots=None)
    with h5py.File(d / "timeseries.h5", "a") as f:
        f.attrs["file_format_version"] = np.int64(7)
    p = run_gouge(gouge, "analyze", d, check=False)
    assert p.returncode == 1 and "file format version 7" in p.stderr, p.stderr
    d = make_run(scratch / "short", snapshots=None)
    p = run_gouge(gouge, "analyze", d, check=False)  # default --from 3 s: the run has 1.4 s of shear
    assert p.returncode == 1 and "nothing to analyse" in p.stderr, p.stderr
    p = run_gouge(gouge, "analyze", d, "--from", FROM, "--set", "analysis.merge_gapp=2", check=False)
    assert p.returncode == 1 and "merge_gapp" in p.stderr, p.stderr
    p = run_gouge(gouge, "analyze", d, "--set", "model.rows=3", check=False)
    assert p.returncode == 1 and "analysis parameters only" in p.stderr, p.stderr


def test_run_in_progress_is_analysed_up_to_its_last_record(gouge, scratch):
    d = make_run(scratch / "progress", snapshots=None, rows=300)
    p = run_gouge(gouge, "analyze", d, "--from", FROM, "--set", "analysis.merge_gap=2")
    summary = json.load(open(d / "summary.json"))
    assert val(summary["run"]["rows_in_file"]) == 300
    assert summary["parameters"]["merge_gap"]["value"] == 2
    assert "events" in p.stderr + p.stdout
    assert NS == val(summary["run"]["sensors_per_row"])


def test_slip_interval_block_means_match_numpy(gouge, scratch):
    """analysis.interval = 4 records: the slip rule on numpy block means of the records (the moment
    keeps the records), and the refusal of an interval that is not a multiple of the record's."""
    d = make_run(scratch / "interval", snapshots=None)
    run_gouge(gouge, "analyze", d, "--from", FROM, "--set", f"analysis.interval={4 * DTS!r}")
    summary, h5 = load(d)
    w, t0 = window(d, FROM)
    n = 4
    blocks = len(w["time"]) // n

    def means(a):
        return a[: blocks * n].reshape(blocks, n).mean(axis=1)

    t, mu, ek, hh = (means(w[k]) for k in ["time", "friction_top", "kinetic_energy", "gouge_thickness"])
    g = h5["slip_series"]
    np.testing.assert_allclose(g["time"][:], t, rtol=1e-12)
    np.testing.assert_allclose(g["shear_time"][:], t - t0, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(g["friction"][:], mu, rtol=1e-12)
    np.testing.assert_allclose(g["kinetic_energy"][:], ek, rtol=1e-12)
    np.testing.assert_allclose(g["gouge_thickness"][:], hh, rtol=1e-12)
    assert g.attrs["records_per_sample"] == n
    assert g.attrs["records_left_out"] == len(w["time"]) - blocks * n
    dmu, dk, dh, mark = reference_slips({"friction_top": mu, "kinetic_energy": ek, "gouge_thickness": hh})
    np.testing.assert_allclose(h5["slips/friction_drop"][:], dmu[mark], rtol=1e-9)
    np.testing.assert_allclose(h5["slips/time"][:], t[1:][mark], rtol=1e-12)
    tr, n_events = reference_recurrence(t, dmu, mark)
    np.testing.assert_allclose(h5["events/recurrence_time"][:], tr, rtol=1e-9, atol=1e-12)
    assert val(summary["events"]["count"]) == n_events
    # Event drops on block means: the slip samples of the event (merge gap 1) and the sample after
    # its last one when the friction still falls there (the rest of a drop spread by the average).
    idx = np.nonzero(mark)[0]
    groups = np.split(idx, np.nonzero(np.diff(idx) - 1 > 1)[0] + 1)
    drops, spread = [], []
    for g in groups:
        k = g[-1] + 1
        more = k < len(dmu) and dmu[k] > 3e-5
        drops.append(dmu[g].sum() + (dmu[k] if more else 0.0))
        spread.append(int(more))
    np.testing.assert_allclose(h5["events/friction_drop"][:], drops, rtol=1e-9)
    np.testing.assert_array_equal(h5["events/spread"][:], spread)
    assert val(summary["events"]["spread"]) == sum(spread)
    assert val(summary["slips"]["sample_interval"]) == pytest.approx(n * DTS, rel=1e-12)
    assert summary["parameters"]["interval"] == {"value": pytest.approx(n * DTS, rel=1e-15), "unit": "s"}
    assert summary["parameters"]["interval_method"] == "mean"
    # The seismic moment is still that of the records: delta = 1.8 V Dt_s.
    assert len(h5["moment/moment"]) == len(w["time"]) - 1
    assert val(summary["seismic_moment"]["noise_threshold"]) == pytest.approx(1.8 * V * DTS, rel=1e-12)
    print(f"interval {n * DTS:g} s: {blocks} blocks, {mark.sum()} slips, {n_events} events "
          f"({sum(spread)} with a spread sample), {len(tr)} recurrence times")
    p = run_gouge(gouge, "analyze", d, "--from", FROM, "--set", f"analysis.interval={1.5 * DTS!r}", check=False)
    assert p.returncode == 1 and "not a whole multiple of the record interval" in p.stderr, p.stderr
