#!/usr/bin/env python3
"""The paper's Fig. 6: the oscillating plate's tip history for artificial viscosity
alpha = 1, 0.5, 0.2, 0.1, with pc and two ERK tables, overlaid; and a table of A/L and T c0/L
per alpha and integrator. Members run two at a time, one thread each, and are reused when
their run.json says completed.

usage: alpha_sensitivity.py [--out DIR] [--dx 0.004] [--t-end 0.6] [--set key=value ...]
Writes DIR/alpha_sensitivity.{csv,png,md}.
"""
import argparse
import concurrent.futures as cf
import csv
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sphfsi_data import ROOT, read_probes, run_member  # noqa: E402

ALPHAS = ["1", "0.5", "0.2", "0.1"]
INTEGRATORS = {"pc": "pc", "bs3": "erk:ARKODE_BOGACKI_SHAMPINE_4_2_3", "dp5": "erk:ARKODE_DORMAND_PRINCE_7_4_5"}


def member(a, label, integrator, alpha):
    sets = [f"alpha={alpha}", f"dx={a.dx}", f"t_end={a.t_end}", f"frame_interval={a.t_end}", *a.set]
    return run_member(a.sphfsi, "oscillating-plate", os.path.join(a.out, f"{label}-alpha{alpha}"), integrator, sets)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "alpha-sensitivity"))
    ap.add_argument("--dx", type=float, default=0.004)
    ap.add_argument("--t-end", type=float, default=0.6)
    ap.add_argument("--set", action="append", default=[], help="extra key=value for every member")
    ap.add_argument("--sphfsi", default=os.path.join(ROOT, "build", "sphfsi"))
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    members = [(label, integ, alpha) for label, integ in INTEGRATORS.items() for alpha in ALPHAS]
    with cf.ThreadPoolExecutor(a.jobs) as pool:
        folders = list(pool.map(lambda m: member(a, *m), members))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = []
    fig, axes = plt.subplots(1, len(INTEGRATORS), figsize=(5 * len(INTEGRATORS), 4), sharey=True)
    for (label, integ, alpha), folder in zip(members, folders):
        with open(os.path.join(folder, "run.json")) as f:
            r = json.load(f)
        res = r.get("results", {})
        rows.append({"integrator": integ, "alpha": alpha, "status": r["status"],
                     "amplitude_over_L": res.get("amplitude_over_L"), "period_c0_over_L": res.get("period_c0_over_L"),
                     "wall_s": r.get("wall_time_s")})
        if r["status"] == "completed":
            p = read_probes(folder)
            ax = axes[list(INTEGRATORS).index(label)]
            ax.plot(p["t"], p["tip_uy"] / r["parameters"]["plate_length"], label=f"alpha = {alpha}")
            ax.set_title(integ)
    for ax in axes:
        ax.set_xlabel("t [s]")
        ax.grid(alpha=0.3)
        ax.legend()
    axes[0].set_ylabel("tip u_y / L")
    extra = " ".join(a.set)
    fig.suptitle(f"Oscillating plate, dx = {a.dx} m {extra}: alpha sensitivity")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "alpha_sensitivity.png"), dpi=120)
    with open(os.path.join(a.out, "alpha_sensitivity.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    lines = [f"dx = {a.dx} m, t_end = {a.t_end} s {extra}", "", "| integrator | alpha | A/L | T c0/L | status |",
             "|---|---|---|---|---|"]
    for r in rows:
        fmt = lambda v: "-" if v is None else f"{v:.4f}"
        lines.append(f"| {r['integrator']} | {r['alpha']} | {fmt(r['amplitude_over_L'])} | "
                     f"{fmt(r['period_c0_over_L'])} | {r['status'][:40]} |")
    with open(os.path.join(a.out, "alpha_sensitivity.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
