"""What a run's set-up keeps for the next run (spectra, transfers, diagnoses) stays right.

``fost.simulate`` keeps the spectrum and cut-off variances of a sea state on its FFT grid
(``fost.waves._SPECTRUM_MEMO``), a body's sea transfer [1, X(w)] (``fost.waves._TRANSFER``) and
the static-stability diagnosis with the prepared system (``_Prepared.memo``). These tests
check that a kept value equals the one worked out afresh (bit for bit), that another sea or a
body attribute set after a run gives the new answer, and that the checks still fire on every
run; and that the memory check reads ``/proc`` as it did.
"""

from __future__ import annotations

import dataclasses
import warnings
from pathlib import Path

import numpy as np
import pytest
from closed_form import hull6, kernel, state_space
from ensemble_helpers import moored_hull6

import fost
from fost import _memory
from fost import waves as fw

DT = 0.1


def _run(body, wave, duration=40.0, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", fost.ValidityWarning)
        return fost.simulate(body, wave, duration, DT, radiation="state_space", **kw)


def _forget():
    fw._SPECTRUM_MEMO.clear()
    fw._TRANSFER.clear()


def _same(a: fost.Result, b: fost.Result) -> None:
    assert np.array_equal(a.motion, b.motion)
    assert np.array_equal(a.wave_elevation, b.wave_elevation)
    for k in a.forces:
        assert np.array_equal(a.forces[k], b.forces[k]), k


def test_kept_sea_gives_the_fresh_run_bit_for_bit():
    body = moored_hull6()
    wave = fost.Jonswap(2.0, 7.0, seed=3)
    _forget()
    fresh = _run(body, wave)
    again = _run(body, wave)  # spectrum, variances and transfer kept from the first run
    _same(fresh, again)
    # another seed of the same sea state shares the spectrum, not the phases
    other = _run(body, fost.Jonswap(2.0, 7.0, seed=4))
    _forget()
    _same(other, _run(body, fost.Jonswap(2.0, 7.0, seed=4)))
    assert not np.array_equal(other.wave_elevation, fresh.wave_elevation)


def test_kept_spectrum_follows_the_sea_state_and_grid():
    body = moored_hull6()
    n, h = 801, DT / 2
    _forget()
    for wave in (
        fost.Jonswap(2.0, 7.0),
        fost.Jonswap(3.0, 7.0),  # another Hs: another spectrum
        fost.Jonswap(2.0, 7.0, gamma=1.0),
        fost.PiersonMoskowitz(2.0, 7.0),
        fost.Jonswap(2.0, 7.0, omega_max=3.0),
    ):
        for samples in (n, 2 * n):  # another FFT grid
            s, dw, _, k0, _, tr, _ = wave.sea(body, n_samples=samples, h=h, mean=False)
            w = (k0 + np.arange(s.size)) * dw
            assert np.array_equal(s, wave.density(w))  # the density itself, exactly
            assert np.array_equal(tr[:, 1:], body.excitation_at(w, wave.heading))
            assert np.array_equal(tr[:, 0], np.ones(w.size))
    # a heading: the transfer's, not the spectrum's (data at two headings)
    hd, _ = hull6()
    x = hd.excitation
    hd2 = dataclasses.replace(
        hd, headings=np.array([0.0, 1.0]), excitation=np.concatenate([x, 0.5 * x], axis=1)
    )
    two = fost.Body(hd2, moorings=[fost.MooringStiffness(np.diag([2e5, 2e5, 0, 0, 0, 3e7]))])
    s0, dw, *_, tr0, _ = fost.Jonswap(2.0, 7.0).sea(two, n_samples=n, h=h, mean=False)
    s1, *_, tr1, _ = fost.Jonswap(2.0, 7.0, heading=0.5).sea(two, n_samples=n, h=h, mean=False)
    assert np.array_equal(s0, s1) and not np.array_equal(tr0, tr1)
    assert np.array_equal(tr1[:, 1:], two.excitation_at((np.arange(s1.size) + 1) * dw, 0.5))
    assert not tr1.flags.writeable  # kept: read-only, so an edit cannot leave it stale


def test_user_spectrum_edited_in_place_is_not_read_from_the_kept_one():
    body = moored_hull6()
    om = np.linspace(0.2, 3.0, 50)
    wave = fost.WaveSpectrum(om, np.exp(-((om - 0.9) ** 2) / 0.02))
    first = wave.sea(body, n_samples=801, h=DT / 2, mean=False)[0]
    assert wave.values is not None
    if wave.values.flags.writeable:
        wave.values[:] *= 2.0
        second = wave.sea(body, n_samples=801, h=DT / 2, mean=False)[0]
        assert np.allclose(second, 2.0 * first, rtol=1e-15, atol=0)
    # the spectrum handed back is the caller's own (an edit does not reach the kept one)
    first[:] = -1.0
    third = fost.WaveSpectrum(om, np.exp(-((om - 0.9) ** 2) / 0.02)).sea(
        body, n_samples=801, h=DT / 2, mean=False
    )[0]
    assert (third >= 0).all()


def test_cut_off_warned_on_every_run_and_mean_drift_unchanged():
    body = moored_hull6()
    wave = fost.Jonswap(2.0, 7.0, omega_max=0.5)
    _forget()
    for _ in range(3):  # the kept variances warn as the first run did
        with pytest.warns(UserWarning, match=r"Jonswap: the synthesised band .* holds"):
            fost.simulate(body, wave, 20.0, DT)
    # a band that holds the sea: no warning from the kept variances either
    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)
        warnings.simplefilter("ignore", fost.ValidityWarning)
        for _ in range(2):
            fost.simulate(body, fost.Jonswap(2.0, 7.0), 20.0, DT)
    # sea(mean=True) still gives the mean drift force, 2 sum S D dw (Faltinsen 1990, eq. 5.43)
    hd, _ = hull6()
    d = np.zeros((hd.omega.size, 1, 6))
    d[:, 0, 0] = 1e3 * hd.omega**2  # a surge drift coefficient D(w) (N/m^2)
    drifting = fost.Body(
        dataclasses.replace(hd, drift=d),
        moorings=[fost.MooringStiffness(np.diag([2e5, 2e5, 0, 0, 0, 3e7]))],
        drift="file",
    )
    for _ in range(2):  # the second from the kept spectrum
        s, dw, _, k0, _, _, mean = fost.Jonswap(1.0, 8.0).sea(drifting, n_samples=4001, h=0.05)
        w = (k0 + np.arange(s.size)) * dw
        om = hd.omega
        a2 = 2 * s * dw * ((w >= om[0]) & (w <= om[-1]))
        assert mean[0] == np.sum(a2 * np.interp(w, om, d[:, 0, 0])) and mean[0] > 0
        assert np.array_equal(mean[1:], np.zeros(5))


def _unstable_stiffness(hd) -> np.ndarray:
    c = hd.hydrostatics if hd.hydrostatics is not None else np.zeros((6, 6))
    soft = np.zeros((6, 6))
    soft[4, 4] = -3.0 * max(c[4, 4], 1e6)  # a negative pitch restoring (negative GM)
    return soft


def _instability_warnings(body) -> list[str]:
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        try:
            fost.simulate(body, None, 20.0, DT, radiation="state_space")
        except fost.NumericalError:
            pass
    return [str(w.message) for w in rec if "statically unstable" in str(w.message)]


def test_instability_follows_the_body_attributes_set_after_a_run():
    hd, terms = hull6()
    body = fost.Body(
        hd,
        kernel=kernel(terms, 6, np.arange(0, 60.0001, 0.05)),
        state_space=state_space(terms, 6),
        moorings=[fost.MooringStiffness(np.diag([2e5, 2e5, 0, 0, 0, 3e7]))],
    )
    assert not _instability_warnings(body)
    assert not _instability_warnings(body)  # kept with the prepared system: still stable
    body.extra_stiffness = _unstable_stiffness(hd)  # set after the runs
    first = _instability_warnings(body)
    assert len(first) == 1 and "mostly Pitch" in first[0]
    assert _instability_warnings(body) == first  # the kept diagnosis warns again
    body.extra_stiffness = np.zeros((6, 6))  # stable again
    assert not _instability_warnings(body)
    # the kept answer is the one worked out afresh
    body.extra_stiffness = _unstable_stiffness(hd)
    prep = body.prepare(DT, radiation="state_space")
    kept = fost.validity.instability(body, "modal", prep.coordinate_names, prep.memo)
    assert kept == fost.validity.instability(body, "modal", prep.coordinate_names)
    assert kept is not None and kept in prep.memo.values()


def test_caches_leave_the_body_state_alone():
    """The kept values live outside the body's attributes (its fingerprint and pickles)."""
    body = moored_hull6()
    before = set(vars(body))
    _run(body, fost.Jonswap(2.0, 7.0, seed=1))
    assert set(vars(body)) == before
    assert body in fw._TRANSFER  # held weakly, keyed by the body
    del body
    import gc

    gc.collect()
    assert all(isinstance(b, fost.Body) for b in fw._TRANSFER)


def _old_meminfo(text: str) -> dict[str, int]:
    """/proc/meminfo parsed as the module did before it read the file with os.read."""
    out: dict[str, int] = {}
    for line in text.splitlines():
        key, _, rest = line.partition(":")
        parts = rest.split()
        if parts and parts[0].isdigit():
            out[key] = int(parts[0]) * 1024
    return out


MEMINFO = (
    "MemTotal:       24683536 kB\nMemFree:        18528496 kB\n"
    "MemAvailable:   2048 kB\nSwapCached:            0 kB\nSwapTotal:       1000 kB\n"
    "SwapFree:        1000 kB\nHugePages_Total:       0\n"
)


def test_memory_read_as_before(monkeypatch):
    import resource

    files = {"/proc/meminfo": MEMINFO.encode()}
    monkeypatch.setattr(_memory, "_read", files.get)
    free = (resource.RLIM_INFINITY, resource.RLIM_INFINITY)
    monkeypatch.setattr(_memory.resource, "getrlimit", lambda _: free)  # no address-space cap
    old = _old_meminfo(MEMINFO)
    assert _memory._meminfo() == {k: old[k] for k in ("MemAvailable", "SwapFree")}
    assert _memory._meminfo(("MemTotal", "HugePages_Total", "Nope")) == {
        "MemTotal": old["MemTotal"],
        "HugePages_Total": 0,
    }
    # available: MemAvailable + SwapFree = 3048 kB, and the cgroup's memory.max - current
    assert _memory.available_bytes() == 3048 * 1024
    files["/sys/fs/cgroup/memory.max"] = b"1000000\n"
    files["/sys/fs/cgroup/memory.current"] = b"400000\n"
    assert _memory.available_bytes() == 600000
    files["/sys/fs/cgroup/memory.max"] = b"max\n"
    files["/sys/fs/cgroup/memory.current"] = b"garbage"
    assert _memory._cgroup_left() is None
    files["/sys/fs/cgroup/memory.max"] = b"1000000\n"
    assert _memory._cgroup_left() is None  # an unreadable current: unknown, as before
    del files["/sys/fs/cgroup/memory.max"], files["/sys/fs/cgroup/memory.current"]
    # the refusal, worded as before
    with pytest.raises(
        fost.OutOfMemoryError,
        match=r"simulate: the output series of 1 run\(s\) x 4e\+04 samples x 6 "
        r"coordinates needs 25.6 MiB, but only 2.98 MiB can be allocated here; store "
        r"fewer samples \(output_dt\)",
    ):
        fost.simulate(moored_hull6(), None, 2000.0, 0.05)
    files.clear()  # nothing known: nothing refused here
    assert _memory.available_bytes() is None


@pytest.mark.skipif(not Path("/proc/meminfo").exists(), reason="Linux /proc only")
def test_real_proc_files_parse_as_before():
    text = Path("/proc/meminfo").read_text()
    old = _old_meminfo(text)
    new = _memory._meminfo(tuple(old))
    # the live file changes between reads: the same fields, values of the same size
    assert set(new) == set(old)
    assert _memory._read("/nonexistent/file") is None
    status = Path("/proc/self/status").read_text()
    vm = next(int(ln.split()[1]) * 1024 for ln in status.splitlines() if ln.startswith("VmSize:"))
    assert abs(_memory._vm_size() - vm) < 2**30
