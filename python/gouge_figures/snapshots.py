"""Snapshots of the model (node positions and element fields) for the maps of Figs 3-5.

Read with meshio, from whichever of these the run directory holds (first found):
  fields.xdmf               an XDMF time series (meshio.xdmf.TimeSeriesWriter layout), or
  *.pvd                     a ParaView collection of .vtu files, one per snapshot, or
  snapshots/*.vtu           .vtu files in time order (time from field data "time" if present).
Names recognised (first match wins; see docs/analysis.md):
  current node positions    point data "position", "positions", "x"; else the points of each
                            .vtu file (gouge's SnapshotWriter writes the current positions there),
                            or for XDMF (one shared geometry) its points plus point data
                            "displacement" if present
  major principal stress    cell data "sigma_1", "sigma1", "major_principal_stress" (Pa,
                            compression positive)
  body of each element      cell data "body_id", "body"
  kind of that body         cell data "body_kind", "kind": 0 grain, 1 plate, 2 foam, 3 bar, 4 block
                            (gouge's BodyKind); without it, a body of exactly 24 triangles is a grain.
Six-node triangles are drawn as their four sub-triangles.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

KIND_NAMES = ["grain", "plate", "foam", "bar", "block"]
POSITION_NAMES = ["position", "positions", "x"]
SIGMA1_NAMES = ["sigma_1", "sigma1", "major_principal_stress"]
BODY_NAMES = ["body_id", "body"]
KIND_FIELD_NAMES = ["body_kind", "kind"]


@dataclass
class Snapshot:
    time: float
    points: np.ndarray  # (n, 2) current positions, m
    triangles: np.ndarray  # (m, 3) node indices
    sigma_1: np.ndarray | None  # (m,) Pa, compression positive
    body: np.ndarray | None  # (m,) body index
    kind: np.ndarray | None  # (m,) body kind code

    def grain_mask(self) -> np.ndarray:
        if self.kind is not None:
            return self.kind == 0
        if self.body is None:
            return np.zeros(len(self.triangles), dtype=bool)
        ids, counts = np.unique(self.body, return_counts=True)
        return np.isin(self.body, ids[counts == 24])


def _split_cells(cells) -> tuple[np.ndarray, list[tuple[int, int]]]:
    """Triangles from meshio cell blocks, and for each block (repeat, number of cells)."""
    tris, blocks = [], []
    for block in cells:
        kind, data = (block.type, block.data) if hasattr(block, "type") else block
        data = np.asarray(data)
        if kind == "triangle":
            tris.append(data)
            blocks.append((1, len(data)))
        elif kind == "triangle6":
            a, b, c, ab, bc, ca = (data[:, k] for k in range(6))
            sub = np.stack(
                [np.stack([a, ab, ca], 1), np.stack([ab, b, bc], 1), np.stack([ca, bc, c], 1), np.stack([ab, bc, ca], 1)],
                axis=1,
            ).reshape(-1, 3)
            tris.append(sub)
            blocks.append((4, len(data)))
        else:
            blocks.append((0, len(data)))
    tri = np.concatenate(tris) if tris else np.zeros((0, 3), dtype=int)
    return tri.astype(np.int64), blocks


def _cell_field(cell_data: dict, names: list[str], blocks) -> np.ndarray | None:
    for n in names:
        if n in cell_data:
            parts = []
            for (repeat, count), arr in zip(blocks, cell_data[n]):
                arr = np.asarray(arr).reshape(count, -1)[:, 0]
                if repeat:
                    parts.append(np.repeat(arr, repeat))
            return np.concatenate(parts) if parts else None
    return None


def _positions(points: np.ndarray, point_data: dict, reference_points: bool) -> np.ndarray:
    for n in POSITION_NAMES:
        if n in point_data:
            return np.asarray(point_data[n])[:, :2]
    p = np.asarray(points)[:, :2]
    if reference_points and "displacement" in point_data:
        p = p + np.asarray(point_data["displacement"])[:, :2]
    return p


def _make(time, points, cells, point_data, cell_data, reference_points=False) -> Snapshot:
    tri, blocks = _split_cells(cells)
    return Snapshot(
        time=float(time),
        points=_positions(points, point_data, reference_points),
        triangles=tri,
        sigma_1=_cell_field(cell_data, SIGMA1_NAMES, blocks),
        body=_cell_field(cell_data, BODY_NAMES, blocks),
        kind=_cell_field(cell_data, KIND_FIELD_NAMES, blocks),
    )


class Snapshots:
    """The snapshots of one run, read on demand."""

    def __init__(self, times, loader, source: Path):
        self.times = np.asarray(times, dtype=float)
        self._loader = loader
        self.source = source

    def __len__(self):
        return len(self.times)

    def get(self, k: int) -> Snapshot:
        return self._loader(k)

    def nearest(self, t: float) -> int:
        return int(np.argmin(np.abs(self.times - t)))


def _xdmf(path: Path) -> Snapshots:
    import meshio

    with meshio.xdmf.TimeSeriesReader(str(path)) as reader:
        points, cells = reader.read_points_cells()
        times = [reader.read_data(k)[0] for k in range(reader.num_steps)]

    def load(k):
        with meshio.xdmf.TimeSeriesReader(str(path)) as r:
            r.read_points_cells()
            t, pd, cd = r.read_data(k)
        return _make(t, points, cells, pd, cd, reference_points=True)

    return Snapshots(times, load, path)


def _vtu_list(files: list[Path], times: list[float], source: Path) -> Snapshots:
    import meshio

    def load(k):
        m = meshio.read(str(files[k]))
        return _make(times[k], m.points, m.cells, m.point_data, m.cell_data)

    return Snapshots(times, load, source)


def _pvd(path: Path) -> Snapshots:
    root = ET.parse(path).getroot()
    entries = []
    for ds in root.iter("DataSet"):
        entries.append((float(ds.get("timestep", len(entries))), path.parent / ds.get("file")))
    entries.sort(key=lambda e: e[0])
    return _vtu_list([e[1] for e in entries], [e[0] for e in entries], path)


def _vtu_dir(folder: Path) -> Snapshots:
    import meshio

    files = sorted(folder.glob("*.vtu"))
    times = []
    for k, f in enumerate(files):
        m = meshio.read(str(f))
        t = m.field_data.get("time")
        times.append(float(np.ravel(t)[0]) if t is not None else float(k))
    return _vtu_list(files, times, folder)


def open_snapshots(run_dir: Path) -> Snapshots | None:
    run_dir = Path(run_dir)
    if (run_dir / "fields.xdmf").is_file():
        return _xdmf(run_dir / "fields.xdmf")
    pvds = sorted(run_dir.glob("*.pvd"))
    if pvds:
        return _pvd(pvds[0])
    if (run_dir / "snapshots").is_dir() and any((run_dir / "snapshots").glob("*.vtu")):
        return _vtu_dir(run_dir / "snapshots")
    return None


def boundary_segments(snap: Snapshot, mask: np.ndarray | None = None) -> np.ndarray:
    """Edges used by exactly one triangle of the same body: the outlines, as (k, 2, 2) segments."""
    tri = snap.triangles if mask is None else snap.triangles[mask]
    body = np.zeros(len(tri), dtype=np.int64) if snap.body is None else (snap.body if mask is None else snap.body[mask])
    edges = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    owner = np.concatenate([body, body, body])
    key = np.sort(edges, axis=1)
    full = np.column_stack([owner, key])
    _, inverse, counts = np.unique(full, axis=0, return_inverse=True, return_counts=True)
    single = counts[inverse.ravel()] == 1
    e = edges[single]
    return np.stack([snap.points[e[:, 0]], snap.points[e[:, 1]]], axis=1)
