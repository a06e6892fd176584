#!/usr/bin/env python3
"""Why the SPH plate under load is softer than the FEM: the first peak of the tip deflection
against the plane-strain FEM (reference/plate_under_load) for five discretisations, each at
dx = H/5, H/10, H/15, H/20: the paper's (artificial stress on), without the artificial stress,
with the kernel correction (`kernel_correction=true`), with both changes, and the
total-Lagrangian solid (`solid_formulation=total_lagrangian`, no artificial stress).

    analysis/plate_load_convergence.py [--sphfsi build/sphfsi] [--out sweeps/plate-load-convergence]

Two `sphfsi sweep`s (members in parallel; a rerun skips the finished ones), 1 N/kg so that the
plate stays in the small-deflection range where the linear FEM holds (the FEM at 10 N/kg,
scaled by 1/10: it is linear), t = 0-0.3 s (past the first peak). Prints the table of
docs/validation.md and writes docs/figures/plate_load_convergence.png. About 50 min on 2 cores.
"""
import argparse
import csv
import os
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from sphfsi_data import read_reference

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
H = 0.02
LOAD = 1.0
RESOLUTIONS = (5, 10, 15, 20)  # particles across the thickness
VARIANTS = [  # (label, artificial_stress, kernel_correction); None: the total-Lagrangian sweep
    ("paper's method (artificial stress)", "true", "false"),
    ("no artificial stress", "false", "false"),
    ("kernel correction + artificial stress", "true", "true"),
    ("kernel correction, no artificial stress", "false", "true"),
    ("total Lagrangian (no artificial stress)", None, None),
]


def fem_peak():
    _, fem = read_reference("plate_under_load/fem_tip_load10.csv")
    return fem[:, 1].max() * LOAD / 10.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sphfsi", default=os.path.join(ROOT, "build", "sphfsi"))
    ap.add_argument("--out", default=os.path.join(ROOT, "sweeps", "plate-load-convergence"))
    ap.add_argument("--figure", default=os.path.join(ROOT, "docs", "figures", "plate_load_convergence.png"))
    a = ap.parse_args()

    grid_dx = ["--grid", "dx=" + ",".join(repr(H / n) for n in RESOLUTIONS)]
    common = ["--no-plot", "--set", f"load={LOAD}", "t_end=0.3", "frame_interval=0.3"]
    total_out = a.out + "-total-lagrangian"
    subprocess.run([a.sphfsi, "sweep", "plate-under-load", "--out", a.out, *grid_dx,
                    "--grid", "artificial_stress=true,false", "--grid", "kernel_correction=false,true", *common],
                   check=True)
    subprocess.run([a.sphfsi, "sweep", "plate-under-load", "--out", total_out, *grid_dx,
                    "--set", "solid_formulation=total_lagrangian", *common], check=True)
    rows = {}
    for key, folder in (("updated", a.out), ("total", total_out)):
        with open(os.path.join(folder, "summary.csv")) as f:
            rows[key] = list(csv.DictReader(f))
    peak_fem = fem_peak()

    def peak(n, stress, correction):
        for r in rows["updated" if stress else "total"]:
            if (abs(float(r["dx"]) - H / n) < 1e-12 and (stress is None or (r["artificial_stress"] == stress
                    and r["kernel_correction"] == correction)) and r["status"] == "completed" and r["tip_uy_peak_m"]):
                return float(r["tip_uy_peak_m"])
        return None

    print(f"First peak of tip_uy at {LOAD:g} N/kg, against the FEM's {peak_fem:.5f} m:\n")
    print("| dx | " + " | ".join(label for label, _, _ in VARIANTS) + " |")
    print("|---|" + "---|" * len(VARIANTS))
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for n in RESOLUTIONS:
        cells = []
        for _, stress, correction in VARIANTS:
            p = peak(n, stress, correction)
            cells.append("failed" if p is None else f"{p:.5f} ({100 * (p / peak_fem - 1):+.1f} %)")
        print(f"| H/{n} | " + " | ".join(cells) + " |")
    for label, stress, correction in VARIANTS:
        pts = [(n, peak(n, stress, correction)) for n in RESOLUTIONS]
        pts = [(n, 100 * (p / peak_fem - 1)) for n, p in pts if p is not None]
        ax.plot([n for n, _ in pts], [e for _, e in pts], "o-", label=label)
    ax.axhspan(-5, 5, color="0.9", label="issue's 5 % band")
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xlabel("particles across the thickness (H / dx)")
    ax.set_ylabel("first peak of tip_uy vs FEM [%]")
    ax.set_title(f"plate-under-load, {LOAD:g} N/kg: SPH against the plane-strain FEM")
    ax.set_xticks(RESOLUTIONS)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(a.figure, dpi=120)
    print(f"\nwrote {a.figure}")


if __name__ == "__main__":
    main()
