"""Ctrl-C stops a long run cleanly: the Rust loop polls Python's signal handler, and with a
progress callback (the run then on a worker thread) the waiting Python thread does."""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

SCRIPT = r"""
import sys, time
sys.path.insert(0, {tests!r})
import numpy as np, fost
from closed_form import hull6, kernel
hd, terms = hull6()
body = fost.Body(hd, kernel=kernel(terms, 6, np.arange(0, 60.0001, 0.05)),
                 moorings=[fost.MooringStiffness(np.diag([2e5, 2e5, 0, 0, 0, 3e7]))])
body.prepare(0.05)
print("ready", flush=True)
t0 = time.perf_counter()
try:
    fost.simulate(body, None, 3.6e6, 0.05, output_dt=100.0{progress})  # 1000 hours
except KeyboardInterrupt:
    print(f"interrupted after {{time.perf_counter() - t0:.2f}} s", flush=True)
"""


@pytest.mark.resources
@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
@pytest.mark.parametrize(
    "progress", ["", ", on_progress=lambda d, t: None"], ids=["plain", "progress"]
)
def test_ctrl_c_interrupts_a_run(sigint_handled, progress):
    code = SCRIPT.format(tests=str(Path(__file__).parent), progress=progress)
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "ready"
        time.sleep(0.5)
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=60)
        assert proc.returncode == 0
        assert out.startswith("interrupted after")
    finally:  # never leave the 1000-hour run behind, whatever failed above
        if proc.poll() is None:
            proc.kill()
            proc.wait()


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_signal_tests_skip_when_sigint_is_ignored():
    """Under nohup (SIGINT ignored) the Ctrl-C tests skip instead of failing or hanging."""
    code = textwrap.dedent(f"""
        import signal, sys
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        import pytest
        sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", "-k", "ctrl_c_interrupts",
                              {str(Path(__file__))!r}]))
    """)
    r = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=False
    )
    assert r.returncode == 0, r.stdout + r.stderr
    assert "2 skipped" in r.stdout
