#!/usr/bin/env python3
"""Independent reference for `gate-flow` (METHOD §6.1): a volume-of-fluid solution of the same
set-up with OpenFOAM's interFoam (Debian's `openfoam`, v1912): water 0.1 x 0.14 m at the left
wall of a tank 0.7 m long, a rigid gate 0.005 m thick from x = 0.1 m whose lower edge is 0.03 m
above the floor, released at t = 0. Laminar water and air, no-slip walls, an open top at
y = 0.2 m (the gate's top). The mesh is uniform square cells of side --cell, with the gate cut
out of it (five blocks); the case's fixed files are in analysis/gate_flow_vof/.

Writes reference/gate_flow_vof/vof_cell<MM>mm_series.csv (t, water levels at x = 0.05 and
0.09 m, the surge front, the volume upstream of the gate and the discharge under it) and
..._profiles.csv (the water depth every 1 mm along x at t = 0.05, 0.1, 0.2 s). A column's depth
is its water content, the integral of alpha over y (what a gauge reads with no air trapped);
the gauges and profiles read it through a hat window of half-width 8 mm centred on x
(sphfsi_data.gauge_depth, as the gate-flow case reads its particles);
the front is the largest x at which alpha crosses 0.5 along any row of cells; the discharge is
minus the time derivative of the upstream volume (central differences over the 5 ms writes).
Regenerate with

    apt-get install openfoam
    python3 analysis/gate_flow_vof.py --cell 0.0025
    python3 analysis/gate_flow_vof.py --cell 0.00125
    python3 analysis/gate_flow_vof.py --cell 0.000625 --procs 2
"""
import argparse
import os
import re
import shutil
import subprocess

import numpy as np

from sphfsi_data import GAUGE_X, PROFILE_X, gauge_depth

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIXED = os.path.join(ROOT, "analysis", "gate_flow_vof")

# METHOD §6.1 and the gate-flow case's defaults.
WATER_LENGTH, WATER_DEPTH = 0.1, 0.14
GATE_X, GATE_THICKNESS, GATE_GAP, TOP = 0.1, 0.005, 0.03, 0.2
FLOOR_LENGTH = 0.7
PROFILE_T = (0.05, 0.1, 0.2)

HEADER = "FoamFile\n{\n    version 2.0;\n    format ascii;\n    class dictionary;\n    object %s;\n}\n\n"


def cells(length, h):
    n = round(length / h)
    if abs(n * h - length) > 1e-9:
        raise SystemExit(f"error: --cell {h} does not divide {length} m into whole cells")
    return n


def block_mesh(h):
    xs, ys = [0.0, GATE_X, GATE_X + GATE_THICKNESS, FLOOR_LENGTH], [0.0, GATE_GAP, TOP]
    nx = [cells(xs[i + 1] - xs[i], h) for i in range(3)]
    ny = [cells(ys[j + 1] - ys[j], h) for j in range(2)]

    def v(i, j, k):
        return k * 12 + j * 4 + i

    verts = [f"    ({x} {y} {z})" for z in (0.0, h) for y in ys for x in xs]
    # The water's two blocks left of the gate, the gap under it, and two downstream.
    placed = [(0, 0), (0, 1), (1, 0), (2, 0), (2, 1)]
    blocks = []
    for i, j in placed:
        corners = [v(i, j, 0), v(i + 1, j, 0), v(i + 1, j + 1, 0), v(i, j + 1, 0)]
        corners += [c + 12 for c in corners]
        blocks.append(f"    hex ({' '.join(map(str, corners))}) ({nx[i]} {ny[j]} 1) simpleGrading (1 1 1)")
    top = [f"            ({v(i, 2, 0)} {v(i, 2, 1)} {v(i + 1, 2, 1)} {v(i + 1, 2, 0)})" for i in (0, 2)]
    sides = []
    for i, j in placed:
        sides.append(f"            ({v(i, j, 0)} {v(i, j + 1, 0)} {v(i + 1, j + 1, 0)} {v(i + 1, j, 0)})")
        sides.append(f"            ({v(i, j, 1)} {v(i + 1, j, 1)} {v(i + 1, j + 1, 1)} {v(i, j + 1, 1)})")
    return (HEADER % "blockMeshDict" + "vertices\n(\n" + "\n".join(verts) + "\n);\n\nblocks\n(\n"
            + "\n".join(blocks) + "\n);\n\nedges ();\n\nboundary\n(\n"
            + "    atmosphere\n    {\n        type patch;\n        faces\n        (\n" + "\n".join(top)
            + "\n        );\n    }\n    frontAndBack\n    {\n        type empty;\n        faces\n        (\n"
            + "\n".join(sides) + "\n        );\n    }\n);\n\n"
            + "defaultPatch { name walls; type wall; }\n\nmergePatchPairs ();\n")


def set_fields():
    return (HEADER % "setFieldsDict" + "defaultFieldValues ( volScalarFieldValue alpha.water 0 );\n"
            f"regions\n(\n    boxToCell\n    {{\n        box (0 0 -1) ({WATER_LENGTH} {WATER_DEPTH} 1);\n"
            "        fieldValues ( volScalarFieldValue alpha.water 1 );\n    }\n);\n")


def decompose(procs):
    return HEADER % "decomposeParDict" + f"numberOfSubdomains {procs};\nmethod scotch;\n"


def foam(case, *args, procs=1):
    env = dict(os.environ, WM_PROJECT_DIR="/usr/share/openfoam")
    cmd = list(args)
    if procs > 1 and args[0] == "interFoam":
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(procs)] + cmd + ["-parallel"]
    with open(os.path.join(case, f"log.{args[0]}"), "w") as log:
        subprocess.run(cmd + ["-case", case], check=True, stdout=log, stderr=subprocess.STDOUT, env=env)


def read_internal(path, width):
    """The internalField of an ASCII field file: one row per cell."""
    text = open(path).read()
    body = text[text.index("internalField"):]
    m = re.match(r"internalField\s+uniform\s+([^;]+);", body)
    if m:
        return None
    m = re.search(r"nonuniform\s+List<\w+>\s*(\d+)\s*\(", body)
    n = int(m.group(1))
    start = m.end()
    stop = body.index("\n)", start)
    values = np.array(body[start:stop].replace("(", " ").replace(")", " ").split(), dtype=float)
    return values.reshape(n, width) if width > 1 else values


def extract(case, h):
    times = sorted((float(d), d) for d in os.listdir(case) if re.fullmatch(r"[0-9.e-]+", d) and float(d) > 0)
    centres = read_internal(os.path.join(case, "0", "C"), 3)
    xc, yc = centres[:, 0], centres[:, 1]
    columns = np.unique(np.round(xc / h - 0.5).astype(int))
    col_of = np.round(xc / h - 0.5).astype(int)
    col_x = (columns + 0.5) * h
    rows = np.round(yc / h - 0.5).astype(int)
    upstream = xc < GATE_X
    series, profiles = [], {}
    alpha0 = read_internal(os.path.join(case, "0", "alpha.water"), 1)
    for t, name in [(0.0, "0")] + times:
        alpha = alpha0 if t == 0.0 else read_internal(os.path.join(case, name, "alpha.water"), 1)
        depth = np.bincount(col_of - columns[0], weights=alpha * h, minlength=len(columns))
        levels = list(gauge_depth(col_x, depth * h, GAUGE_X))
        front = 0.0
        for r in np.unique(rows):
            sel = np.where(rows == r)[0]
            order = sel[np.argsort(xc[sel])]
            a, x = alpha[order], xc[order]
            wet = np.where(a >= 0.5)[0]
            if len(wet) == 0:
                continue
            k = wet[-1]
            edge = x[k] + (h * (a[k] - 0.5) / (a[k] - a[k + 1]) if k + 1 < len(a) and x[k + 1] - x[k] < 1.5 * h else 0.5 * h)
            front = max(front, edge)
        series.append([t, *levels, front, float(np.sum(alpha[upstream]) * h * h)])
        for tp in PROFILE_T:
            if abs(t - tp) < 1e-9:
                profiles[tp] = gauge_depth(col_x, depth * h, PROFILE_X)
    series = np.array(series)
    discharge = -np.gradient(series[:, 4], series[:, 0])
    return np.column_stack([series, discharge]), profiles


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cell", type=float, required=True, help="side of the square cells [m]")
    ap.add_argument("--procs", type=int, default=1, help="MPI ranks for interFoam")
    ap.add_argument("--case", default=None, help="where the OpenFOAM case is built (default: a folder under /tmp)")
    ap.add_argument("--extract-only", action="store_true", help="read an existing case's results")
    ap.add_argument("--out", default=os.path.join(ROOT, "reference", "gate_flow_vof"))
    a = ap.parse_args()
    h = a.cell
    tag = f"cell{h * 1e3:g}mm"
    case = a.case or f"/tmp/sphfsi-gate-flow-vof-{tag}"
    if not a.extract_only:
        if shutil.which("interFoam") is None:
            raise SystemExit("error: interFoam not found (apt-get install openfoam)")
        shutil.rmtree(case, ignore_errors=True)
        shutil.copytree(FIXED, case)
        open(os.path.join(case, "system", "blockMeshDict"), "w").write(block_mesh(h))
        open(os.path.join(case, "system", "setFieldsDict"), "w").write(set_fields())
        open(os.path.join(case, "system", "decomposeParDict"), "w").write(decompose(a.procs))
        foam(case, "blockMesh")
        foam(case, "setFields")
        foam(case, "postProcess", "-func", "writeCellCentres", "-time", "0")
        if a.procs > 1:
            foam(case, "decomposePar")
        foam(case, "interFoam", procs=a.procs)
        if a.procs > 1:
            foam(case, "reconstructPar")
    data, profiles = extract(case, h)
    os.makedirs(a.out, exist_ok=True)
    source = (f"# interFoam (OpenFOAM v1912, Debian) VOF solution of gate-flow (METHOD 6.1), square cells of {h} m;\n"
              f"# written by analysis/gate_flow_vof.py --cell {h}\n")
    np.savetxt(os.path.join(a.out, f"vof_{tag}_series.csv"), data, delimiter=",", fmt="%.6g", comments="",
               header=source + "t_s,gauge_x0.05_depth_m,gauge_x0.09_depth_m,surge_front_m,upstream_volume_m2,discharge_m2ps")
    names = ",".join(f"depth_t{t:g}_m" for t in PROFILE_T)
    np.savetxt(os.path.join(a.out, f"vof_{tag}_profiles.csv"),
               np.column_stack([PROFILE_X] + [profiles[t] for t in PROFILE_T]), delimiter=",", fmt="%.6g",
               comments="", header=source + "# depth: the integral of alpha over y, seen through the gauges' hat window\nx_m," + names)
    print(f"wrote {a.out}/vof_{tag}_series.csv and _profiles.csv")


if __name__ == "__main__":
    main()
