# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""ikopt.Problem, SolverOptions, solve, solve_batch: results, constraints, determinism, errors."""
import numpy as np
import pytest

import ikopt
from conftest import random_q


def reach_problem(sk, q_target, frame="panda_link8", posture_weight=1e-7):
    p = ikopt.Problem(sk)
    p.add(ikopt.PoseGoal(sk, frame, sk.frame_pose(q_target, frame)), weight=1.0, name="reach")
    p.add(ikopt.PostureGoal(sk, rest=sk.mid_configuration()), weight=posture_weight, name="rest")
    return p


def test_solve_reaches_a_pose(panda, rng):
    q_t = random_q(panda, rng)
    p = reach_problem(panda, q_t)
    res = ikopt.solve(p, solver="default", options=ikopt.SolverOptions(max_restarts=50, seed=1))
    assert res.converged and res.status == "converged", res.message
    T = panda.frame_pose(res.q, "panda_link8")
    assert np.allclose(T, panda.frame_pose(q_t, "panda_link8"), atol=1e-5)
    assert res.position_error < 1e-5 and res.rotation_error < 1e-5
    assert [t.name for t in res.terms] == ["reach", "rest"]
    assert res.terms[0].satisfied and res.terms[1].preference
    assert res.terms[0].residual.shape == (6,)
    assert res.iterations > 0 and res.evaluations > 0 and res.time_s > 0
    assert res.cost >= 0 and res.max_constraint_violation <= 1e-9
    assert np.all(res.q >= panda.lower) and np.all(res.q <= panda.upper)
    assert p.terms[0] == ("reach", "pose", 1.0, False)


@pytest.mark.parametrize("solver", ["lm", "ceres", "nlopt", "dls"])
def test_solvers_by_name(panda, rng, solver):
    p = reach_problem(panda, random_q(panda, rng), posture_weight=1e-9)
    res = ikopt.solve(p, solver=solver, options=ikopt.SolverOptions(max_restarts=20))
    assert res.status in {"converged", "best-effort", "iteration-limit"}
    assert res.q.shape == (panda.num_dofs,)
    assert solver in ikopt.solver_names()


def test_solve_is_deterministic(panda, rng):
    p = reach_problem(panda, random_q(panda, rng))
    o = ikopt.SolverOptions(max_restarts=10, seed=3)
    a, b = ikopt.solve(p, options=o), ikopt.solve(p, options=o)
    assert a.q.tobytes() == b.q.tobytes() and a.iterations == b.iterations


def test_lock_holds(panda, rng):
    p = reach_problem(panda, random_q(panda, rng))
    p.bounds.lock("panda_finger_joint1", 0.02)
    p.bounds.lock("panda_joint1", 0.3)
    assert p.bounds.is_locked("panda_joint1")
    res = ikopt.solve(p)
    assert res.q[0] == 0.3 and res.q[7] == 0.02
    assert p.bounds.lower[0] == p.bounds.upper[0] == 0.3


def test_bounds_set_holds(panda, rng):
    p = reach_problem(panda, random_q(panda, rng))
    p.bounds.set("panda_joint2", -0.1, 0.1)
    res = ikopt.solve(p)
    assert -0.1 <= res.q[1] <= 0.1


def test_linear_constraint_holds(panda):
    q_t = panda.mid_configuration()
    q_t[:7] = [0.2, 0.1, -0.1, -1.8, 0.1, 1.9, 0.5]
    p = reach_problem(panda, q_t)
    p.linear.add({"panda_joint1": 1.0, "panda_joint3": 1.0}, "<=", 0.1, name="j1+j3")
    p.linear.add({"panda_joint5": 1.0}, ">=", 0.05)
    assert len(p.linear) == 2
    res = ikopt.solve(p, options=ikopt.SolverOptions(max_restarts=10))
    assert res.q[0] + res.q[2] <= 0.1 + 1e-9
    assert res.q[4] >= 0.05 - 1e-9
    assert res.max_constraint_violation <= 1e-9


def test_hard_goal(panda):
    q_t = panda.mid_configuration()
    q_t[:7] = [0.2, 0.1, -0.1, -1.8, 0.1, 1.9, 0.5]
    p = ikopt.Problem(panda)
    p.add_hard(ikopt.PositionGoal(panda, "panda_link8", panda.frame_pose(q_t, "panda_link8")[:3, 3]),
               tolerance=1e-6)
    p.add(ikopt.PostureGoal(panda), weight=1.0)
    res = ikopt.solve(p, solver="nlopt-slsqp")
    assert res.converged, res.message
    assert res.terms[0].hard


def test_seed(panda, rng):
    q_t = random_q(panda, rng)
    p = reach_problem(panda, q_t)
    p.seed = q_t
    assert np.array_equal(p.seed, q_t)
    # One weighted sum: a seed that meets the goal is the answer.
    res = ikopt.solve(p, options=ikopt.SolverOptions(priorities="weighted"))
    assert res.converged and np.allclose(res.q, q_t, atol=1e-4)
    # Lexicographic: the pose stays met, the posture then moves the arm along its self-motion.
    res = ikopt.solve(p)
    assert res.converged and res.restarts == 0 and res.levels[1].iterations > 0
    assert np.allclose(panda.frame_pose(res.q, "panda_link8"), panda.frame_pose(q_t, "panda_link8"),
                       atol=1e-5)


def test_solve_batch_equals_serial_for_any_thread_count(panda, rng):
    problems = [reach_problem(panda, random_q(panda, rng)) for _ in range(8)]
    unreachable = np.eye(4)
    unreachable[:3, 3] = [3.0, 0.0, 0.0]
    problems[2].add(ikopt.PoseGoal(panda, "panda_link7", unreachable))  # uses restarts
    o = ikopt.SolverOptions(max_restarts=4, seed=5)
    serial = []
    for i, p in enumerate(problems):
        oi = ikopt.SolverOptions(max_restarts=4, seed=5 + i)
        serial.append(ikopt.solve(p, options=oi))
    for threads in (1, 2, 4):
        batch = ikopt.solve_batch(problems, options=o, threads=threads)
        assert len(batch) == len(problems)
        for b, s in zip(batch, serial):
            assert b.q.tobytes() == s.q.tobytes()
            assert b.status == s.status and b.iterations == s.iterations
    assert not serial[2].converged


def test_solve_batch_empty_and_none():
    assert ikopt.solve_batch([]) == []
    with pytest.raises(ValueError, match=r"problems\[0\]: None"):
        ikopt.solve_batch([None])


def test_solver_options():
    o = ikopt.SolverOptions(max_restarts=50, seed=1, mode="best", position_tolerance=1e-4)
    assert o.max_restarts == 50 and o.seed == 1 and o.mode == "best"
    assert o.position_tolerance == 1e-4 and o.max_iterations == 100
    o.time_limit_s = 0.5
    assert o.time_limit_s == 0.5
    with pytest.raises(ValueError, match="SolverOptions: unknown option 'max_restart'"):
        ikopt.SolverOptions(max_restart=5)
    with pytest.raises(ValueError, match="mode: expected"):
        o.mode = "fast"


def test_unknown_solver(panda):
    p = ikopt.Problem(panda)
    with pytest.raises(ValueError, match="solver: unknown solver 'fastest'"):
        ikopt.solve(p, solver="fastest")
    with pytest.raises(ValueError, match="solver: unknown solver"):
        p.solver = "fastest"


def test_invalid_problem_is_a_status_not_an_exception(panda):
    p = ikopt.Problem(panda)
    p.add(ikopt.PositionGoal(panda, "panda_link8", [0.4, 0, 0.4]))
    p.linear.add({"panda_joint1": 1.0}, "<=", 0.1)
    res = ikopt.solve(p, solver="lm")  # lm cannot hold inequalities
    assert res.status == "invalid-input" and res.message


def test_problem_errors(panda):
    p = ikopt.Problem(panda)
    g = ikopt.PositionGoal(panda, "panda_link8", [0.4, 0, 0.4])
    with pytest.raises(ValueError, match="weight"):
        p.add(g, weight=-1.0)
    with pytest.raises(ValueError, match="unknown"):
        p.bounds.lock("no_joint", 0.0)
    with pytest.raises(ValueError):
        p.bounds.set("panda_joint1", 1.0, -1.0)
    with pytest.raises(ValueError, match="sense"):
        p.linear.add({"panda_joint1": 1.0}, "<", 0.0)
    with pytest.raises(ValueError, match="unknown"):
        p.linear.add({"nope": 1.0}, "=", 0.0)
    with pytest.raises(ValueError, match=r"seed: expected shape \(8,\)"):
        p.seed = np.zeros(3)
    with pytest.raises(TypeError):
        p.add("not a goal")


def test_per_goal_tolerances_and_term_report(panda, rng):
    q_t = random_q(panda, rng)
    T = panda.frame_pose(q_t, "panda_link8")
    p = ikopt.Problem(panda)
    p.add(ikopt.PoseGoal(panda, "panda_link8", T), name="loose", position_tolerance=0.05,
          rotation_tolerance=0.5)
    o = ikopt.SolverOptions(max_iterations=1, max_restarts=0)  # one step: far from exact
    res = ikopt.solve(p, options=o)
    t = res.terms[0]
    assert t.name == "loose" and t.type == "pose" and not t.hard and not t.preference
    assert t.cost == pytest.approx(float(t.residual @ t.residual))
    assert t.satisfied == (t.position_error <= 0.05 and t.rotation_error <= 0.5)
    strict = ikopt.Problem(panda)
    strict.add(ikopt.PoseGoal(panda, "panda_link8", T))
    assert not ikopt.solve(strict, options=o).converged


def test_several_solutions(panda):
    p = ikopt.Problem(panda)
    p.add(ikopt.PositionGoal(panda, "panda_link8", [0.4, 0.1, 0.5]))
    res = ikopt.solve(p, options=ikopt.SolverOptions(num_solutions=3, max_restarts=30, seed=2))
    assert res.converged
    assert 1 <= len(res.solutions) <= 3
    assert np.array_equal(res.solutions[0], res.q)
    for s in res.solutions:
        assert np.allclose(panda.frame_pose(s, "panda_link8")[:3, 3], [0.4, 0.1, 0.5], atol=1e-5)


def test_priorities_levels_and_weights(panda, rng):
    """Lexicographic priorities (the default): a posture preference at level 1 never moves the
    pose, whatever its weight; the answer is the same for every weight; 'weighted' is the old
    single sum, where a heavy posture pulls the pose off."""
    q_t = random_q(panda, rng)
    answers = []
    for w in (1e-6, 1.0, 1e3):
        p = reach_problem(panda, q_t, posture_weight=w)
        res = ikopt.solve(p, options=ikopt.SolverOptions(max_restarts=50, seed=1))
        assert res.converged, res.message
        assert res.position_error < 1e-5 and res.rotation_error < 1e-5
        assert [t.level for t in res.terms] == [0, 1]
        assert [lv.level for lv in res.levels] == [0, 1]
        assert res.levels[0].has_goals and not res.levels[1].has_goals
        assert res.levels[1].converged
        answers.append(res.q)
    assert np.max(np.abs(answers[0] - answers[2])) < 1e-6
    p = reach_problem(panda, q_t, posture_weight=1.0)
    o = ikopt.SolverOptions(max_restarts=2, seed=1, priorities="weighted")
    assert o.priorities == "weighted"
    res = ikopt.solve(p, options=o)
    assert not res.converged and len(res.levels) == 1
    # An explicit level: the posture above the pose turns the pose into a mere preference's
    # follower (it is minimised only among the rest poses: the rest pose itself).
    p = ikopt.Problem(panda)
    p.add(ikopt.PoseGoal(panda, "panda_link8", panda.frame_pose(q_t, "panda_link8")), priority=1)
    p.add(ikopt.PostureGoal(panda, rest=panda.mid_configuration()), priority=0)
    res = ikopt.solve(p, options=ikopt.SolverOptions(max_restarts=0))
    assert [t.level for t in res.terms] == [1, 0]
    assert np.allclose(res.q, panda.mid_configuration(), atol=1e-9)
    with pytest.raises(ValueError, match="priority"):
        p.add(ikopt.PostureGoal(panda, rest=panda.mid_configuration()), priority=-1)
    with pytest.raises(ValueError, match="priorities"):
        ikopt.SolverOptions(priorities="strict")
