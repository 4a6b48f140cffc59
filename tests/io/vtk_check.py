#!/usr/bin/python3
"""Reads a ParaView series written by flexmbd (docs/paraview.md) back with Debian's VTK
(python3-vtk9: vtkXMLUnstructuredGridReader; the .pvd is parsed as XML) and checks it against
the run's CSV: the .pvd lists every row's time; the point at each position sensor's material
point (found by its reference position, x - displacement) is where the sensor says, and moves
at the velocity sensor's velocity; optionally, the displacement is zero in the first file and
every joint has its two vertices. Prints one JSON line of what it measured; exit status 1 when
a check fails (the message says which), 2 on bad usage.

  vtk_check.py PVD CSV [--point SENSOR BODY X Y Z]... [--velocity SENSOR BODY X Y Z]...
               [--tol M] [--zero-at-start] [--joints N] [--meshio]
"""
import argparse
import csv
import json
import os
import re
import sys
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy


def read_pvd(path):
    root = ET.parse(path).getroot()
    if root.get("type") != "Collection":
        raise SystemExit(f"{path}: not a VTK Collection")
    folder = os.path.dirname(path)
    return [(float(d.get("timestep")), os.path.join(folder, d.get("file")))
            for d in root.iter("DataSet")]


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    return header, [[float(x) for x in r] for r in rows[1:] if r]


def body_names(path):
    """The names the body array indexes, from the comment at the top of the file."""
    names = {}
    with open(path) as f:
        for line in f:
            m = re.match(r"body (\d+): (.*)$", line.rstrip("\n"))
            if m:
                names[int(m.group(1))] = m.group(2)
            if line.startswith("<VTKFile"):
                break
    return [names[i] for i in range(len(names))]


def read_vtu(path):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    if reader.GetErrorCode() != 0:
        raise SystemExit(f"{path}: the VTK reader failed")
    grid = reader.GetOutput()
    pd, cd, fd = grid.GetPointData(), grid.GetCellData(), grid.GetFieldData()
    return {
        "x": vtk_to_numpy(grid.GetPoints().GetData()),
        "d": vtk_to_numpy(pd.GetArray("displacement")),
        "v": vtk_to_numpy(pd.GetArray("velocity")),
        "body": vtk_to_numpy(pd.GetArray("body")),
        "cell_joint": vtk_to_numpy(cd.GetArray("joint")),
        "cell_types": [grid.GetCellType(i) for i in range(grid.GetNumberOfCells())],
        "time": fd.GetArray("TimeValue").GetValue(0),
        "bodies": body_names(path),
    }


def find_point(frame, body, ref, path):
    if body not in frame["bodies"]:
        raise SystemExit(f"{path}: no body '{body}' in body_names {frame['bodies']}")
    b = frame["bodies"].index(body)
    best, dist = -1, float("inf")
    for i in range(len(frame["x"])):
        if frame["body"][i] != b:
            continue
        r = frame["x"][i] - frame["d"][i]
        di = sum((r[k] - ref[k]) ** 2 for k in range(3)) ** 0.5
        if di < dist:
            best, dist = i, di
    return best, dist


def main():
    p = argparse.ArgumentParser()
    p.add_argument("pvd")
    p.add_argument("csv")
    p.add_argument("--point", nargs=5, action="append", default=[])
    p.add_argument("--velocity", nargs=5, action="append", default=[])
    p.add_argument("--tol", type=float, default=1e-9)
    p.add_argument("--zero-at-start", action="store_true")
    p.add_argument("--joints", type=int, default=-1)
    p.add_argument("--meshio", action="store_true",
                   help="also read the first file with meshio: the same points and cells")
    a = p.parse_args()

    series = read_pvd(a.pvd)
    header, rows = read_csv(a.csv)
    fail = []
    if len(series) != len(rows):
        fail.append(f"the .pvd lists {len(series)} files, the CSV has {len(rows)} rows")
    if any(t != r[0] for (t, _), r in zip(series, rows)):
        fail.append("a .pvd time differs from its CSV row's t")
    checks = [(s, b, [float(x) for x in xyz], "x") for s, b, *xyz in a.point]
    checks += [(s, b, [float(x) for x in xyz], "v") for s, b, *xyz in a.velocity]
    label = lambda s, kind: f"{s} {'position' if kind == 'x' else 'velocity'}"
    worst = {label(s, kind): 0.0 for s, _, _, kind in checks}
    start = 0.0
    points = None
    for n, ((t, path), row) in enumerate(zip(series, rows)):
        f = read_vtu(path)
        if f["time"] != t:
            fail.append(f"{path}: TimeValue {f['time']} is not the .pvd's {t}")
        if points is None:
            points = []
            for s, b, ref, kind in checks:
                i, dist = find_point(f, b, ref, path)
                if dist > a.tol:
                    fail.append(f"no point of {b} at {ref}: the nearest is {dist} m away")
                points.append(i)
            start = float(abs(f["d"]).max()) if len(f["d"]) else 0.0
            joints = sum(1 for j, c in zip(f["cell_joint"], f["cell_types"]) if j >= 0 and c == 1)
            if a.joints >= 0 and joints != 2 * a.joints:
                fail.append(f"{joints} joint vertices, expected {2 * a.joints}")
        for (s, b, ref, kind), i in zip(checks, points):
            # The sensor's columns: all three, or the one its `component` keeps.
            cols = [(k, header.index(f"{s}.{a}")) for k, a in enumerate("xyz")
                    if f"{s}.{a}" in header]
            if not cols:
                raise SystemExit(f"no column of sensor {s} in the CSV")
            value = f["x"][i] if kind == "x" else f["v"][i]
            err = max(abs(value[k] - row[c]) for k, c in cols)
            worst[label(s, kind)] = max(worst[label(s, kind)], err)
    for key, err in worst.items():
        if not err <= a.tol:
            fail.append(f"{key}: largest difference from the sensor {err} > {a.tol}")
    if a.zero_at_start and not start <= a.tol:
        fail.append(f"largest displacement in the first file {start} > {a.tol}")
    if a.meshio:
        import meshio
        m = meshio.read(series[0][1])
        first = read_vtu(series[0][1])
        if len(m.points) != len(first["x"]):
            fail.append("meshio reads another number of points than VTK")
        if sum(len(c.data) for c in m.cells) != len(first["cell_types"]):
            fail.append("meshio reads another number of cells than VTK (a cell type it drops?)")
    print(json.dumps({"files": len(series), "points": 0 if points is None else len(f["x"]),
                      "largest_difference": worst, "first_displacement": start,
                      "problems": fail}))
    return 1 if fail else 0


if __name__ == "__main__":
    sys.exit(main())
