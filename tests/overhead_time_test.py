#!/usr/bin/env python3
"""scripts/overhead-time and solver_benchmark --iterations: one short round gives every set's
time, evaluations and both factors; a solve costs more than the evaluations it makes (factor
> 1), every solve converges; bad arguments are refused with a one-line error.

Usage: overhead_time_test.py SCRIPT BUILD_DIR PANDA_URDF TMPDIR
Prints "SKIPPED: models not found: PANDA_URDF" (CTest: skipped) when the model is absent.
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from script_checks import Checks, run, skip_without  # noqa: E402

script, build, panda, tmp = sys.argv[1:5]
skip_without(panda)
os.makedirs(tmp, exist_ok=True)
checks = Checks()
check = checks.check

out = os.path.join(tmp, "overhead_time.json")
rc, stdout, stderr = run([sys.executable, script, "--build", build, "--rounds", "1",
                          "--min-time", "0.01", "--json", out])
check(rc == 0, "overhead-time exit %d: %s" % (rc, stderr[-300:]))
if rc == 0:
    d = json.load(open(out))
    check(d["evaluate_jacobian_us"] > d["evaluate_residual_us"] > 0,
          "an evaluation with J costs more than one without: %r" % d)
    for s in ("near", "mid", "at"):
        r = d["sets"].get(s)
        check(r is not None, "set %s reported" % s)
        if r is None:
            continue
        check(r["success_rate"] == 1.0, "%s: every solve converged (%r)" % (s, r))
        check(r["evaluations"] >= 1.0, "%s: at least one evaluation per solve" % s)
        # A solve costs more than the evaluations it makes; priced with J throughout, only
        # where its evaluations are J evaluations (not at the goal's one residual).
        keys = ["factor_evaluations_made"] + (["factor_fk_jacobian_unit"] if s != "at" else [])
        for k in keys:
            check(math.isfinite(r[k]) and r[k] > 1.0, "%s: %s = %r > 1" % (s, k, r[k]))
    check(d["sets"]["at"]["evaluations"] == 1.0, "at the goal: one evaluation per solve")
    check("| near |" in stdout and "factor" in stdout, "the Markdown table is printed")

rc, _, stderr = run([sys.executable, script, "--build", build, "--rounds", "0"])
check(rc != 0 and "--rounds must be >= 1" in stderr, "--rounds 0 refused: %r" % stderr)
rc, _, stderr = run([sys.executable, script, "--build", os.path.join(tmp, "nowhere")])
check(rc != 0 and "not found" in stderr, "a missing build refused: %r" % stderr)

exe = os.path.join(build, "bench", "solver_benchmark")
rc, stdout, _ = run([exe, "--iterations=256", "--benchmark_filter=^BM_SolveInto/at/default"])
check(rc == 0 and "iterations:256" in stdout and " 256 " in stdout,
      "--iterations=256 runs exactly 256 solves: %r" % stdout[-300:])
rc, _, stderr = run([exe, "--iterations=x"])
check(rc == 1 and "--iterations needs a positive integer, got 'x'" in stderr,
      "--iterations=x refused: %r" % stderr)

checks.finish()
