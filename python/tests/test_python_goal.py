# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""PythonGoal: a custom goal from numpy callables, checked by the gradient checker, solved,
and its failures raised as Python exceptions."""
import numpy as np
import pytest

import ikopt
from conftest import random_q

TIP = "panda_link8"


def height_goal(sk, z, wrong_jacobian=False):
    """The tip at height z (m): r = [p_z(q) - z], J = row z of the frame Jacobian."""
    def residual(q):
        return np.array([sk.frame_pose(q, TIP)[2, 3] - z])

    def jacobian(q):
        J = sk.frame_jacobian(q, TIP)[2:3, :]
        return 2.0 * J if wrong_jacobian else J
    return ikopt.PythonGoal(sk, 1, residual, jacobian, name="height")


def test_gradient_checker_accepts_a_right_jacobian(panda, rng):
    g = height_goal(panda, 0.3)
    for _ in range(3):
        c = ikopt.check_jacobian(g, panda, random_q(panda, rng))
        assert c.ok(1e-6), c


def test_gradient_checker_rejects_a_wrong_jacobian(panda, rng):
    c = ikopt.check_jacobian(height_goal(panda, 0.3, wrong_jacobian=True), panda,
                             random_q(panda, rng))
    assert not c.ok(1e-6)
    assert c.max_relative_error > 1e-3 and c.worst_row == 0


def test_solve_with_a_python_goal(panda):
    p = ikopt.Problem(panda)
    p.add(height_goal(panda, 0.25))
    p.add(ikopt.PostureGoal(panda), weight=1e-6)
    res = ikopt.solve(p)
    assert res.converged, res.message
    assert abs(panda.frame_pose(res.q, TIP)[2, 3] - 0.25) < 1e-6
    assert res.terms[0].type == "python"


def test_python_goal_in_a_batch_equals_serial(panda):
    problems = []
    for z in (0.2, 0.3, 0.4, 0.5):
        p = ikopt.Problem(panda)
        p.add(height_goal(panda, z))
        problems.append(p)
    o = ikopt.SolverOptions(max_restarts=3)
    batch = ikopt.solve_batch(problems, options=o, threads=2)
    for i, (p, b) in enumerate(zip(problems, batch)):
        s = ikopt.solve(p, options=ikopt.SolverOptions(max_restarts=3, seed=i))
        assert b.q.tobytes() == s.q.tobytes()
        assert b.converged


def test_raising_callable_is_a_runtime_error(panda):
    def boom(q):
        raise KeyError("no such thing")
    p = ikopt.Problem(panda)
    p.add(ikopt.PythonGoal(panda, 1, boom, boom, name="boom"))
    with pytest.raises(RuntimeError, match="boom: .*no such thing"):
        ikopt.solve(p)
    with pytest.raises(RuntimeError, match="no such thing"):
        ikopt.solve_batch([p, p], threads=2)
    # The error is not sticky: a later good solve works.
    p2 = ikopt.Problem(panda)
    p2.add(height_goal(panda, 0.3))
    assert ikopt.solve(p2).converged


def test_wrong_residual_shape_is_a_runtime_error(panda):
    g = ikopt.PythonGoal(panda, 2, lambda q: np.zeros(3), lambda q: np.zeros((2, 8)), name="bad")
    p = ikopt.Problem(panda)
    p.add(g)
    with pytest.raises(RuntimeError, match=r"bad: residual\(q\): expected shape \(2,\), got \(3,\)"):
        ikopt.solve(p)


def test_nan_jacobian_is_a_runtime_error(panda):
    g = ikopt.PythonGoal(panda, 1, lambda q: np.ones(1), lambda q: np.full((1, 8), np.nan),
                         name="nanjac")
    p = ikopt.Problem(panda)
    p.add(g)
    with pytest.raises(RuntimeError, match=r"nanjac: jacobian\(q\): not finite"):
        ikopt.solve(p)


def test_bad_construction(panda):
    with pytest.raises(ValueError, match="num_residuals"):
        ikopt.PythonGoal(panda, 0, lambda q: q, lambda q: q)
    with pytest.raises(ValueError, match="residual: not callable"):
        ikopt.PythonGoal(panda, 1, 3.0, lambda q: q)
