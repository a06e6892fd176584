"""Readers for sphfsi run folders and the project's reference data (numpy, h5py)."""
import csv
import json
import os

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REFERENCE = os.environ.get("SPHFSI_REFERENCE_DIR", os.path.join(ROOT, "reference"))


def read_run(run_dir):
    with open(os.path.join(run_dir, "run.json")) as f:
        return json.load(f)


def read_probes(run_dir):
    """probes.csv as a dict of numpy arrays, keyed by column name."""
    with open(os.path.join(run_dir, "probes.csv")) as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float).reshape(-1, len(rows[0]))
    return {name: data[:, k] for k, name in enumerate(header)}


def read_frames(run_dir):
    """Yields (time, dict of datasets) for each frame of frames.h5."""
    import h5py
    with h5py.File(os.path.join(run_dir, "frames.h5"), "r") as f:
        for name in sorted(f["frames"]):
            g = f["frames"][name]
            yield float(g.attrs["time"]), {k: g[k][()] for k in g}


def read_reference(relative_path):
    """A reference CSV: '#' comments, a header line, numbers. Returns (columns, array)."""
    path = os.path.join(REFERENCE, relative_path)
    with open(path) as f:
        lines = [l.strip() for l in f if l.strip() and not l.startswith("#")]
    columns = lines[0].split(",")
    data = np.array([[float(v) for v in l.split(",")] for l in lines[1:]])
    return columns, data


def read_table(relative_path):
    """A reference table with a name column (reference/paper_tables): a list of rows, each a dict
    by the header's names, numbers as floats."""
    path = os.path.join(REFERENCE, relative_path)
    with open(path) as f:
        lines = [l.strip() for l in f if l.strip() and not l.startswith("#")]
    columns = lines[0].split(",")

    def cell(v):
        try:
            return float(v)
        except ValueError:
            return v
    return [dict(zip(columns, (cell(v) for v in l.split(",")))) for l in lines[1:]]


def table1():
    """The paper's Table 1 (the oscillating plate): {source: (A/L, T c0/L)}."""
    return {r["source"]: (r["amplitude_over_L"], r["period_c0_over_L"])
            for r in read_table("paper_tables/table1_oscillating_plate.csv")}


def table2():
    """The paper's Table 2 (the gate's stiffness sweep): {member: (G [Pa], K [Pa])}."""
    return {r["member"]: (r["shear_modulus_Pa"], r["bulk_modulus_Pa"])
            for r in read_table("paper_tables/table2_gate_stiffness.csv")}


GAUGE_HALF_WIDTH = 0.008  # [m] the gate-flow gauges' hat window, as cases/gate_flow.cpp's
GAUGE_X = (0.05, 0.09)  # [m] the gate-flow gauges, as cases/gate_flow.cpp's
PROFILE_X = np.arange(0.0, 0.7005, 0.001)  # where depth profiles are read [m]


def gauge_depth(x, volume, at, half_width=GAUGE_HALF_WIDTH):
    """The depth at x = at through a hat window of half-width b, sum V_i (1 - |x_i - at| / b)+ / b
    over particles (or cells, with V their water volume): the gate-flow case's gauges and the VOF
    reference's (analysis/gate_flow_vof.py). `at` may be an array."""
    at = np.atleast_1d(at)
    w = np.clip(1.0 - np.abs(x[None, :] - at[:, None]) / half_width, 0.0, None)
    return w @ volume / half_width


def run_member(sphfsi, case, folder, integrator, sets, threads=1):
    """Runs one member of a study (`sphfsi run CASE`) into folder, unless its run.json already
    says completed (studies resume). sets: a list of 'key=value'. Returns the folder."""
    import subprocess
    record = os.path.join(folder, "run.json")
    if os.path.exists(record):
        with open(record) as f:
            if json.load(f).get("status") == "completed":
                return folder
    args = [sphfsi, "run", case, "--out", folder, "--overwrite", "--no-plot", "--quiet", "--threads", str(threads),
            "--integrator", integrator]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=False)
    return folder
