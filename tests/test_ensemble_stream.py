"""Spectral seas are streamed: a run synthesises its forcing a time chunk at a time as it reads
it, so its peak memory does not grow with the duration beyond the components (K grows with the
duration: dw = 2 pi / (N h)), and it gives the statistics of the run on the full tables."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from ensemble_helpers import STATS, moored_hull6

import fost
import fost.ensemble as ens

_PROBE = """
import sys
sys.path.insert(0, {tests!r})
import numpy as np
from ensemble_helpers import moored_hull6
import fost
import fost.ensemble as ens
if {table!r}:
    # The table path: the whole realisation on the dt/2 grid, made before the run.
    def tables(body, wave, n, n_samples, h, ramp, so=None):
        real = wave.realise(body, n_samples=n_samples, h=h)
        return (real.force, real.elevation, real.mean_force, 20.0 if ramp is None else ramp,
                None, None)
    ens._forcing = tables
body = moored_hull6()
def peak(duration):
    fost.simulate_many(body, fost.Jonswap(3.0, 9.0, seed=1), duration, 0.05, keep="statistics",
                       output_dt=1.0, radiation="state_space", progress=False, workers=1)
    # VmHWM (KiB): the peak of this process's own memory map.
    with open("/proc/self/status") as f:
        return next(int(l.split()[1]) for l in f if l.startswith("VmHWM:"))
peak(50.0)  # one-time costs first: imports, the system's preparation
short = peak(3600.0)
print(peak(4 * 3600.0) - short)
"""


def _growth(table: bool) -> int:
    """Growth (KiB) of the peak RSS from a 1-hour to a 4-hour statistics run."""
    code = _PROBE.format(tests=str(Path(__file__).parent), table=table)
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    )
    return int(out.stdout.split()[-1])


@pytest.mark.resources
@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs Linux /proc")
def test_streamed_run_memory_does_not_grow_with_the_duration():
    # 3 more hours of realisation on the dt/2 grid (elevation and 6 forces, 432000 rows) are
    # 24 MB (50 MB measured with the synthesis' temporaries); streamed, what grows is O(K):
    # the 21900 more components' transfer functions (2.5 MB as complex K x 7), their products
    # held by the synthesis (1.4 MB for 4 active channels), the chunk (which follows the arc
    # up to a 65536-point transform) and the sea's set-up arrays in Python (5.4 MB measured in
    # all).
    table, streamed = _growth(True), _growth(False)
    assert table > 30_000, table
    assert streamed < 8_000, (streamed, table)


def test_streamed_statistics_equal_the_tables():
    body = moored_hull6()
    wave = fost.Jonswap(3.0, 9.0, seed=5)
    kw = {
        "keep": "statistics",
        "start": 20.0,
        "radiation": "convolution",
        "progress": False,
        "output_dt": 0.1,
    }
    streamed = fost.simulate_many(body, [wave], 600.0, 0.05, **kw)
    original = ens._forcing

    def tables(body, wave, n, n_samples, h, ramp, so=None):
        real = wave.realise(body, n_samples=n_samples, h=h)
        return (
            real.force,
            real.elevation,
            real.mean_force,
            20.0 if ramp is None else ramp,
            None,
            None,
        )

    try:
        ens._forcing = tables
        table = fost.simulate_many(body, [wave], 600.0, 0.05, **kw)
    finally:
        ens._forcing = original
    for prefix in ("", "tension_", "elevation_"):
        # Relative to the largest value of the group (the DOFs a head sea does not excite are
        # rounding noise); tz where the channel moves.
        scale = (
            np.abs(table[f"{prefix}max"].values).max() + np.abs(table[f"{prefix}min"].values).max()
        )
        moving = table[f"{prefix}std"].values > 1e-6 * table[f"{prefix}std"].values.max()
        for name in STATS:
            a, b = streamed[prefix + name].values, table[prefix + name].values
            if name == "tz":
                a, b, ref = a[moving], b[moving], np.abs(b[moving])
            else:
                ref = scale
            assert np.all(np.abs(a - b) <= 1e-10 * ref), prefix + name
    # Not a comparison of zeros: the hull moved, the lines pulled, the sea is there.
    assert (table["std"].values[0, :3] > 1e-3).any()
    assert (table["tension_std"].values > 1.0).all()
    assert table["elevation_std"].values[0] > 0.5
