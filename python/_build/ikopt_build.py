# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""A minimal PEP 517 build backend for `pip install --no-build-isolation ./python`.

build_wheel configures the project (the folder above python/) with CMake into
build/pip-<python tag> (IKOPT_PYTHON=ON, tests, benchmarks and the program off, Release, this
interpreter), builds the target _ikopt with two jobs (IKOPT_PIP_JOBS changes it), and writes a
wheel holding ikopt/__init__.py, the extension module and the dist-info. No sdist: install from
the source tree.
"""
import base64
import hashlib
import os
import pathlib
import shutil
import subprocess
import sys
import sysconfig
import zipfile

NAME = "ikopt"
VERSION = "0.1.0"
PYTHON_DIR = pathlib.Path(__file__).resolve().parents[1]
SOURCE_DIR = PYTHON_DIR.parent


def _tags():
    py = f"cp{sys.version_info.major}{sys.version_info.minor}"
    plat = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return py, py, plat


def get_requires_for_build_wheel(config_settings=None):
    return []


def _metadata():
    return (f"Metadata-Version: 2.1\nName: {NAME}\nVersion: {VERSION}\n"
            "Summary: Inverse kinematics as nonlinear programming (Zhao & Badler)\n"
            "License: Apache-2.0\nRequires-Python: >=3.9\nRequires-Dist: numpy\n")


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    info = pathlib.Path(metadata_directory) / f"{NAME}-{VERSION}.dist-info"
    info.mkdir(parents=True, exist_ok=True)
    (info / "METADATA").write_text(_metadata())
    return info.name


def _build_module():
    py, _, _ = _tags()
    build = SOURCE_DIR / "build" / f"pip-{py}"
    args = ["cmake", "-S", str(SOURCE_DIR), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
            "-DIKOPT_PYTHON=ON", "-DIKOPT_BUILD_TESTS=OFF", "-DIKOPT_BUILD_BENCH=OFF",
            "-DIKOPT_BUILD_TOOLS=OFF", f"-DPython3_EXECUTABLE={sys.executable}"]
    if shutil.which("ccache"):
        args.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
    subprocess.run(args, check=True, stdout=sys.stderr)
    jobs = os.environ.get("IKOPT_PIP_JOBS", "2")
    subprocess.run(["cmake", "--build", str(build), "--target", "_ikopt", "-j", jobs],
                   check=True, stdout=sys.stderr)
    package = build / "python" / NAME
    modules = sorted(package.glob("_ikopt*.so"))
    if not modules:
        raise RuntimeError(f"ikopt_build: no _ikopt module in {package}")
    return modules[0]


def _record_line(arcname, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{arcname},sha256={digest},{len(data)}"


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    module = _build_module()
    py, abi, plat = _tags()
    tag = f"{py}-{abi}-{plat}"
    wheel_name = f"{NAME}-{VERSION}-{tag}.whl"
    info = f"{NAME}-{VERSION}.dist-info"
    files = {f"{NAME}/{p.name}": p.read_bytes() for p in sorted((PYTHON_DIR / NAME).glob("*.py"))}
    files[f"{NAME}/{module.name}"] = module.read_bytes()
    files[f"{info}/METADATA"] = _metadata().encode()
    files[f"{info}/WHEEL"] = (f"Wheel-Version: 1.0\nGenerator: ikopt_build\n"
                              f"Root-Is-Purelib: false\nTag: {tag}\n").encode()
    record = [_record_line(name, data) for name, data in files.items()]
    record.append(f"{info}/RECORD,,")
    files[f"{info}/RECORD"] = ("\n".join(record) + "\n").encode()
    path = pathlib.Path(wheel_directory) / wheel_name
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in files.items():
            z.writestr(name, data)
    return wheel_name
