# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""Shared fixtures: the built package, the build tree's program and helper, the shared models.

Run from the source tree after a build:
    PYTHONPATH=build/release/python /usr/bin/python3 -m pytest -q python/tests
Tests that need a model absent from IKOPT_MODELS_DIR (the CMake cache variable, written to
build/release/python/ikopt_build_info.json; the environment variable IKOPT_MODELS_DIR wins)
are skipped with the path they looked for.
"""
import json
import os
import pathlib

import numpy as np
import pytest

import ikopt

PACKAGE_DIR = pathlib.Path(ikopt.__file__).resolve().parent
INFO_FILE = PACKAGE_DIR.parent / "ikopt_build_info.json"
BUILD_INFO = json.loads(INFO_FILE.read_text()) if INFO_FILE.exists() else {}
SOURCE_DIR = pathlib.Path(BUILD_INFO.get("source_dir") or pathlib.Path(__file__).parents[2])
MODELS_DIR = pathlib.Path(os.environ.get("IKOPT_MODELS_DIR") or BUILD_INFO.get("models_dir") or
                          SOURCE_DIR.parent / "shared" / "models")

# Chains of the shared models: (file under MODELS_DIR, base, tip, floating_base).
CHAINS = {
    "panda": ("panda/panda.urdf", "panda_link0", "panda_link8", False),
    "ur5e": ("ur5e/ur5e.urdf", "base_link", "tool0", False),
    "iiwa14": ("iiwa14/iiwa14_no_collision.urdf", "base", "iiwa_link_ee", False),
    "atlas_arm": ("atlas/atlas_minimal_contact.urdf", "pelvis", "l_hand", True),
}


def model_path(relative):
    """The path of a shared model, or pytest.skip naming where it was looked for."""
    p = MODELS_DIR / relative
    if not p.exists():
        pytest.skip(f"model not found: {p}")
    return str(p)


def build_tool(key):
    """A program of the build tree (ikopt_build_info.json), or pytest.skip."""
    p = BUILD_INFO.get(key, "")
    if not p or not pathlib.Path(p).exists():
        pytest.skip(f"{key} not built (ikopt_build_info.json: {p!r})")
    return p


@pytest.fixture(scope="session")
def panda():
    """The embedded default model (always available)."""
    return ikopt.Skeleton.default()


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def random_q(sk, rng):
    """A configuration drawn within the limits (infinite bounds: +-pi)."""
    lo = np.where(np.isfinite(sk.lower), sk.lower, -np.pi)
    hi = np.where(np.isfinite(sk.upper), sk.upper, np.pi)
    return rng.uniform(lo, hi)
