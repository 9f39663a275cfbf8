# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""BVH clips: load_bvh and Skeleton.from_bvh."""
import numpy as np
import pytest

import ikopt
from conftest import model_path


def test_load_cmu_clip():
    path = model_path("bvh_cmu/131_01.bvh")
    clip = ikopt.load_bvh(path, length_scale=ikopt.CMU_LENGTH_SCALE)
    sk = clip.skeleton
    assert clip.num_frames == clip.frames.shape[0] > 100
    assert clip.frames.shape[1] == sk.num_dofs
    assert 0 < clip.frame_time < 1
    assert "world" in sk.frame_names and len(clip.joint_names) > 10
    assert np.all(np.isfinite(clip.frames))
    # A figure of a metre or two: the CMU scale turns file units into metres.
    first = sk.fk(clip.frames[0])
    points = np.array([X[:3, 3] for X in first.values()])
    assert 0.5 < np.ptp(points, axis=0).max() < 3.0
    same = ikopt.Skeleton.from_bvh(path, ikopt.CMU_LENGTH_SCALE)
    assert same.dof_names == sk.dof_names


def test_bad_bvh(tmp_path):
    bad = tmp_path / "bad.bvh"
    bad.write_text("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n")
    with pytest.raises(ValueError, match="bad.bvh:"):
        ikopt.load_bvh(str(bad))
    with pytest.raises(ValueError, match="bad.bvh:"):
        ikopt.Skeleton.from_bvh(bad)
