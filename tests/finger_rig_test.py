#!/usr/bin/env python3
"""scripts/make-finger-rig: its rigs load in `ikopt animate` with the expected channel count;
its mass table (--masses-out) gives the fingers mass and loads with `ikopt animate --masses`.

Usage: finger_rig_test.py SCRIPT IKOPT CLIP.bvh LIMITS.json GOALS.json TMPDIR
Prints "SKIPPED: models not found: CLIP" (CTest: skipped) when the CMU clip is absent.
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from script_checks import Checks, run, skip_without  # noqa: E402

script, ikopt, clip, limits, goals, tmp = sys.argv[1:7]
skip_without(clip)
os.makedirs(tmp, exist_ok=True)
checks = Checks()
check = checks.check

# A short foot-lock edit (frames 0..5) of the goal file, for loading the rigs in animate.
spec = json.load(open(goals))
spec["range"] = [0, 5]
short = os.path.join(tmp, "foot_lock_short.json")
json.dump(spec, open(short, "w"))

# channels = 96 + 3 x (2 hands x fingers x joints + 2 feet x toes x toe joints); joints with
# channels = 31 + the added ones.
for args, channels, joints in ((["--fingers", "5", "--joints", "3"], 186, 61),
                               (["--fingers", "5", "--joints", "4"], 216, 71),
                               (["--fingers", "2", "--joints", "1"], 108, 35),
                               (["--fingers", "5", "--joints", "3", "--toes", "5"], 246, 81),
                               (["--fingers", "5", "--joints", "3", "--curl-deg", "0"], 186, 61)):
    name = "rig_" + "_".join(a.strip("-") for a in args)
    bvh = os.path.join(tmp, name + ".bvh")
    lim = os.path.join(tmp, name + ".limits.json")
    rc, out, err = run([sys.executable, script, "--bvh", clip, "--out", bvh,
                        "--limits-in", limits, "--limits-out", lim] + args)
    check(rc == 0, "%s: exit %d (%s)" % (name, rc, err.strip()))
    check("%d joints with channels, %d channels, 994 frames" % (joints, channels) in out,
          "%s: generator said %r" % (name, out.strip()))
    # The generated limits name every added joint (animate rejects a joint the BVH lacks).
    added = json.load(open(lim)) if rc == 0 else {}
    check(len([k for k in added if k.startswith(("LeftHand", "RightHand", "LeftFoot",
                                                  "RightFoot"))]) == joints - 31,
          "%s: limits for %d added joints" % (name, joints - 31))
    stats = os.path.join(tmp, name + ".csv")
    rc, out, err = run([ikopt, "animate", "--bvh", bvh, "--goals", short, "--limits", lim,
                        "--out", os.path.join(tmp, name + ".out.bvh"), "--stats", stats])
    check(rc == 0, "%s: animate exit %d (%s)" % (name, rc, err.strip()))
    check("(994 frames, 120 Hz, %d channels)" % channels in out,
          "%s: animate did not read %d channels:\n%s" % (name, channels, out[:400]))
    check("6 converged" in out, "%s: not all 6 frames converged:\n%s" % (name, out[:600]))
    if rc == 0:
        # The input's channels are replayed unchanged: the generated rig's first motion row
        # starts with the clip's six root values, as text.
        src = open(clip).read().split("Frame Time:")[1].split("\n")[1].split()
        gen = open(bvh).read().split("Frame Time:")[1].split("\n")[1].split()
        check(gen[:6] == src[:6], "%s: root channels of frame 0 changed" % name)
        check(len(gen) == channels, "%s: %d values in a motion row" % (name, len(gen)))

# --masses-in/--masses-out: the table without the hand rows, read by animate --masses (the
# hands' mass then goes to the hand and finger bones by length: balance frames solve with it).
table = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(limits))), "masses",
                     "de_leva_cmu.json")
bvh = os.path.join(tmp, "rig_mass.bvh")
lim = os.path.join(tmp, "rig_mass.limits.json")
mass = os.path.join(tmp, "rig_mass.masses.json")
rc, out, err = run([sys.executable, script, "--bvh", clip, "--out", bvh, "--limits-in", limits,
                    "--limits-out", lim, "--masses-in", table, "--masses-out", mass,
                    "--joints", "2"])
check(rc == 0, "masses: exit %d (%s)" % (rc, err.strip()))
rows = json.load(open(mass))["segments"] if rc == 0 else []
joints_in = [r["joint"] for r in rows]
check(len(rows) == 29 and "lhand" not in joints_in and "rhand" not in joints_in and
      "LeftHip" in joints_in, "masses: rows %r" % joints_in)
spec = json.load(open(goals.replace("foot_lock", "whole_figure")))
spec["range"] = [800, 803]  # balance frames
bal = os.path.join(tmp, "whole_figure_balance.json")
json.dump(spec, open(bal, "w"))
rc, out, err = run([ikopt, "animate", "--bvh", bvh, "--goals", bal, "--limits", lim,
                    "--masses", mass, "--out", os.path.join(tmp, "rig_mass.out.bvh")])
check(rc == 0 and "masses:      " + mass in out and "4 converged" in out,
      "masses: animate exit %d:\n%s%s" % (rc, out[:600], err.strip()))
rc, out, err = run([sys.executable, script, "--bvh", clip, "--out", os.path.join(tmp, "z.bvh"),
                    "--masses-in", table])
check(rc == 1 and "--masses-in and --masses-out go together" in err,
      "lone --masses-in: exit %d, %r" % (rc, err))

# Bad input: one line naming the field.
rc, out, err = run([sys.executable, script, "--bvh", clip, "--out", os.path.join(tmp, "x.bvh"),
                    "--hands", "lhand,nohand"])
check(rc == 1 and err.count("\n") == 1 and "--hands: no joint 'nohand'" in err,
      "bad --hands: exit %d, stderr %r" % (rc, err))
check(not os.path.exists(os.path.join(tmp, "x.bvh")), "bad --hands wrote its output")
rc, out, err = run([sys.executable, script, "--bvh", clip, "--out", os.path.join(tmp, "y.bvh"),
                    "--joints", "0"])
check(rc == 1 and "--joints: must be >= 1" in err, "bad --joints: exit %d, %r" % (rc, err))

checks.finish()
