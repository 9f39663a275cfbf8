#!/usr/bin/env python3
# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""What calling ikopt from Python costs, on the Panda (embedded default model).

1. Per call: ChainIK.solve (the `ikopt bench` problem, 5 ms cap) timed in Python around the call,
   against the C++ solve's own time (SolveResult.time_s, measured inside Solver::Solve) and
   against `ikopt bench --solvers default` on the same targets (its mean / median us).
2. Throughput: ChainIK.solve_many with 1 and 2 threads (C++ SolveBatch without the GIL), timed in
   Python and on the C++ side (ChainBatchResult.wall_time_s: SolveBatch plus the per-answer FK
   check), against a Python loop of ChainIK.solve.

The targets are the harness's own (ikopt_py_bench_reference prints them exactly) when the build
tree has it, else FK of seeded random configurations. Prints a table and writes JSON.

    PYTHONPATH=build/release/python /usr/bin/python3 python/bench/overhead.py \
        [--trials 2000] [--repeats 3] [--seed 0] [--json overhead.json]
"""
import argparse
import json
import pathlib
import platform
import statistics
import subprocess
import tempfile
import time

import numpy as np

import ikopt

PACKAGE_DIR = pathlib.Path(ikopt.__file__).resolve().parent
INFO = PACKAGE_DIR.parent / "ikopt_build_info.json"
BUILD = json.loads(INFO.read_text()) if INFO.exists() else {}


def bench_targets(trials, seed):
    exe = BUILD.get("bench_reference", "")
    if not exe or not pathlib.Path(exe).exists():
        return None
    out = subprocess.run([exe, "-", "panda_link0", "panda_link8", str(trials), str(seed), "0"],
                         check=True, capture_output=True, text=True).stdout.splitlines()
    Ts = [[float.fromhex(x) for x in out[k].split()[1:]] for k in range(1, len(out), 3)]
    return np.array(Ts).reshape(-1, 4, 4)


def cli_bench(trials, seed):
    exe = BUILD.get("cli", "")
    if not exe or not pathlib.Path(exe).exists():
        return None
    with tempfile.TemporaryDirectory() as d:
        path = pathlib.Path(d) / "bench.json"
        subprocess.run([exe, "bench", "--solvers", "default", "--trials", str(trials), "--seed",
                        str(seed), "--json", str(path), "--quiet"], check=True,
                       capture_output=True)
        row = [r for r in json.loads(path.read_text())["results"] if r["default"]][0]
    return {"mean_us": row["mean_us"], "median_us": row["median_us"], "solve_rate": row["solve_rate"]}


def per_call(ik, Ts, seed):
    wall, inner, ok = [], [], 0
    for i, T in enumerate(Ts):
        t0 = time.perf_counter()
        r = ik.solve(T, random_seed=seed + i)
        t1 = time.perf_counter()
        wall.append((t1 - t0) * 1e6)
        inner.append(r.time_s * 1e6)
        ok += r.position_error < 1e-5 and r.rotation_error < 1e-5
    over = [w - c for w, c in zip(wall, inner)]
    return {
        "python_mean_us": statistics.fmean(wall), "python_median_us": statistics.median(wall),
        "cpp_mean_us": statistics.fmean(inner), "cpp_median_us": statistics.median(inner),
        "overhead_mean_us": statistics.fmean(over), "overhead_median_us": statistics.median(over),
        "solve_rate": ok / len(Ts),
    }


def throughput(ik, Ts, threads, repeats):
    best_py, best_cpp = float("inf"), float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        b = ik.solve_many(Ts, threads=threads)
        best_py = min(best_py, time.perf_counter() - t0)
        best_cpp = min(best_cpp, b.wall_time_s)
    return {"threads": threads, "python_s": best_py, "cpp_s": best_cpp,
            "python_solves_per_s": len(Ts) / best_py, "cpp_solves_per_s": len(Ts) / best_cpp,
            "converged": float(np.mean(b.converged))}


def loop_throughput(ik, Ts, repeats):
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        for T in Ts:
            ik.solve(T)
        best = min(best, time.perf_counter() - t0)
    return {"threads": "loop", "python_s": best, "python_solves_per_s": len(Ts) / best}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--trials", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", default="", help="write the numbers as JSON")
    a = ap.parse_args()

    sk = ikopt.Skeleton.default()
    ik = ikopt.ChainIK(sk, "panda_link0", "panda_link8", random_seed=a.seed)
    Ts = bench_targets(a.trials, a.seed)
    source = "ikopt bench's targets"
    if Ts is None:
        rng = np.random.default_rng(a.seed)
        Ts = np.stack([ik.fk(rng.uniform(ik.lower, ik.upper)) for _ in range(a.trials)])
        source = "FK of seeded random configurations"
    ik.solve_many(Ts[:100])  # warm-up

    call = per_call(ik, Ts, a.seed)
    cli = cli_bench(a.trials, a.seed)
    rows = [loop_throughput(ik, Ts, a.repeats)] + [throughput(ik, Ts, t, a.repeats) for t in (1, 2)]

    print(f"Panda panda_link0 -> panda_link8, {a.trials} targets ({source}), 5 ms cap, "
          f"{platform.python_implementation()} {platform.python_version()}")
    print("\nper call (us)                          mean    median")
    print(f"  ChainIK.solve, timed in Python    {call['python_mean_us']:8.1f}  {call['python_median_us']:8.1f}")
    print(f"  C++ solve (SolveResult.time_s)    {call['cpp_mean_us']:8.1f}  {call['cpp_median_us']:8.1f}")
    print(f"  overhead (difference per call)    {call['overhead_mean_us']:8.1f}  {call['overhead_median_us']:8.1f}")
    if cli:
        print(f"  ikopt bench (C++ harness)         {cli['mean_us']:8.1f}  {cli['median_us']:8.1f}")
    print(f"  solve rate {100 * call['solve_rate']:.2f} %")
    print("\nthroughput (solves/s)      Python-timed   C++-timed")
    for r in rows:
        cpp = f"{r['cpp_solves_per_s']:11.0f}" if "cpp_solves_per_s" in r else "          -"
        name = "loop of solve()" if r["threads"] == "loop" else f"solve_many, {r['threads']} thr"
        print(f"  {name:22s}  {r['python_solves_per_s']:12.0f}  {cpp}")
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps(
            {"model": "panda (embedded)", "trials": a.trials, "targets": source,
             "per_call": call, "ikopt_bench": cli, "throughput": rows}, indent=2) + "\n")
        print(f"\nwrote {a.json}")


if __name__ == "__main__":
    main()
