#!/usr/bin/env python3
"""scripts/overhead-time and solver_benchmark --iterations: one short round gives every set's
time, evaluations and both factors (finite, positive, the factor the quotient it names; no
timing bound), every solve converges; bad arguments are refused with a one-line error.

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
    for k in ("evaluate_jacobian_us", "evaluate_residual_us"):
        check(math.isfinite(d[k]) and d[k] > 0, "%s = %r is a positive time" % (k, d[k]))
    for s in ("near", "mid", "at"):
        r = d["sets"].get(s)
        check(r is not None, "set %s reported" % s)
        if r is None:
            continue
        check(r["success_rate"] == 1.0, "%s: every solve converged (%r)" % (s, r))
        check(r["evaluations"] >= 1.0, "%s: at least one evaluation per solve" % s)
        # The factors are ratios of times: finite and positive (how large is the benchmark's
        # business, not this test's — no timing bound here).
        for k in ("factor_fk_jacobian_unit", "factor_evaluations_made"):
            check(math.isfinite(r[k]) and r[k] > 0.0, "%s: %s = %r" % (s, k, r[k]))
        check(r["factor_fk_jacobian_unit"] ==
              r["solve_us"] / (r["evaluations"] * d["evaluate_jacobian_us"]),
              "%s: the factor is solve / (evaluations x one evaluation with J)" % s)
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
