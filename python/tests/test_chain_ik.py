# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""ChainIK: bit-identical to `ikopt bench`'s default solver, batch = serial, bad input."""
import subprocess

import numpy as np
import pytest

import ikopt
from conftest import CHAINS, build_tool, model_path


def bench_reference(model, base, tip, trials, seed, max_restarts, floating=False):
    """Targets X_BT, answers and errors of the C++ harness (RunBench), exactly."""
    exe = build_tool("bench_reference")
    args = [exe, model or "-", base, tip, str(trials), str(seed), str(max_restarts)]
    if floating:
        args.append("floating")
    out = subprocess.run(args, check=True, capture_output=True, text=True, timeout=120).stdout
    lines = out.splitlines()
    joints = lines[0].split()[1:]
    Ts, qs, errs = [], [], []
    for k in range(1, len(lines), 3):
        Ts.append([float.fromhex(x) for x in lines[k].split()[1:]])
        qs.append([float.fromhex(x) for x in lines[k + 1].split()[1:]])
        e = lines[k + 2].split()[1:]
        errs.append((float.fromhex(e[0]), float.fromhex(e[1]), e[2] == "1"))
    return joints, np.array(Ts).reshape(-1, 4, 4), np.array(qs), errs


@pytest.mark.parametrize("chain", ["default", "panda", "ur5e", "iiwa14", "atlas_arm"])
def test_solve_many_is_bit_identical_to_the_bench_harness(chain):
    if chain == "default":
        model, base, tip, floating = None, "panda_link0", "panda_link8", False
        sk = ikopt.Skeleton.default()
    else:
        rel, base, tip, floating = CHAINS[chain]
        model = model_path(rel)
        sk = ikopt.Skeleton.from_urdf(model, floating_base=floating)
    seed, restarts, trials = 7, 3, 40
    joints, Ts, q_ref, errs = bench_reference(model, base, tip, trials, seed, restarts, floating)
    ik = ikopt.ChainIK(sk, base, tip, max_restarts=restarts, random_seed=seed)
    assert ik.joint_names == joints
    batch = ik.solve_many(Ts, threads=2)
    assert batch.q.shape == q_ref.shape
    assert np.array_equal(batch.q, q_ref), "answers differ from ikopt bench's"
    assert np.array_equal(batch.position_error, [e[0] for e in errs])
    assert np.array_equal(batch.rotation_error, [e[1] for e in errs])
    success = (batch.position_error < 1e-5) & (batch.rotation_error < 1e-5)
    assert list(success) == [e[2] for e in errs]
    # One by one, trial t with restart seed seed + t, as the harness does.
    for t in (0, 1, trials - 1):
        r = ik.solve(Ts[t], random_seed=seed + t)
        assert np.array_equal(r.q, q_ref[t])


def test_from_path_equals_from_skeleton():
    path = model_path(CHAINS["ur5e"][0])
    a = ikopt.ChainIK(path, "base_link", "tool0", max_restarts=2)
    b = ikopt.ChainIK(ikopt.Skeleton.from_urdf(path), "base_link", "tool0", max_restarts=2)
    T = a.fk(0.3 * a.lower + 0.7 * a.upper)
    assert np.array_equal(a.solve(T).q, b.solve(T).q)


def targets(ik, rng, n):
    return np.stack([ik.fk(rng.uniform(ik.lower, ik.upper)) for _ in range(n)])


def test_solution_reaches_the_target(panda, rng):
    ik = ikopt.ChainIK(panda, "panda_link0", "panda_link8", max_restarts=20)
    for T in targets(ik, rng, 10):
        r = ik.solve(T)
        assert r.converged, r.message
        assert r.status == "converged"
        X = ik.fk(r.q)
        assert np.linalg.norm(X[:3, 3] - T[:3, 3]) < 1e-5
        assert r.position_error < 1e-5 and r.rotation_error < 1e-5
        assert np.all(r.q >= ik.lower) and np.all(r.q <= ik.upper)
        assert r.iterations > 0 and r.time_s > 0
        assert r.q_full.shape == (panda.num_dofs,)


def test_unreachable_target_is_reported_not_raised(panda):
    ik = ikopt.ChainIK(panda, "panda_link0", "panda_link8", max_restarts=2)
    T = np.eye(4)
    T[:3, 3] = [5.0, 0.0, 0.0]
    r = ik.solve(T)
    assert not r.converged
    assert r.status != "converged"
    assert r.position_error > 1.0


@pytest.mark.parametrize("threads", [1, 2, 3])
def test_batch_equals_one_by_one_for_any_thread_count(panda, rng, threads):
    ik = ikopt.ChainIK(panda, "panda_link0", "panda_link8", max_restarts=5, random_seed=11)
    Ts = targets(ik, rng, 12)
    Ts[3, :3, 3] += [2.0, 0, 0]  # one unreachable: restarts are used, seeds matter
    batch = ik.solve_many(Ts, threads=threads)
    for i, T in enumerate(Ts):
        r = ik.solve(T, random_seed=11 + i)
        assert np.array_equal(batch.q[i], r.q)
        assert batch.converged[i] == r.converged
        assert batch.status[i] == r.status
        assert batch.position_error[i] == r.position_error
        assert batch.iterations[i] == r.iterations
    assert len(batch) == 12 and batch.converged.dtype == bool
    assert not batch.converged[3]


def test_one_chain_ik_shared_by_python_threads(panda, rng):
    # solve() releases the GIL and takes a solver workspace from the ChainIK's pool: threads
    # calling it at once get the answers of serial calls.
    import concurrent.futures
    ik = ikopt.ChainIK(panda, "panda_link0", "panda_link8", max_restarts=5)
    Ts = targets(ik, rng, 24)
    Ts[5, :3, 3] += [2.0, 0, 0]  # unreachable: uses every restart
    serial = [ik.solve(T, random_seed=i).q for i, T in enumerate(Ts)]
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        for _ in range(3):
            futures = [pool.submit(ik.solve, T, None, i) for i, T in enumerate(Ts)]
            for i, f in enumerate(futures):
                assert np.array_equal(f.result().q, serial[i]), i


def test_solve_is_deterministic(panda, rng):
    ik = ikopt.ChainIK(panda, "panda_link0", "panda_link8", max_restarts=5)
    Ts = targets(ik, rng, 5)
    a = ik.solve_many(Ts, threads=2)
    b = ik.solve_many(Ts, threads=1)
    assert np.array_equal(a.q, b.q)
    assert ik.solve(Ts[0]).q.tobytes() == ik.solve(Ts[0]).q.tobytes()


def test_seeds(panda, rng):
    ik = ikopt.ChainIK(panda, "panda_link0", "panda_link8", max_restarts=5)
    Ts = targets(ik, rng, 4)
    # The mid-limit seed is the default.
    assert np.array_equal(ik.solve_many(Ts).q, ik.solve_many(Ts, seeds=ik.mid_seed).q)
    # A seed at the answer returns it at once.
    q0 = rng.uniform(ik.lower, ik.upper)
    r = ik.solve(ik.fk(q0), seed=q0)
    assert r.iterations <= 1 and np.allclose(r.q, q0, atol=1e-9)
    per_row = np.stack([rng.uniform(ik.lower, ik.upper) for _ in Ts])
    b = ik.solve_many(Ts, seeds=per_row)
    for i in range(len(Ts)):
        assert np.array_equal(b.q[i], ik.solve(Ts[i], seed=per_row[i], random_seed=i).q)


def test_time_capped_mode_solves(panda, rng):
    ik = ikopt.ChainIK(panda, "panda_link0", "panda_link8")  # the bench's 5 ms cap
    b = ik.solve_many(targets(ik, rng, 8), threads=2)
    assert b.converged.all()


def test_properties(panda):
    ik = ikopt.ChainIK(panda, "panda_link0", "panda_link8")
    assert ik.num_joints == 7 and len(ik.joint_names) == 7
    assert ik.dof_indices == list(range(7))
    assert np.array_equal(ik.mid_seed, 0.5 * (ik.lower + ik.upper))
    assert ik.base_pose.shape == (4, 4)
    assert ik.skeleton.num_dofs == panda.num_dofs
    assert "tracikpy" in ikopt.ChainIK.__doc__


# ---- bad input: a Python exception with a clear message, never a crash ----------------------

@pytest.fixture
def ik(panda):
    return ikopt.ChainIK(panda, "panda_link0", "panda_link8", max_restarts=1)


def test_unknown_frame(panda):
    with pytest.raises(ValueError, match="tip: unknown frame 'no_such_link'"):
        ikopt.ChainIK(panda, "panda_link0", "no_such_link")
    with pytest.raises(ValueError, match="base: unknown frame"):
        ikopt.ChainIK(panda, "nope", "panda_link8")


def test_base_not_an_ancestor(panda):
    with pytest.raises(ValueError, match="base/tip"):
        ikopt.ChainIK(panda, "panda_link8", "panda_link0")


def test_missing_urdf():
    with pytest.raises(ValueError, match="cannot open"):
        ikopt.ChainIK("/nonexistent/robot.urdf", "a", "b")


def test_bad_options(panda):
    with pytest.raises(ValueError, match="eps: must be > 0"):
        ikopt.ChainIK(panda, "panda_link0", "panda_link8", eps=0.0)
    with pytest.raises(ValueError, match="solver: unknown solver 'nope'"):
        ikopt.ChainIK(panda, "panda_link0", "panda_link8", solver="nope")
    with pytest.raises(ValueError, match="max_restarts"):
        ikopt.ChainIK(panda, "panda_link0", "panda_link8", max_restarts=-2)


def test_wrong_pose_shape(ik):
    with pytest.raises(ValueError, match=r"T: expected shape \(4, 4\), got \(3, 4\)"):
        ik.solve(np.eye(4)[:3])


def test_nan_pose(ik):
    T = np.eye(4)
    T[0, 3] = np.nan
    with pytest.raises(ValueError, match="T: not finite"):
        ik.solve(T)


def test_not_a_rigid_pose(ik):
    with pytest.raises(ValueError, match="T"):
        ik.solve(2.0 * np.eye(4))
    T = np.eye(4)
    T[3, 0] = 1.0
    with pytest.raises(ValueError, match=r"last row"):
        ik.solve(T)


def test_wrong_dtype(ik):
    with pytest.raises(ValueError, match="T: expected real numbers, got an array of dtype complex128"):
        ik.solve(np.eye(4, dtype=complex))
    with pytest.raises(ValueError, match="T: expected real numbers"):
        ik.solve(np.array([["a"] * 4] * 4))
    with pytest.raises(ValueError, match="T: expected an array of numbers, got None"):
        ik.solve(None)


def test_integer_pose_is_accepted(ik):
    assert ik.solve(np.eye(4, dtype=int)).q.shape == (7,)


def test_wrong_seed_shape(ik):
    with pytest.raises(ValueError, match=r"seed: expected shape \(7,\), got \(3,\)"):
        ik.solve(np.eye(4), seed=np.zeros(3))


def test_batch_bad_input(ik):
    with pytest.raises(ValueError, match=r"Ts: expected shape \(N, 4, 4\), got \(4, 4\)"):
        ik.solve_many(np.eye(4))
    Ts = np.stack([np.eye(4)] * 3)
    Ts[2, 1, 1] = np.inf
    with pytest.raises(ValueError, match=r"Ts\[2\]: not finite"):
        ik.solve_many(Ts)
    with pytest.raises(ValueError, match=r"seeds: expected shape \(3, 7\), got \(2, 7\)"):
        ik.solve_many(np.stack([np.eye(4)] * 3), seeds=np.zeros((2, 7)))


def test_tracikpy_style_conveniences(panda, rng):
    ik = ikopt.ChainIK(panda, "panda_link0", "panda_link8", max_restarts=10)
    T = ik.fk(rng.uniform(ik.lower, ik.upper))
    q = ik.ik(T)
    assert q is not None and np.allclose(ik.fk(q), T, atol=1e-5)
    far = np.eye(4)
    far[0, 3] = 3.0
    assert ik.ik(far) is None
    lo, hi = ik.joint_limits
    assert np.array_equal(lo, ik.lower) and np.array_equal(hi, ik.upper)
    assert ik.number_of_joints == 7
