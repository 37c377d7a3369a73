"""``python -m sparsecoord`` is the ``sparsecoord`` command line; ``sparsecoord config
--cmake-dir | --include-dir | --lib-dir | --layouts-dir`` print where this installation keeps the C++
package, its headers, its static library and the built-in layout files (docs/cpp.md); the CMake package sets
``sparsecoord_LAYOUTS_DIR`` when the layouts are installed beside it.

A regular install (CI's ``pip install .``) has all of them. An editable one may lack the C++
package: then the command says so on stderr and exits 2."""

import shutil
import subprocess
import sys
from pathlib import Path
from typing import Optional

import pytest

import sparsecoord
from sparsecoord.cli import main
from sparsecoord.plugins import registry

REGULAR_INSTALL = len(sparsecoord.__path__) == 1  # an editable install spreads the package out


def cmake() -> str:
    beside_python = Path(sys.executable).parent / "cmake"
    found = str(beside_python) if beside_python.exists() else shutil.which("cmake")
    assert found, "cmake is needed (the test extra installs it)"
    return found


def eigen_prefix() -> str:
    return subprocess.run([sys.executable, "-m", "cmeel", "cmake"], capture_output=True, text=True,
                          check=True).stdout.strip()


def where(capsys: pytest.CaptureFixture[str], option: str) -> Optional[Path]:
    """The directory ``sparsecoord config OPTION`` prints, or None after its exit-2 error."""
    status = main(["config", option])
    out, err = capsys.readouterr()
    if status == 2:
        assert out == "" and err.startswith("sparsecoord: error: ") and err.count("\n") == 1, err
        return None
    assert status == 0 and err == ""
    path = Path(out.rstrip("\n"))
    assert out.count("\n") == 1 and path.is_absolute() and path.is_dir()
    return path


def test_python_dash_m_is_the_command_line_and_prints_the_layouts_dir():
    out = subprocess.run([sys.executable, "-m", "sparsecoord", "config", "--layouts-dir"], capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stderr
    # The path is the last line: an editable install may print one of its own first, when it rebuilds.
    layouts = Path(out.stdout.splitlines()[-1])
    assert (layouts / "TTG.txt").is_file() and (layouts / "ISR.txt").is_file()
    listing = subprocess.run([sys.executable, "-m", "sparsecoord", "list", "--json"], capture_output=True, text=True)
    assert listing.returncode == 0 and '"games"' in listing.stdout, listing.stderr
    version = subprocess.run([sys.executable, "-m", "sparsecoord", "--version"], capture_output=True, text=True)
    assert version.returncode == 0 and version.stdout.splitlines()[-1] == f"sparsecoord {sparsecoord.__version__}"


def test_the_old_form_names_the_command_it_moved_to(capsys):
    assert main(["--layouts-dir"]) == 2
    assert capsys.readouterr().err == ("sparsecoord: error: unrecognized arguments: --layouts-dir "
                                       "(moved: sparsecoord config --layouts-dir)\n")


def test_layouts_dir_holds_the_built_in_maps(capsys):
    layouts = where(capsys, "--layouts-dir")
    assert layouts is not None and (layouts / "TTG.txt").is_file()
    assert registry().games["TTG"].path.resolve() == layouts / "TTG.txt"


def test_cmake_dir_and_include_dir_are_the_installed_package_or_reported_missing(capsys):
    cmake_dir, include = where(capsys, "--cmake-dir"), where(capsys, "--include-dir")
    if REGULAR_INSTALL:
        assert cmake_dir == Path(sparsecoord.cmake_dir()).resolve()
    if cmake_dir is not None:
        assert (cmake_dir / "sparsecoordConfig.cmake").is_file()
    if include is not None:
        assert (include / "sparsecoord" / "ddl.hpp").is_file()
        assert cmake_dir == include.parent / "lib" / "cmake" / "sparsecoord"


def test_lib_dir_holds_the_static_core_beside_the_cmake_package(capsys):
    lib = where(capsys, "--lib-dir")
    if REGULAR_INSTALL:
        assert lib is not None
    if lib is not None:
        assert (lib / "libsparsecoord_core.a").is_file()
        cmake_dir = where(capsys, "--cmake-dir")
        assert cmake_dir is None or cmake_dir == lib / "cmake" / "sparsecoord"


def test_a_missing_directory_is_one_line_on_stderr_and_exit_status_2(monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(sparsecoord, "__path__", [str(tmp_path)])
    assert main(["config", "--cmake-dir"]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err == (f"sparsecoord: error: the C++ CMake package (sparsecoordConfig.cmake) is not installed in "
                   f"{tmp_path} (an editable install may lack it; `pip install .` installs it)\n")
    assert main(["config", "--include-dir"]) == 2
    assert "the C++ headers is not installed" in capsys.readouterr().err
    assert main(["config", "--lib-dir"]) == 2
    assert "the C++ static library (libsparsecoord_core.a) is not installed" in capsys.readouterr().err


def test_exactly_one_option_is_required(capsys):
    assert main(["config"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("sparsecoord: error: one of the arguments --cmake-dir --include-dir --lib-dir --layouts-dir is "
                          "required") and err.count("\n") == 1
    assert main(["config", "--cmake-dir", "--layouts-dir"]) == 2
    assert "not allowed with" in capsys.readouterr().err


def test_the_cmake_package_sets_the_layouts_dir_when_they_are_installed_beside_it(tmp_path, capsys):
    config_dir, layouts = where(capsys, "--cmake-dir"), where(capsys, "--layouts-dir")
    if config_dir is None:
        assert not REGULAR_INSTALL
        pytest.skip("no C++ package in this (editable) install")
    probe = tmp_path / "probe"
    probe.mkdir()
    (probe / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.18)\nproject(probe LANGUAGES NONE)\n"
        "find_package(sparsecoord 0.1 CONFIG REQUIRED)\n"
        'file(WRITE "${CMAKE_BINARY_DIR}/layouts.txt" "${sparsecoord_LAYOUTS_DIR}")\n')
    subprocess.run([cmake(), "-S", str(probe), "-B", str(tmp_path / "build"), f"-Dsparsecoord_DIR={config_dir}",
                    f"-DCMAKE_PREFIX_PATH={eigen_prefix()}"], check=True, capture_output=True)
    found = (tmp_path / "build" / "layouts.txt").read_text()
    # The package's prefix is the directory holding sparsecoord/ (site-packages for a wheel).
    if (config_dir.parents[3] / "sparsecoord_games" / "layouts" / "TTG.txt").is_file():
        assert Path(found).resolve() == layouts
    else:
        assert not REGULAR_INSTALL and found == ""  # an editable install keeps the layouts in the sources
