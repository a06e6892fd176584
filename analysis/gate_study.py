#!/usr/bin/env python3
"""The elastic-gate study: sphfsi runs and the published codes against the experiment.

    gate_study.py OUT_PREFIX LABEL=RUN_DIR [LABEL=RUN_DIR ...]

Every curve (each run's probes and each code's digitised curve in reference/antoci_elastic_gate)
is scored the same way as the run's own `results`: linear interpolation at the experiment's
sample times (the Project-Chrono digitisation) up to 0.4 s, RMSE in x and y. Writes
OUT_PREFIX.md (a Markdown table) and OUT_PREFIX.png (all tip histories over the experiment).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from plot_run import GATE_CURVES
from sphfsi_data import read_probes, read_reference, read_run


def rmse(t, u, t_exp, u_exp):
    """RMSE at the experimental times within the curve's own time range (and its point count)."""
    keep = (t_exp >= t.min() - 1e-9) & (t_exp <= t.max() + 1e-9)
    if not keep.any():
        return float("nan"), 0
    return float(np.sqrt(np.mean((np.interp(t_exp[keep], t, u) - u_exp[keep]) ** 2))), int(keep.sum())


def main(prefix, runs):
    exp = {a: read_reference(f"antoci_elastic_gate/exp_antoci2007_{a}__chrono.csv")[1] for a in "xy"}
    rows, curves = [], []
    for label, run_dir in runs:
        run, probes = read_run(run_dir), read_probes(run_dir)
        scores = [rmse(probes["t"], probes[f"tip_u{a}"], exp[a][:, 0], exp[a][:, 1]) for a in "xy"]
        r = run.get("results", {})
        rows.append((f"sphfsi {label}", run["particles"]["total"], scores, r.get("tip_ux_max"), r.get("tip_ux_max_time"),
                     r.get("tip_uy_max"), run.get("wall_time_s"), r.get("penetrations_max")))
        curves.append((f"sphfsi {label}", {a: (probes["t"], probes[f"tip_u{a}"]) for a in "xy"}))
    for path, label, _ in GATE_CURVES[1:]:
        data = {a: read_reference("antoci_elastic_gate/" + path.format(a))[1] for a in "xy"}
        scores = [rmse(data[a][:, 0], data[a][:, 1], exp[a][:, 0], exp[a][:, 1]) for a in "xy"]
        k = int(np.argmax(data["x"][:, 1]))
        rows.append((label, None, scores, data["x"][k, 1], data["x"][k, 0], data["y"][:, 1].max(), None, None))
        curves.append((label, {a: (data[a][:, 0], data[a][:, 1]) for a in "xy"}))

    def fmt(v, scale=1.0, digits=1):
        return "" if v is None else f"{v * scale:.{digits}f}"

    lines = ["| curve | particles | tip_ux RMSE [mm] (points) | tip_uy RMSE [mm] (points) | ux max [mm] | at t [s] | uy max [mm] | wall [s] | penetrations max |",
             "|---|---|---|---|---|---|---|---|---|"]
    for name, n, (sx, sy), uxm, uxt, uym, wall, pen in rows:
        lines.append(f"| {name} | {n or ''} | {fmt(sx[0], 1e3)} ({sx[1]}) | {fmt(sy[0], 1e3)} ({sy[1]}) | {fmt(uxm, 1e3)} | "
                     f"{fmt(uxt, 1, 3)} | {fmt(uym, 1e3)} | {fmt(wall, 1, 0)} | {fmt(pen, 1, 0)} |")
    with open(prefix + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for ax, a in zip(axes, "xy"):
        ax.plot(exp[a][:, 0], exp[a][:, 1], "ko", mfc="none", label="experiment (Antoci et al. 2007)")
        for name, c in curves:
            ax.plot(*c[a], "-" if name.startswith("sphfsi") else "--", lw=2 if name.startswith("sphfsi") else 1, label=name)
        ax.set_xlim(0, 0.4)
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"tip u{a} [m]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(prefix + ".png", dpi=120)


if __name__ == "__main__":
    main(sys.argv[1], [tuple(arg.split("=", 1)) for arg in sys.argv[2:]])
