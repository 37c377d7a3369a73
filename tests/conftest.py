import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import sparsecoord
from sparsecoord import plugins


def layout_text(map_rows: str, **header: str) -> str:
    lines = [f"{key.replace('_N', ' ').replace('__', ' ')}: {value}" for key, value in header.items()]
    return "\n".join(lines + ["map:", textwrap.dedent(map_rows).strip("\n")]) + "\n"


def snake_rows(width: int, corridors: int) -> str:
    """Corridors joined at alternate ends: agent 1 walks all of them to its goal, agent 2
    stands one step from its own in a dead end of the last row."""
    rows = []
    for k in range(corridors):
        rows.append(list("." * width))
        if k < corridors - 1:
            wall = list("#" * width)
            wall[width - 1 if k % 2 == 0 else 0] = "."
            rows.append(wall)
    rows[0][0] = "1"
    last = rows[-1]
    goal_col = width - 1 if (corridors - 1) % 2 == 0 else 0
    last[goal_col] = "a"
    rows.append(list("#" * width))
    rows[-1][width // 2] = "2"
    rows.append(list("#" * width))
    rows[-1][width // 2] = "b"
    return "\n".join("".join(r) for r in rows)


@pytest.fixture
def game_from():
    """Builds a game from map rows and header lines: game_from(rows, goal_1='0,3', rho=1.0)."""

    def build(map_rows: str, *, header: "dict | None" = None, **options):
        layout = sparsecoord.parse_layout(layout_text(map_rows, **(header or {})), "test.txt")
        return sparsecoord.make_game(layout, **options)

    return build


@pytest.fixture
def fresh_plugins(monkeypatch):
    """A new plugin manager for the test (entry points found again), discarded afterwards."""
    for name in ("_manager", "_registry"):
        monkeypatch.setattr(plugins, name, None)
    monkeypatch.setattr(plugins, "_distributions", {})
    monkeypatch.setattr(plugins, "_failures", [])
    monkeypatch.setattr(plugins, "_disabled", [])
    monkeypatch.setattr(plugins, "_reported", set())
    yield
    for name in ("_manager", "_registry"):
        setattr(plugins, name, None)


EXAMPLE_PLUGIN = Path(__file__).resolve().parents[1] / "examples" / "sparsecoord-example-plugin"


@pytest.fixture(scope="session")
def installed_example(tmp_path_factory):
    """The example plugin package, built and installed with pip (into a directory of its own,
    once per session), as a user would install it."""
    target = tmp_path_factory.mktemp("site")
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--target", str(target),
                    str(EXAMPLE_PLUGIN)], check=True)
    return target


@pytest.fixture
def with_example(installed_example, monkeypatch, fresh_plugins):
    """The installed example plugin on sys.path, with plugins found again for the test."""
    monkeypatch.syspath_prepend(str(installed_example))


def default_sigint():
    """A shell running us in the background ignores SIGINT, and children inherit that; a
    terminal's Ctrl-C reaches a foreground job with the default disposition, so restore it."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
