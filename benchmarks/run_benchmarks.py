#!/usr/bin/env python3
"""Speed benchmarks of sphfsi: the cases users time, on 1 and 2 threads.

  dam-break-2d-{10k,40k,160k,640k}  2D dam break, pc, 200 fixed steps of dt = 0.2 h / c0
  dam-break-3d-200k                 3D dam break, pc, 100 fixed steps
  dam-break-run-5k                  the default dam break as users run it (dx = 2 mm, 5000
                                    particles, 0.3 s at the CFL step, frames and probes): the
                                    cost per pair of a flow that has mixed, which the 200 steps
                                    from the lattice above understate (docs/performance.md)
  plate                             oscillating plate, dx = 2 mm, pc at dt = 1e-5, 1.0 s
  gate-sphinxsys                    elastic gate at SPHinXsys' set-up (fluid 2.5 mm, solid
                                    1.25 mm, c0 = 23.4 m/s), full 0.4 s
  gate-paper                        elastic gate at the paper's set-up, full 0.4 s

Each benchmark runs with pc; the dam breaks and the plate also with BS3 at CFL 1 (the
integrator study's cheapest ERK setting, docs/integrators.md; for the dam break the whole
default run gives the front of pc, docs/performance.md), the plate with the total-Lagrangian
solid, the gates with BS3 at CFL 0.7 (the largest step the gate's stability study ran), with
the single-rate pc at the paper's dt and with the multi-rate pc (the default, and at SPHinXsys'
set-up also at the fluid's CFL step). Printed and written (benchmarks/results.csv, or --out)
per run: particles, steps, wall time, particle-steps per second (moving particles x steps /
wall time), ns per particle-neighbour interaction (time in
the right-hand side / (RHS evaluations x listed pairs); multi-rate runs count their slow
evaluations only, so theirs is not comparable), peak memory per particle. With the dam-break
sizes, a PNG of the time per step against the particle count (--plot).

usage: run_benchmarks.py [--sphfsi build/sphfsi] [--out FILE] [--only NAME ...] [--threads 1 2]
                         [--plot FILE.png]
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
C0 = (2e6 / 1000.0) ** 0.5  # the dam break's sound speed


def dam_break(dim, dx, steps, extra=()):
    dt = 0.2 * 1.3 * dx / C0
    return ("dam-break", [f"dim={dim}", f"dx={dx}", f"dt={dt}", f"t_end={steps * dt}",
                          f"frame_interval={steps * dt}", f"probe_interval={steps * dt}", *extra])


GATE_SPHINXSYS = ["dx_fluid=0.0025", "dx_fluid_far=0.0025", "dx_solid=0.00125", f"beta={1000 * 23.4 ** 2}"]
FULL_GATE = ["t_end=0.4", "frame_interval=0.4", "probe_interval=0.001"]
BS3 = "erk:ARKODE_BOGACKI_SHAMPINE_4_2_3"
UNIT = ["probe_interval=0.01", "frame_interval=1.0", "t_end=1.0"]

def bs3_at(cfl):
    """BS3, adaptive, its steps capped at this CFL number."""
    return ["integrator=" + BS3, "dt=auto", f"cfl={cfl}"]


BS3_CFL1 = bs3_at(1.0)


def pc_and_bs3(case, sets):
    """pc as given, and BS3 at its CFL-1 step over the same simulated time."""
    return [("pc", case, sets), ("bs3", case, [s for s in sets if not s.startswith("dt=")] + BS3_CFL1)]


MRI = ["integrator=mri:ARKODE_MRI_GARK_ERK33a", "substep_cfl=0.9"]

# name -> list of (variant label, case, settings)
BENCHMARKS = {
    "dam-break-2d-10k": pc_and_bs3(*dam_break(2, 0.1 / 71, 200)),
    "dam-break-2d-40k": pc_and_bs3(*dam_break(2, 0.1 / 141, 200)),
    "dam-break-2d-160k": pc_and_bs3(*dam_break(2, 0.1 / 283, 200)),
    "dam-break-2d-640k": pc_and_bs3(*dam_break(2, 0.1 / 566, 200)),
    "dam-break-3d-200k": pc_and_bs3(*dam_break(3, 0.1 / 36, 100, ["tank_width=0.1", "tank_length=0.3"])),
    "dam-break-run-5k": pc_and_bs3("dam-break", []),
    "plate": [
        ("pc", "oscillating-plate", ["dx=0.002", "dt=1e-5", *UNIT]),
        # BS3 at CFL 1, inside its stable range at alpha 0.1 (docs/integrators.md).
        ("bs3", "oscillating-plate", ["dx=0.002", *BS3_CFL1, *UNIT]),
        # The total-Lagrangian solid (not the paper's method): fixed pairs, no artificial stress.
        ("pc-total-lagrangian", "oscillating-plate", ["dx=0.002", "dt=1e-5", "solid_formulation=total_lagrangian", *UNIT]),
    ],
    "gate-sphinxsys": [
        ("pc", "elastic-gate", GATE_SPHINXSYS + FULL_GATE + ["substeps=1", "dt=3e-6"]),
        ("pc-multirate", "elastic-gate", GATE_SPHINXSYS + FULL_GATE),  # the default: dt 5e-6, its sub-steps from the gate's limit
        # The fluid's CFL step (c0 = 23.4 m/s) and as many gate sub-steps as its limit needs.
        ("pc-multirate-cfl", "elastic-gate", GATE_SPHINXSYS + FULL_GATE + ["substeps=0", "dt=auto"]),
        # The explicit schemes take the barrier explicitly, at its stable rule (dt_b from the step).
        ("bs3", "elastic-gate", GATE_SPHINXSYS + FULL_GATE + bs3_at(0.7) + ["barrier_dt=stable"]),
        # MRIStep, the fluid at twice its pc CFL step (3.9e-5 s lost a gate particle at 0.29 s), the
        # gate's fast steps at CFL 0.9 (README, `mri:COUPLING`).
        ("mri", "elastic-gate", GATE_SPHINXSYS + FULL_GATE + MRI + ["dt=2.6e-5", "barrier_dt=stable"]),
    ],
    "gate-paper": [
        ("pc", "elastic-gate", FULL_GATE + ["substeps=1", "dt=3e-6"]),
        ("pc-multirate", "elastic-gate", FULL_GATE),
        ("bs3", "elastic-gate", FULL_GATE + bs3_at(0.7) + ["barrier_dt=stable"]),
        ("mri", "elastic-gate", FULL_GATE + MRI + ["dt=1.5e-5", "barrier_dt=stable"]),  # three times the default's fluid step
    ],
}


def run_one(sphfsi, name, variant, case, sets, threads, workdir):
    out = os.path.join(workdir, f"{name}-{variant}-{threads}")
    args = [sphfsi, "run", case, "--out", out, "--overwrite", "--no-plot", "--quiet", "--threads", str(threads)]
    for s in sets:
        args += ["--set", s]
    proc = subprocess.Popen(args)
    _, status, usage = os.wait4(proc.pid, 0)
    with open(os.path.join(out, "run.json")) as f:
        r = json.load(f)
    if status != 0:  # recorded, and the other benchmarks go on
        print(f"benchmark {name} ({variant}, {threads} threads): {r.get('status', 'failed')}", file=sys.stderr)
        return None
    st = r["integrator"]["statistics"]
    pairs = r["neighbor_list"]["pairs"]
    moving = r["particles"]["moving"]
    return {
        "benchmark": name, "integrator": variant, "threads": threads, "moving_particles": moving,
        "all_particles": r["particles"]["total"], "steps": r["steps"], "wall_s": round(r["wall_time_s"], 3),
        "particle_steps_per_s": round(moving * r["steps"] / r["wall_time_s"]),
        "ns_per_interaction": round(1e9 * st["rhs_seconds"] / (st["rhs_evaluations"] * pairs), 3),
        "seconds_per_step": r["wall_time_s"] / r["steps"],
        "peak_memory_bytes_per_particle": round(usage.ru_maxrss * 1024 / r["particles"]["total"]),
        "results": json.dumps({k: round(v, 6) for k, v in r.get("results", {}).items() if isinstance(v, float)}),
    }


def plot_scaling(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for threads in sorted({r["threads"] for r in rows}):
        pts = sorted((r["moving_particles"], r["seconds_per_step"]) for r in rows
                     if r["benchmark"].startswith("dam-break-2d") and r["integrator"] == "pc" and r["threads"] == threads)
        if pts:
            ax.loglog(*zip(*pts), "o-", label=f"{threads} thread{'s' if threads > 1 else ''}")
    if ax.lines:
        n0, t0 = ax.lines[0].get_xdata()[0], ax.lines[0].get_ydata()[0]
        ax.loglog([n0, 64 * n0], [t0, 64 * t0], "k:", label="linear")
    ax.set_xlabel("fluid particles")
    ax.set_ylabel("wall time per pc step [s]")
    ax.set_title("2D dam break: cost per step")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sphfsi", default=os.path.join(ROOT, "build", "sphfsi"))
    ap.add_argument("--out", default=os.path.join(ROOT, "benchmarks", "results.csv"))
    ap.add_argument("--only", nargs="+", choices=list(BENCHMARKS), help="these benchmarks only")
    ap.add_argument("--variants", nargs="+", help="these integrator variants only (pc, bs3, pc-multirate, mri, ...)")
    ap.add_argument("--threads", nargs="+", type=int, default=[1, 2])
    ap.add_argument("--plot", help="PNG of the time per step against the particle count")
    a = ap.parse_args()
    rows, failed = [], []
    with tempfile.TemporaryDirectory(prefix="sphfsi-bench-") as tmp:
        for name in a.only or BENCHMARKS:
            for variant, case, sets in BENCHMARKS[name]:
                if a.variants and variant not in a.variants:
                    continue
                for threads in a.threads:
                    row = run_one(a.sphfsi, name, variant, case, sets, threads, tmp)
                    if row is None:
                        failed.append(f"{name} {variant} {threads}")
                        continue
                    rows.append(row)
                    print(", ".join(f"{k}={v}" for k, v in row.items() if k != "seconds_per_step"), flush=True)
                    with open(a.out, "w", newline="") as f:  # after every run: an interrupted set keeps its rows
                        w = csv.DictWriter(f, fieldnames=list(rows[0]))
                        w.writeheader()
                        w.writerows(rows)
    if not rows:
        sys.exit("no benchmark ran")
    for key in sorted({(r["benchmark"], r["integrator"]) for r in rows}):
        by_threads = {r["threads"]: r["wall_s"] for r in rows if (r["benchmark"], r["integrator"]) == key}
        if 1 in by_threads and 2 in by_threads:
            print(f"{key[0]} {key[1]}: speed-up on 2 threads {by_threads[1] / by_threads[2]:.2f}")
    if a.plot:
        plot_scaling(rows, a.plot)
    if failed:
        sys.exit("failed: " + ", ".join(failed))


if __name__ == "__main__":
    main()
