# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""Goal files from Python equal `ikopt solve` bit for bit; pose files; reader errors.

`ikopt solve --out` writes the pose with nlohmann_json, which prints every double with enough
digits to read back the same double (round-trip exact), and Python's json reads it correctly
rounded: comparing the parsed numbers with == compares the doubles bit for bit.
"""
import json
import subprocess

import numpy as np
import pytest

import ikopt
from conftest import SOURCE_DIR, build_tool

GOALS = SOURCE_DIR / "data" / "goals"


def cli_solve(goal_file, out, *extra):
    exe = build_tool("cli")
    proc = subprocess.run([exe, "solve", "--goals", str(goal_file), "--out", str(out), *extra],
                          capture_output=True, text=True, timeout=120)
    return proc, json.loads(out.read_text()) if out.exists() else None


@pytest.mark.parametrize("name", ["panda_reach.json", "panda_reach_hard.json"])
def test_goal_file_solves_as_the_cli(panda, tmp_path, name):
    proc, cli = cli_solve(GOALS / name, tmp_path / "out.json")
    assert proc.returncode == 0, proc.stderr
    p = ikopt.load_goal_file(str(GOALS / name), panda)
    res = ikopt.solve(p)
    q_cli = np.array([cli["joints"][n] for n in panda.dof_names])
    assert np.array_equal(res.q, q_cli), (res.q - q_cli)
    assert res.status == cli["status"] and res.iterations == cli["iterations"]
    assert res.restarts == cli["restarts"] and res.cost == cli["cost"]
    # The same pose file, field for field, but for the time.
    mine = json.loads(ikopt.pose_json(panda, res, p.solver))
    mine.pop("time_s")
    cli.pop("time_s")
    assert mine == cli


def test_goal_file_carries_options_and_solver(panda):
    p = ikopt.load_goal_file(str(GOALS / "panda_reach_hard.json"), panda)
    assert p.solver != "" and isinstance(p.options, ikopt.SolverOptions)
    assert any(t[3] for t in p.terms)  # a hard goal
    q_hint = ikopt.solve(p).q
    # Explicit arguments win over the file's.
    other = ikopt.solve(p, solver="nlopt-slsqp", options=ikopt.SolverOptions(max_restarts=0))
    assert other.q.shape == q_hint.shape


def test_seed_file_round_trip(panda, tmp_path):
    proc, _ = cli_solve(GOALS / "panda_reach.json", tmp_path / "out.json")
    assert proc.returncode == 0
    q = ikopt.load_pose_file(str(tmp_path / "out.json"), panda)
    p = ikopt.load_goal_file(str(GOALS / "panda_reach.json"), panda)
    p.seed = q
    proc2, cli2 = cli_solve(GOALS / "panda_reach.json", tmp_path / "out2.json", "--seed",
                            str(tmp_path / "out.json"))
    assert proc2.returncode == 0
    res = ikopt.solve(p)
    assert np.array_equal(res.q, [cli2["joints"][n] for n in panda.dof_names])


def test_parse_goal_file(panda):
    text = json.dumps({"goals": [{"type": "position", "frame": "panda_link8",
                                  "target": [0.4, 0.0, 0.5]}]})
    res = ikopt.solve(ikopt.parse_goal_file(text, panda, "mine.json"))
    assert res.converged
    assert np.allclose(panda.frame_pose(res.q, "panda_link8")[:3, 3], [0.4, 0, 0.5], atol=1e-5)


def test_goal_file_errors_are_the_cli_messages(panda, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"goals": [\n  {"type": "position", "frame": "panda_hnd", "target": [0, 0, 0]}]}\n')
    with pytest.raises(ValueError) as e:
        ikopt.load_goal_file(str(bad), panda)
    msg = str(e.value)
    assert "bad.json:2" in msg and "unknown frame 'panda_hnd'" in msg
    proc, _ = cli_solve(bad, tmp_path / "o.json")
    assert proc.returncode == 1
    assert msg in proc.stderr  # the CLI prints "ikopt: --goals <the same message>"
    with pytest.raises(ValueError, match="cannot open"):
        ikopt.load_goal_file(str(tmp_path / "missing.json"), panda)
    with pytest.raises(ValueError, match="weigth"):
        ikopt.parse_goal_file('{"goals": [{"type": "posture", "weigth": 1}]}', panda)
    with pytest.raises(ValueError, match="expected 3 numbers"):
        ikopt.parse_goal_file('{"goals": [{"type": "position", "frame": "panda_link8", '
                              '"target": [0, 0]}]}', panda)
