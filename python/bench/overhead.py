#!/usr/bin/env python3
# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""What calling ikopt from Python costs, on the Panda (embedded default model).

1. Per call: ChainIK.solve (the `ikopt bench` problem, 5 ms cap) timed in Python around the call,
   against (a) the C++ solve's own time (SolveResult.time_s, measured inside Solver::Solve) of
   the same call, and (b) the C++ call behind it, ChainIk::Solve, timed in a C++ loop over the
   same targets and restart seeds (ikopt_py_batch_reference), and against `ikopt bench`.
   Each number is the median over the targets; the script makes --repeats passes, the C++
   loop's between the Python ones, and reports the lowest median (the pass least disturbed by
   other processes) and every pass.
2. Throughput on --batch-trials targets: ChainIK.solve_many with 1 and 2 threads timed in
   Python (argument conversion and result arrays included) against the C++ SolveBatch over
   problems built beforehand (solver/batch.h) and ChainIk::SolveMany, both timed in C++ in the
   same run, best of --repeats each.

The targets are the harness's own (ikopt_py_bench_reference prints them exactly) when the build
tree has it, else FK of seeded random configurations. Prints a table and writes JSON. The load
average is printed before and after: the scaling numbers mean something only on an idle machine.

    PYTHONPATH=build/release/python /usr/bin/python3 python/bench/overhead.py \
        [--trials 5000] [--batch-trials 100000] [--repeats 7] [--seed 0] [--json overhead.json]
"""
import argparse
import json
import os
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


def tool(key):
    exe = BUILD.get(key, "")
    return exe if exe and pathlib.Path(exe).exists() else None


def bench_targets(trials, seed):
    exe = tool("bench_reference")
    if not exe:
        return None
    out = subprocess.run([exe, "-", "panda_link0", "panda_link8", str(trials), str(seed), "0"],
                         check=True, capture_output=True, text=True).stdout.splitlines()
    Ts = [[float.fromhex(x) for x in out[k].split()[1:]] for k in range(1, len(out), 3)]
    return np.array(Ts).reshape(-1, 4, 4)


def cli_bench(trials, seed):
    exe = tool("cli")
    if not exe:
        return None
    with tempfile.TemporaryDirectory() as d:
        path = pathlib.Path(d) / "bench.json"
        subprocess.run([exe, "bench", "--solvers", "default", "--trials", str(trials), "--seed",
                        str(seed), "--json", str(path), "--quiet"], check=True,
                       capture_output=True)
        row = [r for r in json.loads(path.read_text())["results"] if r["default"]][0]
    return {"mean_us": row["mean_us"], "median_us": row["median_us"], "solve_rate": row["solve_rate"]}


def cpp_reference(Ts, seed, repeats, threads, per_call):
    """ikopt_py_batch_reference on the targets Ts: per-call times (per_call) and batch times
    (best of repeats for each thread count), C++ only."""
    exe = tool("batch_reference")
    if not exe:
        return None
    with tempfile.TemporaryDirectory() as d:
        path = pathlib.Path(d) / "targets.f64"
        np.ascontiguousarray(Ts, dtype=np.float64).tofile(path)
        out = subprocess.run([exe, str(path), str(seed), "-1", str(repeats),
                              "1" if per_call else "0", *[str(t) for t in threads]],
                             check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def per_call_pass(ik, Ts, seed):
    wall, inner, ok = [], [], 0
    solve = ik.solve
    clock = time.perf_counter
    for i, T in enumerate(Ts):
        t0 = clock()
        r = solve(T, random_seed=seed + i)
        t1 = clock()
        wall.append((t1 - t0) * 1e6)
        inner.append(r.time_s * 1e6)
        ok += r.position_error < 1e-5 and r.rotation_error < 1e-5
    return wall, inner, ok / len(Ts)


def per_call(ik, Ts, seed, repeats):
    passes = []
    for _ in range(repeats):
        wall, inner, rate = per_call_pass(ik, Ts, seed)
        row = {"python_median_us": statistics.median(wall),
               "python_mean_us": statistics.fmean(wall),
               "solve_median_us": statistics.median(inner),
               "overhead_vs_solve_median_us": statistics.median(
                   [w - c for w, c in zip(wall, inner)]),
               "solve_rate": rate}
        cpp = cpp_reference(Ts, seed, 1, [], True)
        if cpp:
            row["cpp_call_median_us"] = statistics.median(cpp["per_call_us"])
            row["cpp_call_solve_median_us"] = statistics.median(cpp["per_call_solve_us"])
            row["overhead_vs_cpp_call_us"] = row["python_median_us"] - row["cpp_call_median_us"]
        passes.append(row)
    best = min(passes, key=lambda r: r["python_median_us"])
    return {"best": best, "passes": passes}


def throughput(ik, Ts, repeats):
    """Best of `repeats` rounds; each round times solve_many on 1 and 2 threads, then the C++
    SolveBatch and SolveMany on 1 and 2 threads, so that both sides see the same machine."""
    best = {1: float("inf"), 2: float("inf")}
    best_inner = dict(best)
    cpp_best = {t: {"solve_batch_s": float("inf"), "solve_many_s": float("inf")} for t in (1, 2)}
    have_cpp = False
    for _ in range(repeats):
        for threads in (1, 2):
            t0 = time.perf_counter()
            b = ik.solve_many(Ts, threads=threads)
            best[threads] = min(best[threads], time.perf_counter() - t0)
            best_inner[threads] = min(best_inner[threads], b.wall_time_s)
            del b
        cpp = cpp_reference(Ts, 0, 1, [1, 2], False)
        if cpp:
            have_cpp = True
            for x in cpp["batch"]:
                for key in ("solve_batch_s", "solve_many_s"):
                    cpp_best[x["threads"]][key] = min(cpp_best[x["threads"]][key], x[key])
    rows = []
    for threads in (1, 2):
        row = {"threads": threads, "solve_many_python_s": best[threads],
               "solve_many_inner_s": best_inner[threads],
               "solve_many_solves_per_s": len(Ts) / best[threads]}
        if have_cpp:
            c = cpp_best[threads]
            row["cpp_solve_batch_s"] = c["solve_batch_s"]
            row["cpp_solve_many_s"] = c["solve_many_s"]
            row["cpp_solve_batch_solves_per_s"] = len(Ts) / c["solve_batch_s"]
            row["fraction_of_solve_batch"] = c["solve_batch_s"] / best[threads]
        rows.append(row)
    return rows


def loop_throughput(ik, Ts, repeats):
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        for T in Ts:
            ik.solve(T)
        best = min(best, time.perf_counter() - t0)
    return {"python_s": best, "python_solves_per_s": len(Ts) / best}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--trials", type=int, default=5000, help="targets of the per-call part")
    ap.add_argument("--batch-trials", type=int, default=100000, help="targets of the batches")
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", default="", help="write the numbers as JSON")
    a = ap.parse_args()

    load_before = os.getloadavg()
    sk = ikopt.Skeleton.default()
    ik = ikopt.ChainIK(sk, "panda_link0", "panda_link8", random_seed=a.seed)
    Ts_all = bench_targets(max(a.trials, a.batch_trials), a.seed)
    source = "ikopt bench's targets"
    if Ts_all is None:
        rng = np.random.default_rng(a.seed)
        Ts_all = np.stack([ik.fk(rng.uniform(ik.lower, ik.upper))
                           for _ in range(max(a.trials, a.batch_trials))])
        source = "FK of seeded random configurations"
    Ts, Tb = Ts_all[:a.trials], Ts_all[:a.batch_trials]
    ik.solve_many(Ts[:100])  # warm-up

    call = per_call(ik, Ts, a.seed, a.repeats)
    cli = cli_bench(a.trials, a.seed)
    loop = loop_throughput(ik, Ts, a.repeats)
    rows = throughput(ik, Tb, a.repeats)
    load_after = os.getloadavg()

    b = call["best"]
    print(f"Panda panda_link0 -> panda_link8, 5 ms cap, {source}, "
          f"{platform.python_implementation()} {platform.python_version()}, "
          f"load average {load_before[0]:.2f} before, {load_after[0]:.2f} after")
    print(f"\nper call, {a.trials} targets (us, median over targets; least disturbed of "
          f"{a.repeats} passes)")
    print(f"  ChainIK.solve, timed in Python        {b['python_median_us']:8.2f}")
    print(f"  its C++ solve (SolveResult.time_s)    {b['solve_median_us']:8.2f}")
    print(f"  overhead over time_s (per call)       {b['overhead_vs_solve_median_us']:8.2f}")
    if "cpp_call_median_us" in b:
        print(f"  C++ ChainIk::Solve, timed in C++      {b['cpp_call_median_us']:8.2f}")
        print(f"  overhead over the C++ call            {b['overhead_vs_cpp_call_us']:8.2f}")
    if cli:
        print(f"  ikopt bench (C++ harness) median      {cli['median_us']:8.2f}")
    print(f"  solve rate {100 * b['solve_rate']:.2f} %")
    for k, p in enumerate(call["passes"]):
        extra = (f", C++ call {p['cpp_call_median_us']:.2f}, over it "
                 f"{p['overhead_vs_cpp_call_us']:.2f}") if "cpp_call_median_us" in p else ""
        print(f"    pass {k}: Python {p['python_median_us']:.2f}, time_s {p['solve_median_us']:.2f}"
              f", over time_s {p['overhead_vs_solve_median_us']:.2f}{extra}")
    print(f"\nthroughput, solves/s (best of {a.repeats})")
    print(f"  a Python loop of solve(), {a.trials} targets     {loop['python_solves_per_s']:10.0f}")
    for r in rows:
        line = f"  solve_many, {r['threads']} thread(s), {len(Tb)} targets  " \
               f"{r['solve_many_solves_per_s']:10.0f}"
        if "cpp_solve_batch_s" in r:
            line += (f"   C++ SolveBatch {r['cpp_solve_batch_solves_per_s']:8.0f}"
                     f" ({100 * r['fraction_of_solve_batch']:.1f} %)"
                     f"   C++ SolveMany {len(Tb) / r['cpp_solve_many_s']:8.0f}"
                     f" ({100 * r['cpp_solve_many_s'] / r['solve_many_python_s']:.1f} %)")
        print(line)
    speedup = rows[0]["solve_many_python_s"] / rows[1]["solve_many_python_s"]
    print(f"  solve_many 2 threads / 1 thread: {speedup:.2f}x")
    if "cpp_solve_batch_s" in rows[0]:
        for key, name in (("cpp_solve_batch_s", "SolveBatch"), ("cpp_solve_many_s", "SolveMany")):
            print(f"  C++ {name} 2 threads / 1 thread: {rows[0][key] / rows[1][key]:.2f}x")
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps(
            {"model": "panda (embedded)", "trials": a.trials, "batch_trials": a.batch_trials,
             "targets": source, "load_average": [load_before, load_after], "per_call": call,
             "ikopt_bench": cli, "loop": loop, "throughput": rows,
             "speedup_2_threads": speedup}, indent=2) + "\n")
        print(f"\nwrote {a.json}")


if __name__ == "__main__":
    main()
