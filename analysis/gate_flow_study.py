#!/usr/bin/env python3
"""The gate-flow study: sphfsi runs against the interFoam VOF reference (reference/gate_flow_vof).

    gate_flow_study.py OUT_PREFIX LABEL=RUN_DIR [LABEL=RUN_DIR ...]

Each run needs frames (frame_interval 0.005 s is what the reference has). Both sides are read
the same way: the water depth at x is the water's volume seen through a hat window of
half-width b = 8 mm centred on x, over b (for sphfsi, sum V_i (1 - |x_i - x| / b)+ / b with
V_i = m_i / rho_i; for the VOF, the same over its cells' alpha), read at the gauges x = 0.05
and 0.09 m and along x for the profiles, and
the surge front is the water's largest x (for sphfsi, the foremost particle plus half a
spacing). Writes OUT_PREFIX.md (differences from the finest VOF mesh at t = 0.05, 0.1, 0.15,
0.2 s) and OUT_PREFIX.png (levels and front against t, depth profiles at 0.05, 0.1, 0.2 s).
"""
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from sphfsi_data import GAUGE_X, PROFILE_X, REFERENCE, gauge_depth, read_frames, read_reference, read_run

PROFILE_T = (0.05, 0.1, 0.2)
TABLE_T = (0.05, 0.1, 0.15, 0.2)
GATE_X = 0.1


def vof_meshes():
    """[(cell side [m], series, (x, profiles))], coarsest first."""
    out = []
    for path in glob.glob(os.path.join(REFERENCE, "gate_flow_vof", "vof_cell*mm_series.csv")):
        tag = os.path.basename(path)[len("vof_cell"):-len("mm_series.csv")]
        _, series = read_reference(f"gate_flow_vof/vof_cell{tag}mm_series.csv")
        _, prof = read_reference(f"gate_flow_vof/vof_cell{tag}mm_profiles.csv")
        out.append((float(tag) * 1e-3, series, prof))
    return sorted(out, key=lambda m: -m[0])


def sph_series(run_dir):
    """(dx, rows of t, the gauges' depths, front, upstream volume; profiles by t)."""
    dx = read_run(run_dir)["parameters"]["dx"]
    rows, profiles = [], {}
    for t, f in read_frames(run_dir):
        fluid = f["kind"] == 0
        x = f["position"][fluid, 0]
        volume = f["mass"][fluid] / f["density"][fluid]
        levels = list(gauge_depth(x, volume, GAUGE_X))
        rows.append([t, *levels, x.max() + 0.5 * dx, volume[x < GATE_X].sum()])
        for tp in PROFILE_T:
            if abs(t - tp) < 1e-9:
                profiles[tp] = (PROFILE_X, gauge_depth(x, volume, PROFILE_X))
    return dx, np.array(rows), profiles


def main(prefix, runs):
    meshes = vof_meshes()
    if not meshes:
        raise SystemExit(f"error: no VOF reference in {REFERENCE}/gate_flow_vof (analysis/gate_flow_vof.py makes it)")
    ref_h, ref, _ = meshes[-1]
    names = ["level x=0.05", "level x=0.09", "surge front"]
    lines = [f"Differences from the VOF on its finest mesh ({ref_h * 1e3:g} mm cells), sphfsi minus VOF, mm:", "",
             "| run | dx [mm] | " + " | ".join(f"{n} at {t:g} s" for n in names for t in TABLE_T) + " |",
             "|---|---|" + "---|" * (len(names) * len(TABLE_T))]
    curves = []
    for label, h, data, prof in [(f"VOF {h * 1e3:g} mm", h, s, p) for h, s, p in meshes[:-1]] + \
            [(label,) + sph_series(run_dir) for label, run_dir in runs]:
        cells = []
        for col in (1, 2, 3):
            for t in TABLE_T:
                if data[:, 0].max() + 1e-9 < t:
                    cells.append("")
                    continue
                d = np.interp(t, data[:, 0], data[:, col]) - np.interp(t, ref[:, 0], ref[:, col])
                cells.append(f"{d * 1e3:+.1f}")
        lines.append(f"| {label} | {h * 1e3:g} | " + " | ".join(cells) + " |")
        curves.append((label, data, prof))
    with open(prefix + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))

    fig, axes = plt.subplots(2, 2, figsize=(12, 8))
    ref_x = meshes[-1][2][:, 0]
    for k, (ax, col) in enumerate(zip(axes[0], (1, 3))):
        ax.plot(ref[:, 0], ref[:, col], "k-", lw=2, label=f"VOF {ref_h * 1e3:g} mm")
        if col == 1:
            ax.plot(ref[:, 0], ref[:, 2], "k--", lw=2, label=f"VOF {ref_h * 1e3:g} mm, x = 0.09")
        for label, data, _ in curves:
            line, = ax.plot(data[:, 0], data[:, col], label=label)
            if col == 1:
                ax.plot(data[:, 0], data[:, 2], "--", color=line.get_color())
        ax.set_xlabel("t [s]")
        ax.set_ylabel("water level at x = 0.05 (solid) and 0.09 m (dashed) [m]" if col == 1 else "surge front [m]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    ax, ax2 = axes[1]
    for j, tp in enumerate(PROFILE_T):
        target = ax if tp < 0.2 else ax2
        target.plot(ref_x, meshes[-1][2][:, 1 + j], "k-", lw=2, label=f"VOF {ref_h * 1e3:g} mm, t = {tp:g} s")
        for label, data, prof in curves:
            if isinstance(prof, dict) and tp in prof:
                target.plot(*prof[tp], label=f"{label}, t = {tp:g} s")
    for a in (ax, ax2):
        a.set_xlabel("x [m]")
        a.set_ylabel("water depth [m]")
        a.axvspan(GATE_X, GATE_X + 0.005, color="0.8")
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle("Flow under a rigid gate: sphfsi against an interFoam VOF solution")
    fig.tight_layout()
    fig.savefig(prefix + ".png", dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    main(sys.argv[1], [a.split("=", 1) for a in sys.argv[2:]])
