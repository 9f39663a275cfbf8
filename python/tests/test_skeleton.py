# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""ikopt.Skeleton: loading, names, limits, forward kinematics, Jacobians, bad input."""
import numpy as np
import pytest

import ikopt
from conftest import CHAINS, SOURCE_DIR, model_path, random_q


def test_default_model(panda):
    assert panda.name == "panda"
    assert panda.num_dofs == 8
    assert panda.dof_names[:7] == [f"panda_joint{i}" for i in range(1, 8)]
    assert panda.lower.shape == (8,) and panda.upper.shape == (8,)
    assert np.all(panda.lower < panda.upper)
    assert "panda_link8" in panda.frame_names and "panda_link0" in panda.frame_names
    assert "panda_joint1" in panda.joint_names
    assert panda.leaf_frames
    assert panda.dof_is_translation[-1] and not panda.dof_is_translation[0]
    assert panda.dof_index("panda_joint4") == 3
    assert panda.dofs_between("panda_link0", "panda_link8") == list(range(7))
    assert np.array_equal(panda.mid_configuration(), 0.5 * (panda.lower + panda.upper))
    assert np.array_equal(panda.zero_configuration(), np.zeros(8))
    assert "8 DOF" in repr(panda)


def test_from_urdf_string_equals_default(panda, rng):
    text = (SOURCE_DIR / "data/default_model/panda.urdf").read_text()
    sk = ikopt.Skeleton.from_urdf_string(text)
    q = random_q(sk, rng)
    assert sk.dof_names == panda.dof_names
    assert np.array_equal(sk.frame_pose(q, "panda_link8"), panda.frame_pose(q, "panda_link8"))


def test_from_urdf_and_floating_base():
    path = model_path(CHAINS["ur5e"][0])
    sk = ikopt.Skeleton.from_urdf(path)
    assert sk.num_dofs == 6
    fb = ikopt.Skeleton.default(floating_base=True)
    assert fb.num_dofs == 8 + 6
    assert np.isinf(fb.lower[0])
    with pytest.raises(ValueError, match="floating base"):
        ikopt.Skeleton.from_urdf(path, floating_base=True)  # UR5e already has a 'world' link


def test_fk_matches_frame_pose(panda, rng):
    q = random_q(panda, rng)
    poses = panda.fk(q)
    assert set(poses) == set(panda.frame_names)
    for name in ("panda_link3", "panda_link8", "panda_hand"):
        assert np.array_equal(poses[name], panda.frame_pose(q, name))
    T = poses["panda_link8"]
    assert T.shape == (4, 4) and np.allclose(T[3], [0, 0, 0, 1])
    assert np.allclose(T[:3, :3].T @ T[:3, :3], np.eye(3))
    assert np.array_equal(poses[panda.frame_names[0]], np.eye(4))  # the root is the world


def test_frame_jacobian_matches_finite_differences(panda, rng):
    q = random_q(panda, rng)
    J = panda.frame_jacobian(q, "panda_link8")
    assert J.shape == (6, 8)
    h = 1e-6
    for j in range(8):
        dq = np.zeros(8)
        dq[j] = h
        Tp, Tm = panda.frame_pose(q + dq, "panda_link8"), panda.frame_pose(q - dq, "panda_link8")
        v = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        dR = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ panda.frame_pose(q, "panda_link8")[:3, :3].T
        w = np.array([dR[2, 1], dR[0, 2], dR[1, 0]])
        assert np.allclose(J[:3, j], v, atol=1e-6)
        assert np.allclose(J[3:, j], w, atol=1e-6)


def test_center_of_mass(rng):
    sk = ikopt.Skeleton.from_urdf(model_path(CHAINS["panda"][0]))
    assert sk.total_mass > 0
    q = random_q(sk, rng)
    c = sk.center_of_mass(q)
    assert c.shape == (3,) and np.all(np.isfinite(c))
    assert not np.array_equal(c, sk.center_of_mass(sk.mid_configuration()))


def test_missing_file():
    with pytest.raises(ValueError, match="nope.urdf: cannot open file"):
        ikopt.Skeleton.from_urdf("/nonexistent/nope.urdf")


def test_bad_urdf_text():
    with pytest.raises(ValueError, match="broken.urdf"):
        ikopt.Skeleton.from_urdf_string("<robot name='x'><link", "broken.urdf")


def test_unknown_frame(panda):
    with pytest.raises(ValueError, match="frame: unknown frame 'panda_hnd'"):
        panda.frame_pose(panda.mid_configuration(), "panda_hnd")


def test_unknown_dof(panda):
    with pytest.raises(ValueError, match="unknown"):
        panda.dof_index("elbow")


def test_q_wrong_shape(panda):
    with pytest.raises(ValueError, match=r"q: expected shape \(8,\), got \(7,\)"):
        panda.fk(np.zeros(7))
    with pytest.raises(ValueError, match=r"q: expected shape \(8,\), got \(2, 4\)"):
        panda.frame_pose(np.zeros((2, 4)), "panda_link8")


def test_q_nan(panda):
    q = panda.mid_configuration()
    q[2] = np.nan
    with pytest.raises(ValueError, match="q: not finite"):
        panda.frame_pose(q, "panda_link8")


def test_q_wrong_dtype(panda):
    with pytest.raises(ValueError, match="q: expected real numbers, got an array of dtype bool"):
        panda.fk(np.zeros(8, dtype=bool))
    with pytest.raises(ValueError, match="q: expected real numbers, got an array of dtype object"):
        panda.fk({"a": 1})
    with pytest.raises(ValueError, match="q: expected an array of numbers, got None"):
        panda.fk(None)


def test_q_lists_and_ints_are_accepted(panda):
    assert np.array_equal(panda.frame_pose([0] * 8, "panda_link8"),
                          panda.frame_pose(np.zeros(8), "panda_link8"))


def test_docstrings_are_visible():
    assert "URDF" in ikopt.Skeleton.from_urdf.__doc__
    assert "world frame" in ikopt.Skeleton.frame_pose.__doc__
    assert "Zhao" in ikopt.__doc__


def test_paths_may_be_pathlike(tmp_path):
    import pathlib
    path = pathlib.Path(model_path(CHAINS["ur5e"][0]))
    assert ikopt.Skeleton.from_urdf(path).num_dofs == 6
    assert ikopt.ChainIK(path, "base_link", "tool0").num_joints == 6
    with pytest.raises(ValueError, match="path: expected a path"):
        ikopt.Skeleton.from_urdf(42)
