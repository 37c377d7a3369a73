"""Long core loops run without the GIL but still stop on Ctrl-C."""

import signal
import subprocess
import sys
import time

from conftest import default_sigint

LONG_RUN = """
import sys, sparsecoord
print("started", flush=True)
try:
    sparsecoord.train("ddl", "CMU", episodes=10_000_000, eval_episodes=0)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(3)
"""


def test_ctrl_c_interrupts_a_training_run_promptly():
    proc = subprocess.Popen([sys.executable, "-c", LONG_RUN], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, preexec_fn=default_sigint)
    assert proc.stdout.readline().strip() == "started"
    time.sleep(1.0)
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 3, err
    assert "interrupted" in out
    assert time.monotonic() - sent < 10
