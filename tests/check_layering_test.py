#!/usr/bin/env python3
# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""The layering check (tests/check_layering.py) finds every kind of forbidden include in a
scratch tree, and passes a tree whose includes follow the module order."""
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_layering  # noqa: E402


def write(root, rel, text):
    path = os.path.join(root, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


class CheckLayering(unittest.TestCase):
    def test_clean_tree_passes(self):
        with tempfile.TemporaryDirectory() as d:
            write(d, "skeleton/skeleton.h", '#include "common/expected.h"\n#include <vector>\n')
            write(d, "objectives/goal.h", '#include "skeleton/skeleton.h"\n')
            write(d, "solver/solver.cc", '#include "objectives/goal.h"\n')
            write(d, "character/edit.cc", '#include "solver/solver.h"\n')
            write(d, "render/picture.cc", '#include "character/edit.h"\n')
            write(d, "io/goal_file.cc", '#include "solver/problem.h"\n#include "character/m.h"\n')
            write(d, "tools/main.cc", '#include "io/bvh.h"\n#include "render/svg.h"\n')
            self.assertEqual(check_layering.violations(d), [])

    def test_every_never_arrow_is_reported(self):
        with tempfile.TemporaryDirectory() as d:
            write(d, "skeleton/skeleton.cc", '#include "objectives/objective.h"\n')
            write(d, "objectives/goal.cc", '// a comment\n#include "solver/problem.h"\n')
            write(d, "constraints/bounds.h", '#include "solver/solver.h"\n')
            write(d, "solver/solver.cc", '#include "io/goal_file.h"\n')
            write(d, "character/edit.cc", '#include "render/svg.h"\n')
            write(d, "render/picture.cc", '#include "io/bvh.h"\n')
            write(d, "io/goal_file.cc", '#include "solver/solver.h"\n#include "render/svg.h"\n')
            write(d, "io/batch.cc", '  #  include "solver/batch.h"\n')
            write(d, "common/expected.h", '#include "tests/support/test_support.h"\n')
            found = check_layering.violations(d)
            where = sorted(v.split(": includes")[0] for v in found)
            self.assertEqual(where, sorted([
                "skeleton/skeleton.cc:1", "objectives/goal.cc:2", "constraints/bounds.h:1",
                "solver/solver.cc:1", "character/edit.cc:1", "render/picture.cc:1",
                "io/goal_file.cc:1", "io/goal_file.cc:2", "io/batch.cc:1", "common/expected.h:1"]))

    def test_main_exit_codes(self):
        with tempfile.TemporaryDirectory() as d:
            write(d, "skeleton/skeleton.h", "\n")
            sys.argv = ["check_layering.py", d]
            self.assertEqual(check_layering.main(), 0)
            write(d, "skeleton/bad.cc", '#include "solver/solver.h"\n')
            self.assertEqual(check_layering.main(), 1)
            sys.argv = ["check_layering.py", os.path.join(d, "missing")]
            self.assertEqual(check_layering.main(), 2)


if __name__ == "__main__":
    unittest.main()
