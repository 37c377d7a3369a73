"""The C++ module's type stub is a committed file, python/sparsecoord/_core.pyi, shipped in the
wheel as it is (the build does not generate it). It must be what nanobind's stub generator makes
of the installed module, so a change to the bindings comes with its regenerated stub, and the
diff of the stub shows what the change did to the Python interface."""

import difflib
import subprocess
import sys
from pathlib import Path

import sparsecoord._core

ROOT = Path(__file__).resolve().parents[1]
STUB = ROOT / "python" / "sparsecoord" / "_core.pyi"
# From the repository root, with the rebuilt module installed (docs/cpp.md, "The type stub").
REGENERATE = "python -m nanobind.stubgen -q -m sparsecoord._core -o python/sparsecoord/_core.pyi"
MAX_DIFF_LINES = 200


def nanobind_version() -> str:
    try:
        import nanobind
    except ImportError:
        return "(nanobind is not installed: the test extra installs it)"
    return nanobind.__version__


def test_the_committed_stub_is_what_stubgen_makes_of_the_installed_module(tmp_path):
    generated = tmp_path / "_core.pyi"
    # In a subprocess, exactly as the regeneration command runs; outside the sources, so that
    # the module imported is the installed one.
    out = subprocess.run([sys.executable, "-m", "nanobind.stubgen", "-q", "-m", "sparsecoord._core",
                          "-o", str(generated)], cwd=tmp_path, capture_output=True, text=True)
    assert out.returncode == 0, f"nanobind.stubgen failed (nanobind {nanobind_version()}):\n{out.stdout}{out.stderr}"
    committed = STUB.read_text(encoding="utf-8").splitlines(keepends=True)
    fresh = generated.read_text(encoding="utf-8").splitlines(keepends=True)
    if committed == fresh:
        return
    diff = list(difflib.unified_diff(committed, fresh, "python/sparsecoord/_core.pyi (committed)",
                                     f"stubgen of {sparsecoord._core.__file__}"))
    shown = "".join(diff[:MAX_DIFF_LINES])
    if len(diff) > MAX_DIFF_LINES:
        shown += f"... ({len(diff) - MAX_DIFF_LINES} more diff lines)\n"
    raise AssertionError(
        f"python/sparsecoord/_core.pyi differs from what nanobind.stubgen (nanobind {nanobind_version()}) "
        f"makes of the installed module. If the bindings changed, rebuild the module and regenerate the "
        f"stub from the repository root with\n\n    {REGENERATE}\n\nthen review and commit it. "
        f"The difference (- committed, + generated):\n\n{shown}")


def test_the_stub_is_shipped_from_the_package_sources():
    # wheel.packages copies python/sparsecoord into the wheel, stub included; CMake installs no
    # second _core.pyi beside it (two files for one wheel path would collide).
    assert STUB.is_file()
    pyproject = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    assert '"python/sparsecoord"' in pyproject
    cmake = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    assert "nanobind_add_stub(" not in cmake and "-m nanobind.stubgen" not in cmake
