#!/usr/bin/env python3
"""Native vs Ceres back end of `rfidslam optimize`, end to end, in ONE run.

For every pose-graph file (default: every file under ../shared/datasets/posegraph that
`rfidslam optimize` reads), runs each configuration in turn, ROUNDS times, alternating
(native, Ceres default, Ceres tuned, native, ...), so that every configuration sees the same
machine load. Each process is timed by its CPU time (user + sys of the child, start-up, parsing and
writing included) and wall time; the JSON line of `rfidslam optimize` gives the final chi2,
iterations and the optimiser's own CPU time ("opt": graph::optimize alone, cpu_seconds). Prints one Markdown table: medians over the rounds and
the ratio Ceres / native of the median CPU times.

Configurations (docs/benchmarks.md, "graph"):
  native        `rfidslam optimize F` (dog-leg, block Cholesky, one thread)
  ceres-default `--backend ceres`: our Ceres back end as a user would run it: dog-leg, initial
                trust radius 1e4 (Ceres' default), SPARSE_NORMAL_CHOLESKY on SuiteSparse
                (CHOLMOD), one thread, the same function / parameter tolerances as native
  ceres-tuned   `--backend ceres --solver lm`: LM with initial trust radius 1e12 (our lambda0
                1e-12), otherwise the same; the best Ceres setting found on these files
  (add more with --config NAME='extra args')

Usage: bench/graph_vs_ceres.py --rfidslam build/graph/apps/rfidslam/rfidslam [--rounds 5]
       [--files a.g2o b.g2o] [--config NAME='args']
"""
import argparse
import json
import os
import pathlib
import resource
import statistics
import subprocess
import sys
import tempfile
import time

DEFAULT_CONFIGS = {
    "native": [],
    "ceres-default": ["--backend", "ceres"],
    "ceres-tuned": ["--backend", "ceres", "--solver", "lm"],
}
READABLE = (".g2o", ".graph", ".txt")


def default_files():
    root = pathlib.Path(__file__).resolve().parent.parent.parent / "shared/datasets/posegraph"
    files = sorted(p for p in root.rglob("*") if p.suffix in READABLE and p.is_file())
    return [str(p) for p in files]


def run_once(rfidslam, path, extra, out):
    """One process: (cpu seconds, wall seconds, json) or (None, None, error text)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run([rfidslam, "optimize", path, "--out", out] + extra,
                          capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    line = proc.stdout.strip().splitlines()[-1] if proc.stdout.strip() else ""
    try:
        return cpu, wall, json.loads(line)
    except json.JSONDecodeError:
        return None, None, (proc.stderr.strip() or line)[:200]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--rfidslam", required=True)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--files", nargs="*")
    ap.add_argument("--config", action="append", default=[], help="NAME='extra args'")
    args = ap.parse_args()
    configs = dict(DEFAULT_CONFIGS)
    for c in args.config:
        name, _, extra = c.partition("=")
        configs[name] = extra.split()
    files = args.files or default_files()
    out = os.path.join(tempfile.mkdtemp(prefix="graph_vs_ceres_"), "out.g2o")

    print(f"load before: {os.getloadavg()}", file=sys.stderr)
    rows = []
    for path in files:
        samples = {name: [] for name in configs}
        errors = {}
        for _ in range(args.rounds):
            for name, extra in configs.items():
                cpu, wall, j = run_once(args.rfidslam, path, extra, out)
                if cpu is None:
                    errors[name] = j
                else:
                    samples[name].append((cpu, wall, j))
        rows.append((path, samples, errors))
        print(f"done {path} (load {os.getloadavg()[0]:.1f})", file=sys.stderr)
    print(f"load after: {os.getloadavg()}", file=sys.stderr)

    names = list(configs)
    header = "| file | " + " | ".join(
        f"{n} CPU [s] (wall) opt-CPU chi2 (it)" for n in names) + " | " + " | ".join(
        f"{n} / native CPU (opt)" for n in names[1:]) + " |"
    print(header)
    print("|" + "---|" * (1 + 2 * len(names) - 1))
    for path, samples, errors in rows:
        cells, cpu_median, opt_median = [], {}, {}
        for n in names:
            s = samples[n]
            if not s:
                cells.append("error: " + errors.get(n, "?"))
                continue
            cpu_median[n] = statistics.median(x[0] for x in s)
            wall = statistics.median(x[1] for x in s)
            opt_median[n] = statistics.median(x[2]["cpu_seconds"] for x in s)
            j = s[-1][2]
            flag = "" if j.get("converged") else ", not conv."
            cells.append(f"{cpu_median[n]:.3f} ({wall:.2f}) opt {opt_median[n]:.3f} "
                         f"{j['final_chi2']:.6f} ({j['iterations']}{flag})")
        ratios = [f"{cpu_median[n] / cpu_median['native']:.2f}x "
                  f"(opt {opt_median[n] / opt_median['native']:.1f}x)"
                  if n in cpu_median and "native" in cpu_median else "-" for n in names[1:]]
        name = os.path.relpath(path, os.path.commonpath(files)) if len(files) > 1 else path
        print(f"| {name} | " + " | ".join(cells) + " | " + " | ".join(ratios) + " |")


if __name__ == "__main__":
    main()
