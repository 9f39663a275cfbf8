#!/usr/bin/env python3
# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""Reachability map of a chain with ikopt and Dask.

For N workspace positions drawn uniformly in a box around the chain's reach and K random
orientations at each, ChainIK solves "tip at this pose" (pose in the base frame); the map holds,
per voxel, the fraction of the sampled poses in it that were reached. The samples are made in
fixed chunks (--chunk positions each) by a numpy Generator seeded with (seed, chunk index), and
problem j of the whole run has restart seed seed + j, so the map is bit-identical for any number
of workers (ChainIK with a restart budget, --max-restarts, never a clock).

    reachability.py --model FILE --base LINK --tip LINK --samples N [--orientations K]
                    [--workers W | --scheduler ADDRESS] --out map.npz

--workers 0 (the default) runs the chunks one after the other in this process (Dask's
synchronous scheduler), --workers W starts a distributed.LocalCluster of W worker processes with
one thread each, --scheduler ADDRESS uses a running cluster (its workers need the ikopt package
importable and the model file at the same path). Each task solves its chunk with
ChainIK.solve_many, i.e. in C++ without the GIL.

Writes map.npz (reachability (X, Y, Z) with NaN where no sample fell, attempts and reached
counts, the grid's origin and voxel size in the base frame, metres, and the run's parameters) and
map.png: the horizontal slice with the most samples (matplotlib, Agg backend).

Needs: the ikopt Python package (PYTHONPATH=build/release/python), numpy, dask, distributed,
matplotlib (Debian: python3-numpy python3-dask python3-distributed python3-matplotlib).
"""
import argparse
import json
import pathlib
import sys
import time

import numpy as np


def chain_ik(model, base, tip, floating_base, max_restarts):
    import ikopt  # imported here: this runs in the workers
    sk = ikopt.Skeleton.default() if model == "default" else ikopt.Skeleton.from_urdf(
        model, floating_base=floating_base)
    return ikopt.ChainIK(sk, base, tip, max_restarts=max_restarts)


def random_rotations(rng, k):
    """k rotation matrices, uniform on SO(3) (normalised Gaussian quaternions)."""
    quat = rng.standard_normal((k, 4))
    quat /= np.linalg.norm(quat, axis=1, keepdims=True)
    x, y, z, w = quat.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
    ], 1)


def workspace_box(ik, seed, n=2000):
    """Bounding box (base frame, m) of the tip over n random configurations within the limits."""
    rng = np.random.default_rng([seed, 2**32 - 1])
    lo = np.where(np.isfinite(ik.lower), ik.lower, -np.pi)
    hi = np.where(np.isfinite(ik.upper), ik.upper, np.pi)
    pts = np.array([ik.fk(rng.uniform(lo, hi))[:3, 3] for _ in range(n)])
    return pts.min(axis=0), pts.max(axis=0)


def solve_chunk(params, chunk):
    """One task: the samples of chunk `chunk` and whether each was reached.

    Returns (positions (M, 3), reached (M,) bool); M = positions in the chunk x orientations.
    """
    p = params
    ik = chain_ik(p["model"], p["base"], p["tip"], p["floating_base"], p["max_restarts"])
    first = chunk * p["chunk"]
    m = min(p["chunk"], p["samples"] - first)
    k = p["orientations"]
    rng = np.random.default_rng([p["seed"], chunk])
    lo, hi = np.array(p["box_lo"]), np.array(p["box_hi"])
    positions = rng.uniform(lo, hi, size=(m, 3))
    rotations = random_rotations(rng, m * k)
    Ts = np.tile(np.eye(4), (m * k, 1, 1))
    Ts[:, :3, :3] = rotations
    Ts[:, :3, 3] = np.repeat(positions, k, axis=0)
    batch = ik.solve_many(Ts, threads=p["threads"], random_seed=p["seed"] + first * k)
    return Ts[:, :3, 3], batch.converged.copy()


def build_map(params, results):
    """Accumulates the chunks in chunk order into per-voxel attempts and successes."""
    lo = np.array(params["box_lo"])
    v = params["voxel"]
    shape = tuple(int(s) for s in params["grid"])
    attempts = np.zeros(shape, dtype=np.int64)
    reached = np.zeros(shape, dtype=np.int64)
    for positions, ok in results:
        idx = np.clip(np.floor((positions - lo) / v).astype(np.int64), 0, np.array(shape) - 1)
        np.add.at(attempts, tuple(idx.T), 1)
        np.add.at(reached, tuple(idx.T), ok.astype(np.int64))
    with np.errstate(invalid="ignore", divide="ignore"):
        fraction = np.where(attempts > 0, reached / np.maximum(attempts, 1), np.nan)
    return fraction, attempts, reached


def run_chunks(params, num_chunks, workers, scheduler):
    import dask
    tasks = [dask.delayed(solve_chunk, pure=False)(params, c) for c in range(num_chunks)]
    if scheduler:
        from distributed import Client
        with Client(scheduler) as client:
            return list(client.compute(tasks, sync=True))
    if workers <= 0:
        return list(dask.compute(*tasks, scheduler="synchronous"))
    from distributed import Client, LocalCluster
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        return list(client.compute(tasks, sync=True))


def write_png(path, fraction, attempts, params):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    k = int(np.argmax(attempts.sum(axis=(0, 1))))
    lo, v = np.array(params["box_lo"]), params["voxel"]
    z = lo[2] + (k + 0.5) * v
    fig, ax = plt.subplots(figsize=(6, 5))
    extent = [lo[0], lo[0] + fraction.shape[0] * v, lo[1], lo[1] + fraction.shape[1] * v]
    im = ax.imshow(fraction[:, :, k].T, origin="lower", extent=extent, vmin=0, vmax=1,
                   cmap="viridis", interpolation="nearest")
    fig.colorbar(im, ax=ax, label="fraction of sampled orientations reached")
    ax.set_xlabel("x (m, base frame)")
    ax.set_ylabel("y (m, base frame)")
    ax.set_title(f"{params['base']} -> {params['tip']}: slice z = {z:.3f} m")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--model", required=True, help="URDF file, or 'default' (embedded Panda)")
    ap.add_argument("--base", required=True)
    ap.add_argument("--tip", required=True)
    ap.add_argument("--floating-base", action="store_true")
    ap.add_argument("--samples", type=int, required=True, help="workspace positions N")
    ap.add_argument("--orientations", type=int, default=8, help="orientations K per position")
    group = ap.add_mutually_exclusive_group()
    group.add_argument("--workers", type=int, default=0,
                       help="0: serial in-process; W: a LocalCluster of W processes")
    group.add_argument("--scheduler", help="address of a running Dask scheduler")
    ap.add_argument("--out", required=True, help="output .npz (a .png is written beside it)")
    ap.add_argument("--voxel", type=float, default=0.0,
                    help="voxel edge (m); 0: the box's largest side / 16")
    ap.add_argument("--chunk", type=int, default=64, help="positions per task")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--max-restarts", type=int, default=5,
                    help="ChainIK restart budget per pose (deterministic)")
    ap.add_argument("--threads", type=int, default=1, help="C++ threads per task")
    a = ap.parse_args(argv)
    if a.samples <= 0 or a.orientations <= 0 or a.chunk <= 0:
        ap.error("--samples, --orientations and --chunk must be > 0")
    if a.workers < 0:
        ap.error("--workers must be >= 0")

    t0 = time.perf_counter()
    try:
        ik = chain_ik(a.model, a.base, a.tip, a.floating_base, a.max_restarts)
    except ValueError as e:
        print(f"reachability.py: {e}", file=sys.stderr)
        return 1
    lo, hi = workspace_box(ik, a.seed)
    voxel = a.voxel if a.voxel > 0 else float((hi - lo).max()) / 16
    grid = np.maximum(np.ceil((hi - lo) / voxel).astype(int), 1)
    params = {
        "model": a.model, "base": a.base, "tip": a.tip, "floating_base": a.floating_base,
        "samples": a.samples, "orientations": a.orientations, "chunk": a.chunk, "seed": a.seed,
        "max_restarts": a.max_restarts, "threads": a.threads, "box_lo": lo.tolist(),
        "box_hi": (lo + grid * voxel).tolist(), "voxel": voxel, "grid": grid.tolist(),
    }
    num_chunks = -(-a.samples // a.chunk)
    results = run_chunks(params, num_chunks, a.workers, a.scheduler)
    fraction, attempts, reached = build_map(params, results)
    elapsed = time.perf_counter() - t0

    out = pathlib.Path(a.out)
    np.savez(out, reachability=fraction, attempts=attempts, reached=reached,
             origin=np.array(params["box_lo"]), voxel=np.float64(voxel),
             params=json.dumps(params))
    png = out.with_suffix(".png")
    write_png(png, fraction, attempts, params)
    solves = int(attempts.sum())
    print(f"{solves} poses in {num_chunks} chunks, {int(reached.sum())} reached "
          f"({100.0 * reached.sum() / solves:.1f} %), grid {tuple(grid)} of {voxel:.3f} m, "
          f"{elapsed:.1f} s; wrote {out} and {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
