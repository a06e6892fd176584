#!/usr/bin/env python3
"""Work-precision study of the 2D dam break: error against wall time for the predictor-corrector
at several fixed steps (and the CFL limit) and three ERK tables at several tolerances.

Error against the reference: the largest difference of the surge front Z = x/a from a
tight-tolerance reference run (Verner 8-5-6, rtol = atol = 1e-10, cfl = 0.05) over the probe
times. Error against the experiment: the RMSE of Z against Martin & Moyce (a = 2.25 in).
Members run two at a time with one thread each and are reused when their run.json exists
(delete the folder to start over).

usage: work_precision.py [--out DIR] [--dx 0.005] [--t-end 0.2] [--sphfsi build/sphfsi]
Writes DIR/work_precision.csv, DIR/work_precision.png and DIR/work_precision.md.
"""
import argparse
import concurrent.futures as cf
import csv
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sphfsi_data import ROOT, read_probes, run_member  # noqa: E402

TABLES = {"ARKODE_BOGACKI_SHAMPINE_4_2_3": "bs3", "ARKODE_DORMAND_PRINCE_7_4_5": "dp5",
          "ARKODE_VERNER_8_5_6": "verner6"}


def members(dx):
    m = [("reference", "erk:ARKODE_VERNER_8_5_6", ["dt=auto", "rtol=1e-10", "atol=1e-10", "cfl=0.05"])]
    m.append(("pc-cfl0.2", "pc", ["dt=auto", "cfl=0.2"]))
    for dt in [4e-5, 2e-5, 1e-5, 5e-6]:
        m.append((f"pc-dt{dt:g}", "pc", [f"dt={dt}"]))
    for table in TABLES:
        for rtol in [1e-3, 1e-4, 1e-5, 1e-6]:
            m.append((f"{TABLES[table]}-rtol{rtol:g}", f"erk:{table}", ["dt=auto", f"rtol={rtol}", f"atol={rtol}"]))
    return m


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "work-precision"))
    ap.add_argument("--dx", type=float, default=0.005)
    ap.add_argument("--t-end", type=float, default=0.2)
    ap.add_argument("--sphfsi", default=os.path.join(ROOT, "build", "sphfsi"))
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    ms = members(a.dx)
    with cf.ThreadPoolExecutor(a.jobs) as pool:
        runs = pool.map(lambda m: run_member(a.sphfsi, "dam-break", os.path.join(a.out, m[0]), m[1],
                                             [f"dx={a.dx}", f"t_end={a.t_end}", f"frame_interval={a.t_end}",
                                              "probe_interval=0.002", *m[2]]), ms)
        for folder in runs:
            print("done", folder, flush=True)

    ref = read_probes(os.path.join(a.out, "reference"))
    with open(os.path.join(a.out, "reference", "run.json")) as f:
        col = json.load(f)["parameters"]["column_width"]
    rows = []
    for name, integrator, sets in ms[1:]:
        folder = os.path.join(a.out, name)
        with open(os.path.join(folder, "run.json")) as f:
            r = json.load(f)
        row = {"member": name, "integrator": integrator, "settings": " ".join(sets), "status": r["status"],
               "wall_s": r["wall_time_s"], "steps": r["steps"],
               "rhs_evaluations": r["integrator"]["statistics"]["rhs_evaluations"],
               "stability_limited": r["integrator"]["statistics"]["stability_limited_steps"]}
        if r["status"] == "completed":
            p = read_probes(folder)
            row["error_vs_reference_Z"] = float(np.max(np.abs(p["surge_front_m"] - ref["surge_front_m"])) / col)
            row["rmse_vs_experiment_Z"] = r["results"].get("front_rmse_Z_martin_moyce")
        rows.append(row)
    fields = ["member", "integrator", "settings", "status", "wall_s", "steps", "rhs_evaluations",
              "stability_limited", "error_vs_reference_Z", "rmse_vs_experiment_Z"]
    with open(os.path.join(a.out, "work_precision.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    plot(a.out, rows)
    write_markdown(a.out, rows, a)


def family(row):
    return row["member"].split("-")[0]


def plot(out, rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for fam in sorted({family(r) for r in rows}):
        sel = [r for r in rows if family(r) == fam and r.get("error_vs_reference_Z") is not None]
        sel.sort(key=lambda r: r["wall_s"])
        t = [r["wall_s"] for r in sel]
        axes[0].loglog(t, [max(r["error_vs_reference_Z"], 1e-12) for r in sel], "o-", label=fam)
        axes[1].semilogx(t, [r["rmse_vs_experiment_Z"] for r in sel], "o-", label=fam)
    axes[0].set_ylabel("max |Z - Z_ref| (tight reference run)")
    axes[1].set_ylabel("RMSE of Z against Martin & Moyce")
    for ax in axes:
        ax.set_xlabel("wall time [s] (1 thread)")
        ax.grid(alpha=0.3, which="both")
        ax.legend()
    fig.suptitle("Dam break work-precision (surge front)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "work_precision.png"), dpi=120)


def write_markdown(out, rows, a):
    lines = [f"Dam break, dx = {a.dx} m, t_end = {a.t_end} s, one thread per run.", "",
             "| member | wall [s] | steps | RHS evals | stability-limited | error vs reference (Z) | RMSE vs experiment (Z) |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        e = r.get("error_vs_reference_Z")
        x = r.get("rmse_vs_experiment_Z")
        lines.append(f"| {r['member']} | {r['wall_s']:.2f} | {r['steps']} | {r['rhs_evaluations']} | "
                     f"{r['stability_limited']} | {'%.2e' % e if e is not None else r['status']} | "
                     f"{'%.3f' % x if x is not None else '-'} |")
    with open(os.path.join(out, "work_precision.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
