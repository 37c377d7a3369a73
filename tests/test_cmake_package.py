"""The installed core is a CMake package: a C++ tool can find_package it and run DDL; docs/cpp.md
shows that tool's files as they are; the headers' types say what docs/cpp.md says."""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from sparsecoord.plugins import registry

ROOT = Path(__file__).resolve().parents[1]
CONSUMER = ROOT / "examples" / "cpp-consumer"

# Compiled against the installed package: the action type of both step APIs, and the exception
# an unreadable layout file throws (docs/cpp.md).
CHECKS = r"""
#include <sparsecoord/layout.hpp>
#include <sparsecoord/vector_game.hpp>

#include <iostream>
#include <type_traits>

namespace sc = sparsecoord;
static_assert(std::is_same_v<decltype(&sc::Game::step), void (sc::Game::*)(const sc::ActionIndex*)>);
static_assert(std::is_same_v<decltype(&sc::VectorGame::step),
                             void (sc::VectorGame::*)(const sc::ActionIndex*, sc::VectorStep&)>);
static_assert(std::is_base_of_v<sc::InputError, sc::LayoutError>);

int main(int argc, char** argv) {
  try {
    sc::load_layout(argc > 1 ? argv[1] : "");
  } catch (const sc::LayoutError& e) {
    std::cout << "LayoutError: " << e.what() << "\n";
    return 0;
  }
  return 1;
}
"""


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


def code_blocks(text: str, language: str) -> "list[str]":
    return re.findall(rf"^```{language}\n(.*?)^```$", text, flags=re.S | re.M)


def test_the_docs_show_the_example_consumer_as_it_is():
    doc = (ROOT / "docs" / "cpp.md").read_text()
    assert (CONSUMER / "CMakeLists.txt").read_text() in code_blocks(doc, "cmake")
    assert (CONSUMER / "main.cpp").read_text() in code_blocks(doc, "cpp")


def test_the_installed_headers_declare_one_action_type_and_layout_errors(tmp_path):
    source = tmp_path / "checks"
    source.mkdir()
    (source / "checks.cpp").write_text(CHECKS)
    (source / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.18)\nproject(checks LANGUAGES CXX)\nset(CMAKE_CXX_STANDARD 17)\n"
        "find_package(sparsecoord 0.1 CONFIG REQUIRED)\nadd_executable(checks checks.cpp)\n"
        "target_link_libraries(checks PRIVATE sparsecoord::core)\n")
    build = tmp_path / "build"
    subprocess.run([cmake(), "-S", str(source), "-B", str(build), f"-Dsparsecoord_DIR={config_dir('--cmake-dir')}",
                    f"-DCMAKE_PREFIX_PATH={eigen_prefix()}"], check=True, capture_output=True)
    built = subprocess.run([cmake(), "--build", str(build)], capture_output=True, text=True)
    assert built.returncode == 0, built.stdout + built.stderr
    missing = tmp_path / "missing.txt"
    out = subprocess.run([str(build / "checks"), str(missing)], capture_output=True, text=True)
    assert (out.returncode, out.stdout) == (0, f"LayoutError: cannot read layout file '{missing}'\n")
