# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""The solve calls release the GIL: with a switch interval of 100 s the interpreter never takes
the GIL from a running thread by itself, so the main thread can observe a worker thread still
inside a call only if that call released the GIL."""
import sys
import threading

import numpy as np
import pytest

import ikopt


def runs_without_the_gil(call):
    started, done = threading.Event(), threading.Event()

    def worker():
        started.set()
        call()
        done.set()

    old = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    try:
        t = threading.Thread(target=worker)
        t.start()
        started.wait()
        # The worker holds the GIL until it blocks or a call releases it.
        observed_inside = not done.is_set()
        t.join()
    finally:
        sys.setswitchinterval(old)
    return observed_inside


@pytest.fixture(scope="module")
def unreachable_poses():
    Ts = np.tile(np.eye(4), (400, 1, 1))
    Ts[:, 0, 3] = np.linspace(2.0, 3.0, 400)  # beyond the Panda's reach: every solve restarts
    return Ts


def test_solve_many_releases_the_gil(panda, unreachable_poses):
    ik = ikopt.ChainIK(panda, "panda_link0", "panda_link8", max_restarts=20)
    assert runs_without_the_gil(lambda: ik.solve_many(unreachable_poses, threads=1))


def test_chain_solve_releases_the_gil(panda, unreachable_poses):
    ik = ikopt.ChainIK(panda, "panda_link0", "panda_link8", max_restarts=5000)  # some 0.1 s
    assert runs_without_the_gil(lambda: ik.solve(unreachable_poses[0]))


def test_solve_and_solve_batch_release_the_gil(panda, unreachable_poses):
    problems = []
    for T in unreachable_poses[:50]:
        p = ikopt.Problem(panda)
        p.add(ikopt.PoseGoal(panda, "panda_link8", T))
        problems.append(p)
    o = ikopt.SolverOptions(max_restarts=200)  # each solve some ms, the batch 0.1 s
    assert runs_without_the_gil(lambda: ikopt.solve_batch(problems, options=o, threads=1))
    long = ikopt.SolverOptions(max_restarts=5000)  # some 0.1 s
    assert runs_without_the_gil(lambda: ikopt.solve(problems[0], options=long))


def test_the_probe_detects_a_call_that_holds_the_gil(panda):
    # A pure-Python busy loop of ~0.2 s never gives the GIL away: the probe must say so.
    def busy():
        x = 0
        for i in range(3_000_000):
            x += i
    assert not runs_without_the_gil(busy)
