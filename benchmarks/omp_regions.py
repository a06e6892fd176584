#!/usr/bin/env python3
"""Time each OpenMP parallel region of one sphfsi run: wall time against the work its threads did.

    benchmarks/omp_regions.py [--build DIR] -- run CASE --set ... --threads 2 [...]

runs `DIR/sphfsi ARGS` (DIR defaults to build/) with the omp_regions module preloaded
(benchmarks/omp_regions.cpp), then prints one row per region, largest wall time first:
calls, wall [s], the busiest thread's time [s], all threads' time [s], the imbalance
(busiest / mean thread time - 1), the mean start lag per call [us] and the function the region
belongs to (by addr2line). Wall time above the busiest thread's is the region's start and join;
busiest above the mean is load imbalance. --quiet, --no-plot and --overwrite are the caller's to
give. docs/performance.md, "Running the benchmarks".
"""
import argparse
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def function_names(binary, offsets):
    """addr2line's demangled function name for each offset, shortened for a table."""
    out = subprocess.run(["addr2line", "-f", "-C", "-e", binary, *offsets], capture_output=True, text=True,
                         check=True).stdout.splitlines()
    names = out[0::2]
    return [n.replace("sphfsi::", "").split("(")[0][:90] for n in names]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="build folder with sphfsi and the module")
    ap.add_argument("args", nargs=argparse.REMAINDER, help="-- then sphfsi's arguments")
    a = ap.parse_args()
    args = a.args[1:] if a.args[:1] == ["--"] else a.args
    binary = os.path.join(a.build, "sphfsi")
    module = os.path.join(a.build, "libomp_regions.so")
    for path in (binary, module):
        if not os.path.exists(path):
            sys.exit(f"omp_regions.py: {path} not found (build the targets sphfsi and omp_regions)")
    with tempfile.NamedTemporaryFile("r", suffix=".txt") as report:
        env = dict(os.environ, LD_PRELOAD=module, SPHFSI_OMP_REGIONS=report.name)
        run = subprocess.run([binary, *args], env=env)
        if run.returncode != 0:
            sys.exit(f"omp_regions.py: sphfsi exited with {run.returncode}")
        rows = [line.split() for line in report.read().splitlines() if line.strip()]
    if not rows:
        sys.exit("omp_regions.py: no parallel region was recorded")
    names = function_names(binary, [r[0] for r in rows])
    threads = int(args[args.index("--threads") + 1]) if "--threads" in args else os.cpu_count()
    table = []
    for r, name in zip(rows, names):
        calls, wall, busiest, work, lag = int(r[1]), *map(float, r[2:])
        imbalance = busiest / (work / threads) - 1.0 if work > 0 else 0.0
        table.append((wall, calls, busiest, work, imbalance, 1e6 * lag / calls, name))
    table.sort(reverse=True)
    print(f"{'calls':>8} {'wall':>8} {'busiest':>8} {'work':>8} {'imbal.':>7} {'lag/us':>7}  region")
    for wall, calls, busiest, work, imbalance, lag, name in table:
        print(f"{calls:8d} {wall:8.3f} {busiest:8.3f} {work:8.3f} {imbalance:7.1%} {lag:7.2f}  {name}")
    print(f"{'':8} {sum(t[0] for t in table):8.3f} {sum(t[2] for t in table):8.3f} {sum(t[3] for t in table):8.3f}"
          f"  all regions ({threads} threads)")


if __name__ == "__main__":
    main()
