#!/usr/bin/env python3
"""Plots of one sphfsi run against the reference data: `plot_run.py RUN_DIR`.

Writes PNG files into RUN_DIR: the probe histories (every case), and per case
dam-break: surge front against Martin & Moyce (1952) and Koshizuka & Oka (1996);
gate-flow: water depth along x at t = 0, 0.05, 0.1, 0.2 s and the gauges and the front against t,
both against the interFoam VOF reference (reference/gate_flow_vof);
hydrostatic-tank: bottom pressure against rho0 g H;
elastic-gate: the tip displacement against the experiment and other codes, and particle
snapshots (by body and by pressure) every 0.08 s as the paper's Fig. 8.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from sphfsi_data import PROFILE_X, gauge_depth, read_frames, read_probes, read_reference, read_run, table1


def save_plot(fig, ax, path, xlabel, ylabel, title):
    """Labels, grid and legend of a one-axes figure, written to path and closed."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_probes(run_dir, run, probes):
    names = [n for n in probes if n != "t"]
    fig, axes = plt.subplots(len(names), 1, figsize=(7, 2.2 * len(names)), sharex=True, squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        ax.plot(probes["t"], probes[name])
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(f"{run['case']}: probes ({run['integrator']['name']})")
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "probes.png"), dpi=120)
    plt.close(fig)


def plot_dam_break(run_dir, run, probes):
    p = run["parameters"]
    a, g = p["column_width"], p["gravity"]
    T = probes["t"] * np.sqrt(2 * g / a)
    Z = probes["surge_front_m"] / a
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.plot(T, Z, "k-", label=f"sphfsi ({run['integrator']['name']}, dx = {p['dx']} m)")
    for path, label, style in [
        ("dam_break_2d/surge_front_martin_moyce1952_n2_2_a2.25in.csv", "Martin & Moyce 1952, a = 2.25 in", "o"),
        ("dam_break_2d/surge_front_martin_moyce1952_n2_2_a1.125in.csv", "Martin & Moyce 1952, a = 1.125 in", "s"),
        ("dam_break_2d/surge_front_koshizuka_oka1996_pysph.csv", "Koshizuka & Oka 1996", "^"),
    ]:
        _, ref = read_reference(path)
        keep = ref[:, 0] <= T.max() * 1.05
        ax.plot(ref[keep, 0], ref[keep, 1], style, mfc="none", label=label)
    ax.set_xlabel(r"$T = t\sqrt{2g/a}$")
    ax.set_ylabel(r"$Z = x_{front}/a$")
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title("Dam break: surge front")
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "surge_front.png"), dpi=120)
    plt.close(fig)
    sensors = [n for n in probes if n.endswith("_Pa")]  # the user's pressure probes
    if sensors:
        H, rho0 = p["column_height"], p["rho0"]
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for name in sensors:
            ax.plot(probes["t"] * np.sqrt(g / H), probes[name] / (rho0 * g * H), label=name[:-3])
        save_plot(fig, ax, os.path.join(run_dir, "pressures.png"), r"$t\sqrt{g/H}$", r"$p / (\rho_0 g H)$",
                  f"Dam break: pressure sensors (H = {H} m, dx = {p['dx']} m)")


def plot_gate_flow(run_dir, run, probes):
    """Water depth along x at t = 0, 0.05, 0.1, 0.2 s against the VOF reference (where the run is
    its set-up), the particles at those times, and the gauges and the front against t."""
    dx = run["parameters"]["dx"]
    vof_file = run.get("results", {}).get("vof_reference", "")
    vof = vof_file.endswith(".csv")
    if vof:
        _, series = read_reference(vof_file)
        columns, profiles = read_reference(vof_file.replace("_series.csv", "_profiles.csv"))
    wanted = [0.0, 0.05, 0.1, 0.2]
    fig, axes = plt.subplots(2, 1, figsize=(8, 7))
    done = set()
    for t, f in read_frames(run_dir):
        match = [w for w in wanted if abs(t - w) < 1e-9 and w not in done]
        if not match:
            continue
        done.add(match[0])
        fluid = f["kind"] == 0
        x, y = f["position"][fluid, 0], f["position"][fluid, 1]
        depth = gauge_depth(x, f["mass"][fluid] / f["density"][fluid], PROFILE_X)
        line, = axes[0].plot(PROFILE_X, depth, label=f"sphfsi, t = {t:.2f} s")
        name = f"depth_t{match[0]:g}_m"
        if vof and name in columns:
            axes[0].plot(profiles[:, 0], profiles[:, columns.index(name)], "--", color=line.get_color(),
                         label=f"VOF, t = {t:.2f} s")
        if t == 0.0:
            walls = f["kind"] == 1
            axes[1].scatter(f["position"][walls, 0], f["position"][walls, 1], s=1, c="0.5")
        axes[1].scatter(x, y, s=1, label=f"t = {t:.2f} s")
    axes[0].set_ylabel("water depth (8 mm hat window) [m]")
    axes[0].set_title("Flow under a rigid gate: water depth along x" + (" (dashed: interFoam VOF)" if vof else ""))
    axes[1].set_xlabel("x [m]")
    axes[1].set_ylabel("y [m]")
    axes[1].set_aspect("equal")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(markerscale=5, fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "free_surface_profiles.png"), dpi=120)
    plt.close(fig)
    if not vof:
        return
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k, (column, label) in enumerate([("gauge_x0.05_depth_m", "gauge x = 0.05 m"), ("gauge_x0.09_depth_m", "gauge x = 0.09 m"),
                                         ("surge_front_m", "surge front")]):
        offset = 0.5 * dx if column == "surge_front_m" else 0.0
        line, = ax.plot(probes["t"], probes[column] + offset, label=f"sphfsi, {label}")
        ax.plot(series[:, 0], series[:, 1 + k], "--", color=line.get_color(), label=f"VOF, {label}")
    save_plot(fig, ax, os.path.join(run_dir, "gate_flow_vof.png"), "t [s]", "[m]",
              f"Gate flow against VOF, dx = {dx} m (front: foremost particle + dx/2)")


def plot_hydrostatic(run_dir, run, probes):
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(probes["t"], probes["bottom_pressure_Pa"], label="bottom pressure (floor wall layer, middle half)")
    ax.plot(probes["t"], probes["hydrostatic_pressure_Pa"], "k--", label=r"$\rho_0 g H$")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("p [Pa]")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "bottom_pressure.png"), dpi=120)
    plt.close(fig)


def thin_plate(run):
    """Thin-plate (Euler-Bernoulli, plane strain) first mode: period and tip amplitude."""
    p = run["parameters"]
    K, G, rho = p["bulk_modulus"], p["shear_modulus"], p["rho_solid"]
    if p.get("youngs_modulus") not in (None, "auto"):
        E, nu = p["youngs_modulus"], p["poisson_ratio"]
    else:
        E, nu = 9 * K * G / (3 * K + G), (3 * K - 2 * G) / (2 * (3 * K + G))
    L, H = p["plate_length"], p["plate_thickness"]
    k = p.get("kL", 1.875) / L
    omega = np.sqrt(E * H**2 * k**4 / (12 * rho * (1 - nu**2)))
    c0 = np.sqrt(K / rho)
    return omega, c0, L


def plot_oscillating_plate(run_dir, run, probes):
    omega, c0, L = thin_plate(run)
    v0L = run["parameters"]["v0L"]
    t = probes["t"]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(t, probes["tip_uy"] / L, "k-", label=f"sphfsi ({run['integrator']['name']}, dx = {run['parameters']['dx']:.4g} m)")
    ax.plot(t, v0L * c0 / omega * np.sin(omega * t) / L, "b--", label="thin-plate theory")
    res = run.get("results", {})
    lines = [f"{n}: {a:.3f} / {T:.2f}" for n, (a, T) in table1().items()]  # the paper's Table 1
    if "amplitude_over_L" in res and "period_c0_over_L" in res:
        lines.insert(0, f"sphfsi: {res['amplitude_over_L']:.3f} / {res['period_c0_over_L']:.2f}")
    ax.text(0.98, 0.02, "A/L / T c0/L\n" + "\n".join(lines), transform=ax.transAxes, ha="right", va="bottom",
            fontsize=8, family="monospace", bbox=dict(fc="white", alpha=0.8))
    ax.set_xlabel("t [s]")
    ax.set_ylabel("tip $u_y$ / L")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right")
    ax.set_title("Oscillating plate: tip displacement")
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "tip_history.png"), dpi=120)
    plt.close(fig)


def plot_plate_under_load(run_dir, run, probes):
    load = run["parameters"]["load"]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(probes["t"], probes["tip_uy"], "k-", label=f"sphfsi ({run['integrator']['name']}, dx = {run['parameters']['dx']:.4g} m)")
    path = f"plate_under_load/fem_tip_load{load:g}.csv"
    try:
        _, fem = read_reference(path)
        ax.plot(fem[:, 0], fem[:, 1], "r--", label="linear-elastic FEM (analysis/plate_fem.py)")
    except OSError:
        pass
    save_plot(fig, ax, os.path.join(run_dir, "tip_history.png"), "t [s]", "tip $u_y$ [m]",
              f"Plate under a body force of {load:g} N/kg")


# The curves of the elastic gate's tip (reference/antoci_elastic_gate); the experiment first.
GATE_CURVES = [
    ("exp_antoci2007_{}__chrono.csv", "experiment (Antoci et al. 2007)", "ko"),
    ("sph_antoci2007_{}__chrono.csv", "SPH, Antoci et al. 2007", "b--"),
    ("isphsph_khayyer2018_{}__ng2020.csv", "ISPH-SPH, Khayyer et al. 2018", "g-."),
    ("sphvcpm_ng2020_{}.csv", "SPH-VCPM, Ng et al. 2020", "m:"),
    ("sphfem_yang2012_{}__chrono.csv", "SPH-FEM, Yang et al. 2012", "c--"),
]


def plot_elastic_gate(run_dir, run, probes):
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for ax, axis in zip(axes, "xy"):
        for path, label, style in GATE_CURVES:
            _, ref = read_reference("antoci_elastic_gate/" + path.format(axis))
            ax.plot(ref[:, 0], ref[:, 1], style, mfc="none", label=label)
        rmse = run.get("results", {}).get(f"tip_u{axis}_rmse")
        label = "sphfsi" + (f" (RMSE {1000 * rmse:.1f} mm)" if rmse is not None else "")
        ax.plot(probes["t"], probes[f"tip_u{axis}"], "r-", lw=2, label=label)
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"tip u{axis} [m]")
        ax.set_xlim(0, 0.4)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    p = run["parameters"]
    fig.suptitle(f"Elastic gate: free-end displacement ({run['integrator']['name']}, {run['particles']['total']} particles, dx {p['dx']} m; "
                 f"dx_fluid {p.get('dx_fluid')}, dx_fluid_far {p.get('dx_fluid_far')}, dx_solid {p.get('dx_solid')})")
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "tip_displacement.png"), dpi=120)
    plt.close(fig)
    frames = [(t, f) for t, f in read_frames(run_dir) if abs(t / 0.08 - round(t / 0.08)) < 1e-6]
    if not frames:
        return
    fig, axes = plt.subplots(2, len(frames), figsize=(3 * len(frames), 6), squeeze=False)
    for k, (t, f) in enumerate(frames):
        x, kind = f["position"], f["kind"]
        moving = kind != 1
        for row, colour in enumerate([f["body"][moving], f["pressure"][moving]]):
            ax = axes[row, k]
            ax.scatter(x[kind == 1, 0], x[kind == 1, 1], s=0.3, c="0.6")
            ax.scatter(x[moving, 0], x[moving, 1], s=0.5, c=colour, cmap="jet" if row else "viridis",
                       vmin=0 if row else None, vmax=1500 if row else None)
            ax.set_xlim(-0.005, 0.25)
            ax.set_ylim(-0.005, 0.16)
            ax.set_aspect("equal")
            ax.set_xticks([])
            ax.set_yticks([])
        axes[0, k].set_title(f"t = {t:.2f} s")
    axes[0, 0].set_ylabel("body")
    axes[1, 0].set_ylabel("pressure 0-1500 Pa")
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "snapshots.png"), dpi=120)
    plt.close(fig)


CASE_PLOTS = {"elastic-gate": plot_elastic_gate, "oscillating-plate": plot_oscillating_plate, "plate-under-load": plot_plate_under_load, "dam-break": plot_dam_break, "gate-flow": plot_gate_flow, "hydrostatic-tank": plot_hydrostatic}


def main(run_dir):
    run = read_run(run_dir)
    probes = read_probes(run_dir)
    plot_probes(run_dir, run, probes)
    if run["case"] in CASE_PLOTS:
        CASE_PLOTS[run["case"]](run_dir, run, probes)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_run.py RUN_DIR")
    main(sys.argv[1])
