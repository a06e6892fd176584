#!/usr/bin/env python3
"""Speed of the SPH core: the 2D dam break at about 10k, 40k and 160k fluid particles and one 3D
size, with the predictor-corrector on 1 and 2 threads.

Prints and writes (benchmarks/results.csv, or --out) per run: particles, steps, wall time,
particle-steps per second (fluid particles x steps / wall time), nanoseconds per
particle-neighbour interaction (time in the right-hand side / (evaluations x listed pairs)), and
peak memory per particle. Each run takes 200 fixed steps of dt = 0.2 h / c0.

usage: run_benchmarks.py [--sphfsi build/sphfsi] [--out FILE] [--quick]
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
C0 = (2e6 / 1000.0) ** 0.5
STEPS = 200

# (label, dim, dx, extra settings); column a = 0.1 m, height 0.2 m.
SIZES = [
    ("2d-10k", 2, 0.1 / 71, []),
    ("2d-40k", 2, 0.1 / 141, []),
    ("2d-160k", 2, 0.1 / 283, []),
    ("3d-30k", 3, 0.004, ["tank_width=0.1", "tank_length=0.3"]),
]


def run_one(sphfsi, label, dim, dx, extra, threads, workdir):
    dt = 0.2 * 1.3 * dx / C0
    out = os.path.join(workdir, f"{label}-{threads}")
    sets = [f"dim={dim}", f"dx={dx}", f"dt={dt}", f"t_end={STEPS * dt}", f"frame_interval={STEPS * dt}",
            f"probe_interval={STEPS * dt}", *extra]
    args = [sphfsi, "run", "dam-break", "--out", out, "--overwrite", "--no-plot", "--quiet", "--threads", str(threads)]
    for s in sets:
        args += ["--set", s]
    proc = subprocess.Popen(args)
    _, status, usage = os.wait4(proc.pid, 0)
    if status != 0:
        sys.exit(f"benchmark {label} failed (status {status})")
    with open(os.path.join(out, "run.json")) as f:
        r = json.load(f)
    st = r["integrator"]["statistics"]
    pairs = r["neighbor_list"]["pairs"]
    return {
        "case": label, "threads": threads, "fluid_particles": r["particles"]["moving"],
        "all_particles": r["particles"]["total"], "steps": r["steps"], "wall_s": round(r["wall_time_s"], 3),
        "particle_steps_per_s": round(r["particle_steps_per_second"]),
        "ns_per_interaction": round(1e9 * st["rhs_seconds"] / (st["rhs_evaluations"] * pairs), 3),
        "peak_memory_bytes_per_particle": round(usage.ru_maxrss * 1024 / r["particles"]["total"]),
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sphfsi", default=os.path.join(ROOT, "build", "sphfsi"))
    ap.add_argument("--out", default=os.path.join(ROOT, "benchmarks", "results.csv"))
    ap.add_argument("--quick", action="store_true", help="only the 10k case")
    a = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory(prefix="sphfsi-bench-") as tmp:
        for label, dim, dx, extra in SIZES[:1] if a.quick else SIZES:
            for threads in (1, 2):
                row = run_one(a.sphfsi, label, dim, dx, extra, threads, tmp)
                rows.append(row)
                print(", ".join(f"{k}={v}" for k, v in row.items()), flush=True)
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    for label in {r["case"] for r in rows}:
        one = [r for r in rows if r["case"] == label and r["threads"] == 1]
        two = [r for r in rows if r["case"] == label and r["threads"] == 2]
        if one and two:
            print(f"{label}: speed-up on 2 threads {one[0]['wall_s'] / two[0]['wall_s']:.2f}")


if __name__ == "__main__":
    main()
