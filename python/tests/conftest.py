"""Fixtures for the analysis and figure tests: synthetic run directories written with h5py and
meshio (independently of the C++ writer), the gouge program, and running it.

A synthetic run has the layout of a fault-gouge run (docs/analysis.md): timeseries.h5 with
pre-shear records then shear records, a stick-slip sawtooth with random slip sizes, coherent slips
of every top sensor and scattered non-coherent jumps, and fields.xdmf snapshots of a small model
(two plates and two rows of 19-node, 24-triangle grains), as gouge's SnapshotWriter writes them
(fields.pvd and snapshots/*.vtu) or as one XDMF time series.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
PYTHON_DIR = HERE.parent
SOURCE_DIR = PYTHON_DIR.parent
sys.path.insert(0, str(PYTHON_DIR))

DT = 1e-7
RECORD_EVERY = 20000
DTS = DT * RECORD_EVERY
V = 5e-4
SPACING = 2.4e-3
NS = 16
PRE_ROWS = 6
SHEAR_ROWS = 700


def gouge_binary() -> Path | None:
    env = os.environ.get("GOUGE_BINARY")
    if env:
        return Path(env)
    found = sorted(SOURCE_DIR.glob("build/*/gouge"), key=lambda p: p.stat().st_mtime, reverse=True)
    return found[0] if found else None


@pytest.fixture(scope="session")
def gouge():
    b = gouge_binary()
    if b is None or not b.exists():
        pytest.fail("the gouge program was not found: set GOUGE_BINARY (CTest does) or build it in build/<preset>/")
    return b


def run_gouge(gouge, *args, check=True):
    p = subprocess.run([str(gouge), *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"gouge {' '.join(map(str, args))} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}")
    return p


# ---- the time series ----


def series(seed: int, load: float):
    """Records of a stick-slip run: dict of arrays (rows = PRE_ROWS + SHEAR_ROWS)."""
    rng = np.random.default_rng(seed)
    rows = PRE_ROWS + SHEAR_ROWS
    scale = load / 28e3
    mu = np.empty(rows)
    ek = np.empty(rows)
    h = np.empty(rows)
    x = np.empty((rows, NS))
    phase = np.empty(rows, dtype=np.int64)
    x0 = 0.05 + SPACING * np.arange(NS)
    m, k, hh, xs = 0.1, 1e-5, 0.0120, x0.copy()
    delta = 1.8 * V * DTS
    slip_left, slip_step, next_slip = 0, 0.0, 25
    decay = False
    for j in range(rows):
        if j < PRE_ROWS:
            phase[j] = min(j, 2)
            mu[j], ek[j], h[j], x[j] = 0.1, 1e-5, 0.0121, xs
            if j == PRE_ROWS - 1:
                m, k, hh = 0.38, 1e-6 * scale, 0.0117 - 2e-4 * (scale - 1)
            continue
        phase[j] = 3
        if j > PRE_ROWS:
            if slip_left > 0:
                m -= slip_step
                k += dk_step
                hh -= dh_step
                xs = xs + rng.uniform(5e-6, 30e-6) * rng.uniform(0.8, 1.2, NS)
                slip_left -= 1
                decay = slip_left == 0
            else:
                if decay:
                    k = 1e-6 * scale * rng.uniform(0.9, 1.1)
                    decay = False
                else:
                    k = 1e-6 * scale * rng.uniform(0.9, 1.1) if rng.random() < 0.3 else k
                m += rng.uniform(2e-4, 5e-4)
                hh += rng.uniform(1e-8, 6e-8)
                xs = xs + 0.5 * V * DTS * rng.uniform(0.5, 1.5, NS)
                if rng.random() < 0.25:  # a non-coherent jump of a few sensors
                    idx = rng.choice(NS, size=rng.integers(1, 5), replace=False)
                    xs[idx] += delta + rng.uniform(1e-6, 8e-6, len(idx))
                next_slip -= 1
                if next_slip <= 0:
                    n = int(rng.integers(1, 4))
                    drop = 0.01 * rng.lognormal(0.0, 0.6)
                    dk = 2e-6 * scale * (drop / 0.01) ** 1.3 * rng.lognormal(0.0, 0.3)
                    dh = 1e-6 * (dk / 2e-6) ** 0.8 * rng.lognormal(0.0, 0.5) * (1 if rng.random() < 0.9 else -0.3)
                    slip_left, slip_step, dk_step, dh_step = n, drop / n, dk / n, dh / n
                    next_slip = int(rng.integers(15, 45))
        mu[j], ek[j], h[j], x[j] = m, k, hh, xs
    time = np.arange(rows) * DTS
    return {"phase": phase, "time": time, "friction_top": mu, "kinetic_energy": ek, "gouge_thickness": h,
            "sensor_top_x": x}


def write_timeseries(path: Path, s: dict, load: float, rows: int | None = None):
    rows = len(s["time"]) if rows is None else rows
    with h5py.File(path, "w") as f:
        f.attrs["gouge_version"] = "0.1.0"
        f.attrs["file_format_version"] = np.int64(1)
        f.attrs["config"] = "[model]\npreset = \"synthetic\"\n"
        f.attrs["dt"] = DT
        f.attrs["record_every"] = np.int64(RECORD_EVERY)
        f.attrs["thickness"] = 1e-3
        f.attrs["shear_velocity"] = V
        f.attrs["normal_load"] = load
        f.attrs["mean_grain_diameter"] = 1.4e-3
        f.attrs["model_height"] = 0.52
        f.attrs["grain_density"] = 1150.0
        f.attrs["sensor_spacing"] = SPACING
        f.attrs["sensors_per_row"] = np.int64(NS)

        def put(name, data, unit, description):
            data = np.asarray(data)[:rows]
            d = f.create_dataset(name, data=data, maxshape=(None,) + data.shape[1:], chunks=True)
            d.attrs["unit"] = unit
            d.attrs["description"] = description
            return d

        put("step", np.arange(len(s["time"]), dtype=np.int64) * RECORD_EVERY, "", "time step")
        put("time", s["time"], "s", "simulated time")
        put("phase", s["phase"], "", "phase code").attrs["phase_names"] = "consolidate,load,relax,shear"
        put("friction_top", s["friction_top"], "1", "friction coefficient, top plate")
        put("friction_bottom", s["friction_top"] * 0.99, "1", "friction coefficient, bottom plate")
        zero = np.zeros_like(s["time"])
        for n in ["shear_force_top", "normal_force_top", "shear_force_bottom", "normal_force_bottom"]:
            put(n, zero, "N", n)
        put("kinetic_energy", s["kinetic_energy"], "J", "kinetic energy")
        for n in ["kinetic_energy_grain", "kinetic_energy_plate", "kinetic_energy_foam", "kinetic_energy_bar",
                  "strain_energy", "external_work", "constraint_work", "damping_dissipation", "viscous_dissipation",
                  "contact_dissipation", "contact_energy", "energy_residual"]:
            put(n, zero, "J", n)
        put("gouge_thickness", s["gouge_thickness"], "m", "gouge thickness")
        put("sensor_top_x", s["sensor_top_x"], "m", "top sensors x")
        put("sensor_top_y", np.repeat(s["gouge_thickness"][:, None], NS, 1), "m", "top sensors y")
        put("sensor_bottom_x", s["sensor_top_x"], "m", "bottom sensors x")
        put("sensor_bottom_y", np.zeros_like(s["sensor_top_x"]), "m", "bottom sensors y")


# ---- the snapshots ----


def grain_mesh(cx, cy, r):
    """The 19-node, 24-triangle grain: a centre, a ring of 6 at r/2, a ring of 12 at r."""
    pts = [(cx, cy)]
    pts += [(cx + 0.5 * r * np.cos(np.pi / 3 * i), cy + 0.5 * r * np.sin(np.pi / 3 * i)) for i in range(6)]
    pts += [(cx + r * np.cos(np.pi / 6 * j), cy + r * np.sin(np.pi / 6 * j)) for j in range(12)]
    r6 = lambda i: 1 + i % 6  # noqa: E731
    r12 = lambda j: 7 + j % 12  # noqa: E731
    tris = [(0, r6(i), r6(i + 1)) for i in range(6)]
    for i in range(6):
        tris += [(r6(i), r12(2 * i), r12(2 * i + 1)), (r6(i), r12(2 * i + 1), r6(i + 1)),
                 (r6(i + 1), r12(2 * i + 1), r12(2 * i + 2))]
    return np.array(pts), np.array(tris)


def plate_mesh(x0, x1, y0, y1, nx, ny):
    xs, ys = np.linspace(x0, x1, nx + 1), np.linspace(y0, y1, ny + 1)
    X, Y = np.meshgrid(xs, ys)
    pts = np.column_stack([X.ravel(), Y.ravel()])
    tris = []
    for j in range(ny):
        for i in range(nx):
            a = j * (nx + 1) + i
            b, c, d = a + 1, a + nx + 1, a + nx + 2
            tris += [(a, b, d), (a, d, c)]
    return pts, np.array(tris)


def write_snapshots(run_dir: Path, s: dict, seed: int, fmt: str = "pvd"):
    import meshio

    rng = np.random.default_rng(seed + 100)
    length, gap, height = 0.05 + SPACING * NS, 3.2e-3, 0.02
    pts_all, tris_all, body, kind = [], [], [], []
    offset = 0

    def add(p, t, b, kd):
        nonlocal offset
        pts_all.append(p)
        tris_all.append(t + offset)
        body.extend([b] * len(t))
        kind.extend([kd] * len(t))
        offset += len(p)

    add(*plate_mesh(0.0, length + 0.05, -height, 0.0, 30, 6), 0, 1)
    add(*plate_mesh(0.0, length + 0.05, gap, gap + height, 30, 6), 1, 1)
    b = 2
    for cx in np.arange(0.03, length + 0.02, 1.7e-3):
        for cy in (0.8e-3, 2.4e-3):
            add(*grain_mesh(cx, cy, rng.choice([0.6e-3, 0.8e-3]) * 0.95), b, 0)
            b += 1
    points = np.concatenate(pts_all)
    tris = np.concatenate(tris_all)
    body = np.array(body, dtype=np.int64)
    kind = np.array(kind, dtype=np.int64)
    top = np.zeros(len(points), dtype=bool)
    top[np.unique(tris[body == 1])] = True
    shear0 = s["time"][PRE_ROWS]
    times = [0.0, shear0] + list(shear0 + np.linspace(0.1, SHEAR_ROWS * DTS - 0.01, 25)) + [s["time"][-1]]

    def state(t):
        disp = np.zeros_like(points)
        disp[top, 0] = V * max(t - shear0, 0.0)
        sigma = 20e3 * (1 + 0.5 * np.sin(100 * t + tris[:, 0])) * (1 + (kind == 0))
        return disp, sigma

    if fmt == "xdmf":  # one shared geometry (reference positions) and a displacement per snapshot
        # meshio 5.0 writes the .h5 beside the working directory: write from inside the run directory.
        cwd = os.getcwd()
        os.chdir(run_dir)
        try:
            with meshio.xdmf.TimeSeriesWriter("fields.xdmf") as w:
                w.write_points_cells(points, [("triangle", tris)])
                for t in times:
                    disp, sigma = state(t)
                    w.write_data(t, point_data={"displacement": disp},
                                 cell_data={"sigma_1": [sigma], "body_id": [body], "body_kind": [kind]})
        finally:
            os.chdir(cwd)
    else:  # gouge's SnapshotWriter layout: fields.pvd + snapshots/fields_NNNNN.vtu with current positions
        (run_dir / "snapshots").mkdir(exist_ok=True)
        entries = []
        for k, t in enumerate(times):
            disp, sigma = state(t)
            rel = f"snapshots/fields_{k:05d}.vtu"
            pts3 = np.column_stack([points + disp, np.zeros(len(points))])
            d3 = np.column_stack([disp, np.zeros(len(points))])
            meshio.write(str(run_dir / rel), meshio.Mesh(pts3, [("triangle", tris)], point_data={"displacement": d3},
                                                         cell_data={"sigma_1": [sigma], "body": [body.astype(np.int32)],
                                                                    "body_kind": [kind.astype(np.int32)]}))
            entries.append(f'<DataSet timestep="{t:.12g}" part="0" file="{rel}" name="s{k}"/>')
        (run_dir / "fields.pvd").write_text('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
                                            "<Collection>\n" + "\n".join(entries) + "\n</Collection>\n</VTKFile>\n")


def make_run(dir: Path, load: float = 28e3, seed: int = 1, snapshots: str | None = "pvd", rows: int | None = None) -> Path:
    dir.mkdir(parents=True, exist_ok=True)
    (dir / "config.toml").write_text("[model]\npreset = \"synthetic\"\n")
    (dir / "log.txt").write_text("synthetic run\n")
    s = series(seed, load)
    write_timeseries(dir / "timeseries.h5", s, load, rows)
    if snapshots:
        write_snapshots(dir, s, seed, snapshots)
    return dir


FROM = 0.02  # s of shear: the synthetic runs are 1.4 s long, shorter than the paper's 3 s


@pytest.fixture(scope="session")
def analysed_run(tmp_path_factory, gouge):
    d = make_run(tmp_path_factory.mktemp("tiny") / "run", 28e3, seed=3)
    run_gouge(gouge, "analyze", d, "--from", FROM)
    return d


@pytest.fixture(scope="session")
def analysed_sweep(tmp_path_factory, gouge):
    root = tmp_path_factory.mktemp("sweep")
    make_run(root / "p12", 12e3, seed=5, snapshots="xdmf")
    make_run(root / "p44", 44e3, seed=6, snapshots="pvd")
    run_gouge(gouge, "analyze", root, "--from", FROM)
    return root


@pytest.fixture
def scratch(tmp_path):
    yield tmp_path
    shutil.rmtree(tmp_path, ignore_errors=True)
