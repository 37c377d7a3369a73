"""The installed core is a CMake package: a C++ tool can find_package it and run DDL."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

from sparsecoord.plugins import registry

CONSUMER = Path(__file__).resolve().parents[1] / "examples" / "cpp-consumer"


def eigen_prefix() -> str:
    out = subprocess.run([sys.executable, "-m", "cmeel", "cmake"], capture_output=True, text=True, check=True)
    return out.stdout.strip()


def cmake() -> str:
    beside_python = Path(sys.executable).parent / "cmake"
    found = str(beside_python) if beside_python.exists() else shutil.which("cmake")
    assert found, "cmake is needed (the test extra installs it)"
    return found


def config_dir(option: str) -> Path:
    """What ``python -m sparsecoord config OPTION`` prints, as docs/cpp.md configures the consumer."""
    out = subprocess.run([sys.executable, "-m", "sparsecoord", "config", option], capture_output=True, text=True,
                         env={**os.environ, "SKBUILD_EDITABLE_VERBOSE": "0"})
    assert out.returncode == 0, out.stderr
    return Path(out.stdout.splitlines()[-1])  # an editable install may print a line of its own first


def test_cpp_tool_builds_against_the_installed_core(tmp_path):
    build = tmp_path / "build"
    subprocess.run([cmake(), "-S", str(CONSUMER), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                    f"-Dsparsecoord_DIR={config_dir('--cmake-dir')}", f"-DCMAKE_PREFIX_PATH={eigen_prefix()}"],
                   check=True, capture_output=True)
    subprocess.run([cmake(), "--build", str(build), "-j", "2"], check=True, capture_output=True)
    layout = config_dir("--layouts-dir") / "ISR.txt"
    assert layout.resolve() == registry().games["ISR"].path.resolve()
    out = subprocess.run([str(build / "ddl_on_layout"), str(layout), "300"], check=True, capture_output=True,
                         text=True).stdout
    lines = out.strip().splitlines()
    assert len(lines) == 2 and lines[0].startswith("agent 1: coordinated states ")
    bad = subprocess.run([str(build / "ddl_on_layout"), str(tmp_path / "missing.txt"), "1"], capture_output=True,
                         text=True)
    assert bad.returncode == 1 and "cannot read layout file" in bad.stderr
