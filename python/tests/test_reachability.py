# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""examples/python/reachability.py: the same map serially, on 1- and 2-process LocalClusters and
on an existing cluster (--scheduler)."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import PACKAGE_DIR, SOURCE_DIR

SCRIPT = SOURCE_DIR / "examples" / "python" / "reachability.py"
ARGS = ["--model", "default", "--base", "panda_link0", "--tip", "panda_link8",
        "--samples", "120", "--orientations", "3", "--chunk", "25", "--seed", "4"]

pytest.importorskip("dask")
pytest.importorskip("distributed")
pytest.importorskip("matplotlib")


def run(out, *extra):
    env = dict(os.environ, PYTHONPATH=str(PACKAGE_DIR.parent))
    proc = subprocess.run([sys.executable, str(SCRIPT), *ARGS, "--out", str(out), *extra],
                          capture_output=True, text=True, timeout=120, env=env)
    assert proc.returncode == 0, proc.stderr
    assert out.with_suffix(".png").stat().st_size > 1000
    return np.load(out)


def test_map_is_identical_for_any_worker_count(tmp_path):
    serial = run(tmp_path / "w0.npz", "--workers", "0")
    for workers in ("1", "2"):
        local = run(tmp_path / f"w{workers}.npz", "--workers", workers)
        for key in ("reachability", "attempts", "reached", "origin", "voxel"):
            assert np.array_equal(serial[key], local[key], equal_nan=True), (workers, key)
    attempts, reached = serial["attempts"], serial["reached"]
    assert attempts.sum() == 120 * 3
    assert 0 < reached.sum() < attempts.sum()  # some poses reachable, some not
    frac = serial["reachability"]
    assert np.all(np.isnan(frac[attempts == 0]))
    assert np.all((frac[attempts > 0] >= 0) & (frac[attempts > 0] <= 1))
    assert json.loads(str(serial["params"]))["samples"] == 120


def test_map_on_an_existing_cluster(tmp_path):
    from distributed import LocalCluster
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        remote = run(tmp_path / "s.npz", "--scheduler", cluster.scheduler_address)
    serial = run(tmp_path / "w0.npz")
    assert np.array_equal(serial["reachability"], remote["reachability"], equal_nan=True)


def test_bad_model_is_one_line(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(PACKAGE_DIR.parent))
    proc = subprocess.run([sys.executable, str(SCRIPT), "--model", "/nonexistent.urdf", "--base",
                           "a", "--tip", "b", "--samples", "1", "--out", str(tmp_path / "x.npz")],
                          capture_output=True, text=True, timeout=60, env=env)
    assert proc.returncode == 1
    assert "cannot open" in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
