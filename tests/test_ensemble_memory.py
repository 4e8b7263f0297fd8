"""keep="statistics" reduces each run while it integrates: its output memory does not grow with
the duration (measured as the peak resident size, VmHWM, of a fresh process)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

_PROBE = """
import sys
sys.path.insert(0, {tests!r})
from ensemble_helpers import moored_hull6
import fost
body = moored_hull6()
def peak(duration):
    fost.simulate_many(body, fost.Jonswap(3.0, 9.0, seed=1), duration, 0.05, keep={keep!r},
                       radiation="state_space", progress=False, workers=1)
    # VmHWM (KiB), the peak of this process's own memory map: ru_maxrss would start from the
    # parent's resident size, which a fork passes on.
    with open("/proc/self/status") as f:
        return next(int(l.split()[1]) for l in f if l.startswith("VmHWM:"))
peak(50.0)  # one-time costs first: imports, the system's preparation
short = peak(500.0)
print(peak(3500.0) - short)
"""


def _growth(keep: str) -> int:
    """Growth (KiB) of the peak RSS from a 500 s to a 3500 s run, output every step."""
    code = _PROBE.format(tests=str(Path(__file__).parent), keep=keep)
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    )
    return int(out.stdout.split()[-1])


@pytest.mark.resources
@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs Linux /proc")
def test_statistics_memory_does_not_grow_like_the_series():
    # 60000 more samples of y, v, a and 9 force components of 6 DOFs and the lines' columns:
    # about 29 MB of peak growth measured (37 MB while the runs copied their line columns into
    # the order of the moorings even when they were in it). A statistics run of a spectral sea
    # streams its forcing (tests/test_ensemble_stream.py).
    series, stats = _growth("series"), _growth("statistics")
    assert series > 20_000, series
    assert stats < 0.6 * series, (stats, series)
