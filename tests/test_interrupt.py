"""Long core loops run without the GIL but still stop on Ctrl-C."""

import signal
import subprocess
import sys
import time

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import default_sigint

TRAINING = """
import sys, sparsecoord
from sparsecoord.watch import watching

def seen(snapshot):  # each phase the core reports, once: the run is inside that loop now
    if snapshot.phase != seen.last:
        seen.last = snapshot.phase
        print("in the core:", snapshot.phase, flush=True)

seen.last = "idle"
print("started", flush=True)
try:
    with watching(seen, 0.05):
        sparsecoord.train({learner!r}, {game!r}, episodes={episodes}, eval_episodes=0, **{params!r})
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(3)
"""


@pytest.mark.parametrize("learner, game, episodes, params, phase, within", [
    ("ddl", "CMU", 10_000_000, {}, "learning", 10.0),
    # MTGA's fixed-point state distances: over a minute for the two agents of this map, checked per sweep
    ("mtga", "rooms-30x30-a2-s0", 0, {"distance": "fixed_point"}, "identification", 5.0),
])
def test_ctrl_c_interrupts_a_training_run_promptly(learner, game, episodes, params, phase, within):
    script = TRAINING.format(learner=learner, game=game, episodes=episodes, params=params)
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, preexec_fn=default_sigint)
    assert proc.stdout.readline().strip() == "started"
    while proc.stdout.readline().strip() != f"in the core: {phase}":  # the core's own progress, not a sleep
        assert proc.poll() is None, proc.stderr.read()
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 3, err
    assert "interrupted" in out
    assert time.monotonic() - sent < within


SET_UP = """
import sys, sparsecoord
print("started", flush=True)
try:
    sparsecoord.train({learner!r}, sparsecoord.make_game({game!r}, rho=0.8), episodes=1, eval_episodes=0, **{params!r})
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(3)
"""


@pytest.fixture(scope="module")
def snake_file(tmp_path_factory):
    """A corridor 62,500 cells long: value iteration at gamma 0.9999 takes about 8 s on it
    (20,000 cells took only 1.4 s once it recomputed only what changed: a Ctrl-C after 1.5 s
    could come after the phase)."""
    from conftest import layout_text, snake_rows

    path = tmp_path_factory.mktemp("snake") / "snake.txt"
    path.write_text(layout_text(snake_rows(250, 250)))
    return str(path)


@given(phase=st.sampled_from(["value iteration", "solo Q-learning"]), delay=st.sampled_from([0.5, 1.5]))
@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
def test_ctrl_c_stops_every_set_up_phase_promptly(snake_file, phase, delay):
    learner, game, params = (("iql", snake_file, {"gamma": 0.9999}) if phase == "value iteration" else
                             ("cq", "CMU", {"knowledge": "solo_q_learning", "solo_episodes": 10**9}))
    script = SET_UP.format(learner=learner, game=game, params=params)
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, preexec_fn=default_sigint)
    assert proc.stdout.readline().strip() == "started"
    time.sleep(delay)
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 3, err
    assert "interrupted" in out
    assert time.monotonic() - sent < 5.0  # a liveness bound: the phase itself lasts about 20 s or for ever
