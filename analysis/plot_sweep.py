#!/usr/bin/env python3
"""Family plots of a sweep: `plot_sweep.py SWEEP_DIR` (sphfsi sweep calls it at the end).

For each probe column every member has, one panel with a curve per member; for the elastic
gate the tip displacements with the experiment (the paper's Figs. 12-16). Writes
SWEEP_DIR/family_<column>.png.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from sphfsi_data import read_probes, read_reference, read_run


def main(sweep_dir):
    with open(os.path.join(sweep_dir, "summary.csv")) as f:
        members = [row["member"] for row in csv.DictReader(f) if row["status"] == "completed"]
    runs = [(m, read_run(os.path.join(sweep_dir, m)), read_probes(os.path.join(sweep_dir, m))) for m in members]
    if not runs:
        return
    columns = [c for c in runs[0][2] if c != "t" and all(c in p for _, _, p in runs)]
    for column in columns:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        if runs[0][1]["case"] == "elastic-gate" and column in ("tip_ux", "tip_uy"):
            _, ref = read_reference(f"antoci_elastic_gate/exp_antoci2007_{column[-1]}__chrono.csv")
            ax.plot(ref[:, 0], ref[:, 1], "ko", mfc="none", label="experiment (Antoci et al. 2007)")
        for name, _, probes in runs:
            ax.plot(probes["t"], probes[column], label=name)
        ax.set_xlabel("t [s]")
        ax.set_ylabel(column)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        ax.set_title(f"{os.path.basename(os.path.normpath(sweep_dir))}: {column}")
        fig.tight_layout()
        fig.savefig(os.path.join(sweep_dir, f"family_{column}.png"), dpi=120)
        plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1])
