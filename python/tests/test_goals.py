# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""Every bound goal: construction, evaluate, the gradient checker, zero at an attained goal,
bad arguments."""
import numpy as np
import pytest

import ikopt
from conftest import CHAINS, model_path, random_q

TIP = "panda_link8"


def make_goals(sk, q):
    """One goal of every bound type, each attained (or inside its band) at q where it can be."""
    X = sk.frame_pose(q, TIP)
    p, R = X[:3, 3], X[:3, :3]
    p7 = sk.frame_pose(q, "panda_link5")[:3, 3]
    d = np.linalg.norm(p - p7)
    z = R[:, 2]
    return {
        "position": ikopt.PositionGoal(sk, TIP, p),
        "position_point": ikopt.PositionGoal(sk, TIP, X[:3, :3] @ [0, 0, 0.1] + p,
                                             point=[0, 0, 0.1]),
        "orientation": ikopt.OrientationGoal(sk, TIP, R),
        "orientation_4x4": ikopt.OrientationGoal(sk, TIP, X),
        "pose": ikopt.PoseGoal(sk, TIP, X),
        "pose_offset": ikopt.PoseGoal(sk, TIP, X @ np.diag([1.0, 1, 1, 1]), length_scale=1.0,
                                      offset=np.eye(4)),
        "vector_pair_orientation": ikopt.VectorPairOrientationGoal(sk, TIP, R),
        "aim": ikopt.AimGoal(sk, TIP, [0, 0, 1], p + 0.5 * z),
        "direction": ikopt.DirectionGoal(sk, TIP, [0, 0, 1], z),
        "line": ikopt.LineGoal(sk, TIP, p - 0.3 * z, z),
        "plane": ikopt.PlaneGoal(sk, TIP, [0, 0, 1], p[2]),
        "half_space": ikopt.HalfSpaceGoal(sk, TIP, [0, 0, 1], p[2] + 0.1),
        "distance": ikopt.DistanceGoal(sk, TIP, None, "panda_link5", None, d - 0.01, d + 0.01),
        "banded": ikopt.BandedGoal(ikopt.PositionGoal(sk, TIP, p + [0.01, 0, 0]), band=[0.02] * 3),
        "banded_lu": ikopt.BandedGoal(ikopt.PositionGoal(sk, TIP, p), lower=[-1e-3] * 3,
                                      upper=[1e-3] * 3),
        "posture": ikopt.PostureGoal(sk, rest=q),
        "posture_names": ikopt.PostureGoal(sk, rest={n: q[i] for i, n in enumerate(sk.dof_names)},
                                           stiffness={"panda_finger_joint1": 0.0}),
        "smoothness": ikopt.SmoothnessGoal(sk, q, stiffness=2.0),
        "joint_limit_avoidance": ikopt.JointLimitAvoidanceGoal(sk, margin=0.1),
    }


def test_every_goal_evaluates_and_is_zero_where_attained(panda, rng):
    q = random_q(panda, rng)
    q[:7] = 0.5 * (panda.lower[:7] + panda.upper[:7]) + 0.1  # away from the limits
    for name, g in make_goals(panda, q).items():
        r, J = g.evaluate(panda, q)
        assert r.shape == (g.num_residuals,), name
        assert J.shape == (g.num_residuals, panda.num_dofs), name
        assert np.linalg.norm(r) < 1e-9, (name, r)
        assert g.type in name or name.startswith(g.type), (name, g.type)


def test_every_goal_passes_the_gradient_checker(panda, rng):
    q0 = random_q(panda, rng)
    goals = make_goals(panda, q0)
    for _ in range(3):
        q = random_q(panda, rng)
        for name, g in goals.items():
            c = ikopt.check_jacobian(g, panda, q)
            assert c.ok(1e-6), (name, c.max_relative_error, c.problem)
            assert c.analytic.shape == c.numeric.shape == (g.num_residuals, panda.num_dofs)


def test_support_polygon_goal():
    sk = ikopt.Skeleton.from_urdf(model_path(CHAINS["panda"][0]))  # has masses
    square = [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]
    g = ikopt.SupportPolygonGoal(sk, square)
    r, _ = g.evaluate(sk, sk.mid_configuration())
    assert np.all(r == 0)  # the centre of mass is over the square
    far = ikopt.SupportPolygonGoal(sk, np.array(square) * 0.1 + [3, 0, 0], height=0.2)
    assert np.linalg.norm(far.evaluate(sk, sk.mid_configuration())[0]) > 1
    with pytest.raises(ValueError, match="support_polygon.polygon"):
        ikopt.SupportPolygonGoal(sk, square[:2])


def test_preferences(panda):
    assert ikopt.PostureGoal(panda).is_preference
    assert ikopt.SmoothnessGoal(panda, panda.mid_configuration()).is_preference
    assert not ikopt.PositionGoal(panda, TIP, [0.3, 0, 0.3]).is_preference


def test_goal_docstrings(panda):
    assert "world frame" in ikopt.PoseGoal.__doc__
    assert "m" in ikopt.PositionGoal.__doc__
    assert "GIL" in ikopt.PythonGoal.__doc__


def test_goal_bad_arguments(panda):
    with pytest.raises(ValueError, match="position.frame: unknown frame 'hand'"):
        ikopt.PositionGoal(panda, "hand", [0, 0, 0])
    with pytest.raises(ValueError, match="position.target: not finite"):
        ikopt.PositionGoal(panda, TIP, [np.nan, 0, 0])
    with pytest.raises(ValueError, match=r"position.target: expected shape \(3,\), got \(2,\)"):
        ikopt.PositionGoal(panda, TIP, [0, 0])
    with pytest.raises(ValueError, match="pose.target"):
        ikopt.PoseGoal(panda, TIP, np.diag([1.0, 2.0, 1.0, 1.0]))
    with pytest.raises(ValueError, match="pose.target: not finite"):
        ikopt.PoseGoal(panda, TIP, np.full((4, 4), np.nan))
    with pytest.raises(ValueError, match="length_scale|pose"):
        ikopt.PoseGoal(panda, TIP, np.eye(4), length_scale=0.0)
    with pytest.raises(ValueError, match="aim.axis"):
        ikopt.AimGoal(panda, TIP, [0, 0, 0], [1, 0, 0])
    with pytest.raises(ValueError, match="orientation.target"):
        ikopt.OrientationGoal(panda, TIP, np.ones((3, 3)))
    with pytest.raises(ValueError, match="posture.rest"):
        ikopt.PostureGoal(panda, rest={"nope": 1.0})
    with pytest.raises(ValueError, match=r"posture.rest: expected shape \(8,\)"):
        ikopt.PostureGoal(panda, rest=np.zeros(3))
    with pytest.raises(ValueError, match="distance"):
        ikopt.DistanceGoal(panda, TIP, None, "panda_link5", None, 0.5, 0.1)
    with pytest.raises(ValueError, match=r"banded.band: expected shape \(3,\)"):
        ikopt.BandedGoal(ikopt.PositionGoal(panda, TIP, [0, 0, 0]), band=[1.0])
    with pytest.raises(ValueError, match="joint_limit_avoidance.margin"):
        ikopt.JointLimitAvoidanceGoal(panda, margin=0.9)
    with pytest.raises(ValueError, match="q: not finite"):
        ikopt.PositionGoal(panda, TIP, [0, 0, 0]).evaluate(panda, np.full(8, np.nan))
