#!/usr/bin/env python3
# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""Fails when a file of a library module includes a header of a module it must not depend on.

The library's modules and what each may include (docs/architecture.md draws the same graph):

    common < skeleton < objectives, constraints < solver < character < io
                                                            character < render
    collision (when it exists) sits on skeleton; objectives may use it.

The "never" arrows this enforces, besides the order above:
  * skeleton/ includes nothing of ikopt but common/;
  * objectives/ and constraints/ never include solver/ (or anything above);
  * solver/ and character/ never include io/ or render/;
  * render/ never includes io/, io/ never includes render/;
  * io/ includes no algorithm of solver/: only the data types a reader builds
    (problem, options, result, the solver-name list), never the front end
    (solver.h, batch.h), the compiled problem or a backend;
  * no library file includes tools/, bench/, tests/, examples/ or python/.

Usage: check_layering.py SOURCE_DIR   (exit 0: clean; exit 1: one line per violation)
"""
import os
import re
import sys

# Module -> modules it may include (its own is always allowed).
ALLOWED = {
    "common": set(),
    "skeleton": {"common"},
    "collision": {"common", "skeleton"},
    "objectives": {"common", "skeleton", "collision"},
    "constraints": {"common", "skeleton"},
    "solver": {"common", "skeleton", "collision", "objectives", "constraints"},
    "character": {"common", "skeleton", "collision", "objectives", "constraints", "solver"},
    "render": {"common", "skeleton", "collision", "objectives", "constraints", "solver",
               "character"},
    "io": {"common", "skeleton", "collision", "objectives", "constraints", "solver",
           "character"},
}
# The only solver/ headers io/ may include: data types, no algorithm.
IO_SOLVER_HEADERS = {"solver/problem.h", "solver/solver_options.h", "solver/solve_result.h",
                     "solver/solver_names.h"}
# Top-level folders that are not library modules (their includes are not restricted, and no
# library file may include them).
NOT_LIBRARY = {"tools", "bench", "tests", "examples", "python", "viewer"}

INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')


def violations(source_dir):
    found = []
    for module in sorted(ALLOWED):
        folder = os.path.join(source_dir, module)
        if not os.path.isdir(folder):
            continue
        for root, _, files in os.walk(folder):
            for name in sorted(files):
                if not name.endswith((".h", ".cc", ".in")):
                    continue
                path = os.path.join(root, name)
                rel = os.path.relpath(path, source_dir)
                with open(path, encoding="utf-8", errors="replace") as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        header = m.group(1)
                        target = header.split("/", 1)[0] if "/" in header else None
                        if target is None or target == module:
                            continue
                        why = None
                        if target in NOT_LIBRARY:
                            why = "a library file includes " + target + "/"
                        elif target in ALLOWED and target not in ALLOWED[module]:
                            why = module + "/ must not depend on " + target + "/"
                        elif (module == "io" and target == "solver"
                              and header not in IO_SOLVER_HEADERS):
                            why = "io/ reads files and runs no algorithm: only " + \
                                  ", ".join(sorted(IO_SOLVER_HEADERS)) + " of solver/"
                        if why:
                            found.append(f"{rel}:{number}: includes \"{header}\": {why}")
    return found


def main():
    if len(sys.argv) != 2:
        print("usage: check_layering.py SOURCE_DIR", file=sys.stderr)
        return 2
    source_dir = sys.argv[1]
    if not os.path.isdir(os.path.join(source_dir, "skeleton")):
        print(f"check_layering: {source_dir}: no skeleton/ folder (not an ikopt tree)",
              file=sys.stderr)
        return 2
    found = violations(source_dir)
    for v in found:
        print(v)
    if found:
        print(f"check_layering: {len(found)} include(s) against the module order", file=sys.stderr)
        return 1
    print("check_layering: no include against the module order")
    return 0


if __name__ == "__main__":
    sys.exit(main())
