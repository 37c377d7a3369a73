"""C++ step APIs against each other: agent-steps per second of `Game::step` in a C++ loop (on one
game, and on as many games stepped in turn as the VectorGame has environments) and of
`VectorGame::step` at several numbers of environments, measured in the same process by a small
C++ driver (benchmarks/step_rates/main.cpp) that this script builds against the installed core,
as examples/cpp-consumer is built (docs/cpp.md).

    python benchmarks/bench_step_cpp.py [--games ISR,TTG,CMU] [--rho 0.8] [--envs 1,16,256,4096]
                                        [--seconds 0.3] [--rounds 3]

Both loops draw fresh uniformly random actions from the same stream (the same cost per
agent-step for both) and count the acting agents in an untimed replay; the times are processor
time, and each rate is the best of ``--rounds`` rounds in which the APIs take turns, so a busy
machine slows them alike. Prints a Markdown table with each rate's ratio to the one-game
`Game::step` loop, and VectorGame's to `Game::step` on as many games (the same work, the
per-environment state switching included).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Dict, List, Tuple

DRIVER = Path(__file__).resolve().parent / "step_rates"


def _run(*args: str) -> str:
    out = subprocess.run(list(args), capture_output=True, text=True,
                         env={**os.environ, "SKBUILD_EDITABLE_VERBOSE": "0"})
    if out.returncode != 0:
        raise SystemExit(f"{' '.join(args)} failed:\n{out.stdout}{out.stderr}")
    return out.stdout.strip().splitlines()[-1] if out.stdout.strip() else ""


def build(build_dir: Path) -> Path:
    """Configures and builds the driver (Release) against this Python's sparsecoord."""
    beside_python = Path(sys.executable).parent / "cmake"
    cmake = str(beside_python) if beside_python.exists() else shutil.which("cmake")
    if not cmake:
        raise SystemExit("cmake is needed (the test extra installs it)")
    cmake_dir = _run(sys.executable, "-m", "sparsecoord", "config", "--cmake-dir")
    eigen = _run(sys.executable, "-m", "cmeel", "cmake")
    _run(cmake, "-S", str(DRIVER), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
         f"-Dsparsecoord_DIR={cmake_dir}", f"-DCMAKE_PREFIX_PATH={eigen}")
    _run(cmake, "--build", str(build_dir), "-j", "2")
    return build_dir / "step_rates"


def rates(driver: Path, layout: Path, rho: float, envs: List[int], seconds: float,
          rounds: int) -> List[Tuple[str, int, float, float]]:
    """(api, envs, env-steps/s, agent-steps/s) per line of the driver's output."""
    out = subprocess.run([str(driver), str(layout), str(rho), str(seconds), str(rounds), *map(str, envs)],
                         capture_output=True, text=True, check=True).stdout
    rows = []
    for line in out.strip().splitlines():
        api, n, env_steps, agent_steps = line.split()
        rows.append((api, int(n), float(env_steps), float(agent_steps)))
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--games", default="ISR,TTG,CMU")
    parser.add_argument("--rho", type=float, default=0.8)
    parser.add_argument("--envs", default="1,16,256,4096", help="numbers of environments, comma-separated")
    parser.add_argument("--seconds", type=float, default=0.3, help="measuring time per rate and round")
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    layouts = Path(_run(sys.executable, "-m", "sparsecoord", "config", "--layouts-dir"))
    envs = [int(n) for n in args.envs.split(",")]
    with tempfile.TemporaryDirectory() as tmp:
        driver = build(Path(tmp) / "build")
        table: Dict[str, List[Tuple[str, int, float, float]]] = {
            name: rates(driver, layouts / f"{name}.txt", args.rho, envs, args.seconds, args.rounds)
            for name in args.games.split(",")}
    print(f"rho {args.rho}: agent-steps per second (processor time), C++\n")
    print("| game | API | envs | env-steps/s | agent-steps/s | x one `Game::step` loop | x `Game::step` on as many games |")
    print("|---|---|---:|---:|---:|---:|---:|")
    labels = {"game": "`Game::step`, one game", "games": "`Game::step`, games in turn", "vector": "`VectorGame::step`"}
    for name, rows in table.items():
        base = rows[0][3]
        same = {n: agent_steps for api, n, _, agent_steps in rows if api == "games"}
        for api, n, env_steps, agent_steps in rows:
            versus = f"{agent_steps / same[n]:.2f}" if api == "vector" else ""
            print(f"| {name} | {labels[api]} | {n:,} | {env_steps:,.0f} | {agent_steps:,.0f} | {agent_steps / base:.2f} "
                  f"| {versus} |")

if __name__ == "__main__":
    main()
