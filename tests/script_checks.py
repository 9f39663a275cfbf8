"""Helpers of the tests that drive a script or a program (tests/*_test.py): skip where the
shared models are absent, run a command, collect failed checks and exit with their count.
"""
import os
import subprocess
import sys


def skip_without(path):
    """Prints "SKIPPED: models not found: PATH" (CTest: skipped) and exits 0 if path is absent."""
    if not os.path.exists(path):
        print("SKIPPED: models not found: " + path)
        sys.exit(0)


def run(cmd):
    """(exit code, stdout, stderr) of cmd; 127 and the reason if it cannot be started."""
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    except OSError as e:
        return 127, "", "%s: %s" % (cmd[0], e)
    return p.returncode, p.stdout, p.stderr


class Checks:
    """check(cond, what) records and prints a failure; finish() exits 1 if any was recorded."""

    def __init__(self):
        self.failures = []

    def check(self, cond, what):
        if not cond:
            self.failures.append(what)
            print("FAIL: " + what)

    def finish(self):
        print("%d failures" % len(self.failures))
        sys.exit(1 if self.failures else 0)
