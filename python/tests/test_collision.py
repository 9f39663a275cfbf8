# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""Collision avoidance from Python: load_collision, CollisionObstacle, CollisionGoal and the goal
file's "collision" goal (data/goals/panda_table.json) on the shared Panda's collision meshes."""
import numpy as np
import pytest

import ikopt
from conftest import CHAINS, SOURCE_DIR, model_path

TABLE_FILE = SOURCE_DIR / "data" / "goals" / "panda_table.json"


@pytest.fixture(scope="module")
def panda_col():
    path = model_path(CHAINS["panda"][0])
    sk = ikopt.Skeleton.from_urdf(path)
    return sk, ikopt.load_collision(path, sk)


def table_goal(sk, col):
    """The "clear" goal of panda_table.json, written in Python."""
    table = ikopt.CollisionObstacle.box([0.6, 1.0, 0.2], position=[0.6, 0.0, 0.1], name="table")
    floor = ikopt.CollisionObstacle.half_space([0, 0, 1], -0.01, name="floor")
    return ikopt.CollisionGoal(sk, col, margin=0.01, self=True, obstacles=[table, floor],
                               ignore_pairs=[("panda_link0", "floor")])


def test_setup_lists_links_and_pairs(panda_col):
    sk, col = panda_col
    assert col.link_names[0] == "panda_link0" and "panda_hand" in col.link_names
    assert col.num_shapes >= len(col.link_names)
    reasons = {r for _, _, r in col.disabled_pairs}
    assert "adjacent" in reasons
    n = len(col.link_names)
    assert len(col.checked_pairs) + len(col.disabled_pairs) == n * (n - 1) // 2
    assert ("panda_link0", "panda_link1") not in col.checked_pairs  # adjacent
    assert col.warnings == []
    # The default-pose rule: the pairs it disables are checked with keep_default_pairs=True.
    default = [(a, b) for a, b, r in col.disabled_pairs if r == "default"]
    assert default
    kept = ikopt.load_collision(model_path(CHAINS["panda"][0]), sk, keep_default_pairs=True)
    assert "default" not in {r for _, _, r in kept.disabled_pairs}
    assert sorted(kept.checked_pairs) == sorted(col.checked_pairs + default)


def test_goal_pairs_residuals_and_distances(panda_col):
    sk, col = panda_col
    g = table_goal(sk, col)
    assert g.type == "collision"
    # Self pairs, then every link against each obstacle but the ignored one.
    n = len(col.link_names)
    assert g.num_residuals == len(col.checked_pairs) + 2 * n - 1
    assert g.pair_names[0] == "panda_link0 / panda_link2"
    assert "panda_hand / table" in g.pair_names and "panda_link0 / floor" not in g.pair_names
    q = sk.mid_configuration()
    r, J = g.evaluate(sk, q)
    d = g.distances(sk, q)
    assert r.shape == d.shape == (g.num_residuals,) and J.shape == (g.num_residuals, sk.num_dofs)
    # r = 0 exactly for pairs beyond margin + smoothing, > 0 for the closer ones.
    far = d >= 0.01 + 0.005
    assert np.all(r[far] == 0.0) and np.all(r[~far] > 0.0)
    a, b, dmin = g.closest(sk, q)
    assert dmin == pytest.approx(d.min(), abs=1e-12)
    assert f"{a} / {b}" in g.pair_names


def test_the_python_goal_is_the_goal_files_goal(panda_col):
    sk, col = panda_col
    from_file = ikopt.load_goal_file(TABLE_FILE, sk, collision=col)
    assert [t[1] for t in from_file.terms] == ["position", "collision"]
    p = ikopt.Problem(sk)
    p.add(ikopt.PositionGoal(sk, "panda_link8", [0.55, 0.0, 0.28]), name="reach")
    g = table_goal(sk, col)
    p.add(g, name="clear")
    a, b = ikopt.solve(from_file), ikopt.solve(p)
    assert a.converged and b.converged, (a.message, b.message)
    assert np.array_equal(a.q, b.q)
    # Everything at least margin - tolerance apart; without the goal the hand enters the table.
    assert g.distances(sk, b.q).min() >= 0.01 - 1e-6
    bare = ikopt.Problem(sk)
    bare.add(ikopt.PositionGoal(sk, "panda_link8", [0.55, 0.0, 0.28]))
    q_bare = ikopt.solve(bare).q
    table_pairs = [i for i, n in enumerate(g.pair_names) if n.endswith("/ table")]
    assert g.distances(sk, q_bare)[table_pairs].min() < 0.0


def test_gradient_near_contact(panda_col):
    sk, col = panda_col
    p = ikopt.load_goal_file(TABLE_FILE, sk, collision=col)
    q = ikopt.solve(p).q  # at the table: some pairs inside the smoothing band
    g = table_goal(sk, col)
    assert np.any(g.evaluate(sk, q)[0] > 0.0)
    assert ikopt.check_jacobian(g, sk, q).ok(1e-5)


def test_attached_obstacle_moves_with_its_link(panda_col):
    sk, col = panda_col
    tool = ikopt.CollisionObstacle.capsule(0.03, 0.2, position=[0, 0, 0.15], name="tool",
                                           link="panda_hand")
    assert tool.link == "panda_hand" and tool.pose[2, 3] == 0.15
    g = ikopt.CollisionGoal(sk, col, self=False, obstacles=[tool])
    assert "panda_hand / tool" not in g.pair_names and "panda_link0 / tool" in g.pair_names
    q1 = sk.mid_configuration()
    q2 = q1.copy()
    q2[0] += 0.5
    i = g.pair_names.index("panda_link0 / tool")
    # panda_link0 is round about z: turning joint 1 keeps its distance to the tool.
    assert g.distances(sk, q1)[i] == pytest.approx(g.distances(sk, q2)[i], abs=1e-3)
    j = g.pair_names.index("panda_link2 / tool")
    q3 = q1.copy()
    q3[3] -= 0.6
    assert g.distances(sk, q3)[j] != pytest.approx(g.distances(sk, q1)[j], abs=1e-3)


def test_bad_input(panda_col, panda):
    sk, col = panda_col
    with pytest.raises(ValueError, match="no collision geometry"):
        ikopt.load_goal_file(TABLE_FILE, sk)
    with pytest.raises(ValueError, match="collision: expected an ikopt.CollisionSetup"):
        ikopt.load_goal_file(TABLE_FILE, sk, collision="panda.urdf")
    with pytest.raises(ValueError, match="cannot open"):
        ikopt.load_collision("/nonexistent.urdf", sk)
    with pytest.raises(ValueError, match=r"obstacles\[0\].link"):
        ikopt.CollisionGoal(sk, col, obstacles=[
            ikopt.CollisionObstacle.sphere(0.1, link="no_such_link")])
    with pytest.raises(ValueError, match="margin"):
        ikopt.CollisionGoal(sk, col, margin=-0.1)
    with pytest.raises(ValueError, match="radius"):
        ikopt.CollisionObstacle.sphere(-1.0)
    with pytest.raises(ValueError, match=r"obstacle.size: expected shape \(3,\)"):
        ikopt.CollisionObstacle.box([1.0, 2.0])
    with pytest.raises(ValueError, match="position or pose"):
        ikopt.CollisionObstacle.sphere(0.1, position=[0, 0, 0], pose=np.eye(4))
    with pytest.raises(ValueError, match="obstacle.normal"):
        ikopt.CollisionObstacle.half_space([0, 0, 0])
    with pytest.raises(ValueError, match="obstacle.file"):
        ikopt.CollisionObstacle.mesh("/nonexistent.stl")
    with pytest.raises(ValueError, match="collision: None"):
        ikopt.CollisionGoal(sk, None)
