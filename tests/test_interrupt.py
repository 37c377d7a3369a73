"""Long core loops run without the GIL but still stop on Ctrl-C."""

import signal
import subprocess
import sys
import time

import pytest

from conftest import default_sigint

TRAINING = """
import sys, sparsecoord
print("started", flush=True)
try:
    sparsecoord.train({learner!r}, {game!r}, episodes={episodes}, eval_episodes=0)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(3)
"""


@pytest.mark.parametrize("learner, game, episodes, within", [
    ("ddl", "CMU", 10_000_000, 10.0),  # learning
    # MTGA's one-step state distances: about 10 s for the 4,264 states of this map, checked per state
    ("mtga", "rooms-70x70-a2-s0", 0, 5.0),
])
def test_ctrl_c_interrupts_a_training_run_promptly(learner, game, episodes, within):
    script = TRAINING.format(learner=learner, game=game, episodes=episodes)
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, preexec_fn=default_sigint)
    assert proc.stdout.readline().strip() == "started"
    time.sleep(2.0)
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 3, err
    assert "interrupted" in out
    assert time.monotonic() - sent < within
