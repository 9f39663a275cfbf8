# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""ikopt.retarget: the engine of `ikopt retarget` from Python, the same bytes as the program."""
import subprocess

import numpy as np
import pytest

import ikopt
from conftest import SOURCE_DIR, build_tool, model_path


def test_retarget_h1_csv_equals_the_program_output(tmp_path):
    clip = model_path("bvh_cmu/131_01.bvh")
    h1 = model_path("unitree_h1/h1.urdf")
    cmu_map = str(SOURCE_DIR / "data" / "retarget" / "h1_cmu.json")
    r = ikopt.retarget(clip, h1, cmu_map, first_frame=100, last_frame=219)
    assert r.frames == list(range(100, 220))
    assert all(s in ("converged", "best-effort") for s in r.status)
    assert r.q.shape == (120, len(r.dof_names))
    assert r.worst_contact_slide < 1e-3 and r.worst_floor_penetration < 1e-3
    assert r.worst_speed_ratio <= 1.0 + 1e-9
    out = tmp_path / "h1.csv"
    subprocess.run([build_tool("cli"), "retarget", "--bvh", clip, "--model", h1, "--map",
                    cmu_map, "--out", str(out), "--frames", "100:219"],
                   check=True, capture_output=True)
    assert out.read_text() == r.csv
    # The CSV rows are the configurations: joint columns equal q's joint DOF bit for bit.
    rows = [line.split(",") for line in r.csv.splitlines()[1:]]
    header = r.csv.splitlines()[0].split(",")
    j = header.index("left_knee_joint")
    d = r.dof_names.index("left_knee_joint")
    assert np.array_equal(np.array([float(row[j]) for row in rows]), r.q[:, d])


def test_retarget_bad_map_raises_with_file_and_field(tmp_path):
    clip = model_path("bvh_cmu/131_01.bvh")
    h1 = model_path("unitree_h1/h1.urdf")
    bad = tmp_path / "bad.json"
    bad.write_text('{"bvh_scale": "cmu", "robot_root": "pelvis",\n'
                   ' "links": [{"robot": "pelvis", "bvh": "Pelvis"}]}')
    with pytest.raises(ValueError, match=r"bad\.json:2: links\[0\]\.bvh: 'Pelvis' is neither"):
        ikopt.retarget(clip, h1, str(bad))
    with pytest.raises(ValueError, match=r"frames: \[0, 5000\] is not within"):
        ikopt.retarget(clip, h1, str(SOURCE_DIR / "data" / "retarget" / "h1_cmu.json"),
                       last_frame=5000)
