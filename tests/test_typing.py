"""The package is typed for its users: ``mypy --strict`` passes on the example plugin and on a
user's script (tests/typing/user_script.py), through the package's annotations, its py.typed
marker and the core's generated stub ``_core.pyi``; the script's deliberate type errors are
reported, so the types stay precise (Literal options and parameter kinds, action arrays)."""

import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Dict

import sparsecoord

ROOT = Path(__file__).resolve().parents[1]
USER_SCRIPT = ROOT / "tests" / "typing" / "user_script.py"
TARGETS = [ROOT / "examples" / "sparsecoord-example-plugin" / "src", USER_SCRIPT]
# The package as a user's checker sees it: its own errors are not the user's (as for any installed
# package; this matters only for the merged copy of an editable install, below).
CONFIG = "[mypy]\n[mypy-sparsecoord.*]\nfollow_imports = silent\nignore_errors = True\n"


def mypy_env(tmp_path: Path) -> Dict[str, str]:
    """The environment for mypy. A regular install (CI's ``pip install .``) is one directory
    holding the sources, py.typed and _core.pyi, found in site-packages. An editable install
    spreads the package over the sources and the build's install tree, which mypy cannot merge:
    then the parts are copied into one package on MYPYPATH, as a wheel would hold them."""
    env = {k: v for k, v in os.environ.items() if k != "MYPYPATH"}
    parts = [Path(p) for p in sparsecoord.__path__]
    if len(parts) == 1 and (parts[0] / "py.typed").is_file() and (parts[0] / "_core.pyi").is_file():
        return env
    merged = tmp_path / "typed" / "sparsecoord"
    merged.mkdir(parents=True)
    for part in reversed(parts):  # the first directory wins, as for imports
        for path in part.iterdir():
            if path.is_file() and (path.suffix in (".py", ".pyi") or path.name == "py.typed"):
                shutil.copy2(path, merged / path.name)
    missing = [name for name in ("py.typed", "_core.pyi", "__init__.py") if not (merged / name).is_file()]
    assert not missing, f"the installed package {parts} has no {', '.join(missing)}"
    env["MYPYPATH"] = str(merged.parent)
    return env


def test_mypy_strict_passes_on_the_example_plugin_and_a_user_script(tmp_path):
    (tmp_path / "mypy.ini").write_text(CONFIG)
    out = subprocess.run([sys.executable, "-m", "mypy", "--strict", "--config-file", "mypy.ini",
                          "--cache-dir", str(tmp_path / "cache"), *map(str, TARGETS)],
                         cwd=tmp_path, env=mypy_env(tmp_path), capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "Success: no issues found in 2 source files" in out.stdout


def test_the_user_script_runs():
    out = subprocess.run([sys.executable, str(USER_SCRIPT)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    # (an editable install may print a line of its own first, when it rebuilds the core)
    assert out.stdout.splitlines()[-1].startswith("ok ddl "), out.stdout
