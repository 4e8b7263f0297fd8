"""Second-order drift in the time domain: mean, Newman and full-QTF slow drift, against exact
answers (double sums, spectral integrals, a 1-DOF oscillator's steady state)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy import integrate

import fost
from fost import _core

# These tests check the drift force itself on coarse steps and damped toy bodies: the run's
# advice that dt is coarse for the wave band and that a file's drift assumes the BEM run's
# motions (both tested where they are raised) is expected here, not a failure.
pytestmark = [
    pytest.mark.filterwarnings(r"ignore:dt = .* is coarse for the wave:UserWarning"),
    pytest.mark.filterwarnings(r"ignore:drift. the data hold no Kochin functions:UserWarning"),
]


def _newman_q(d):
    return 0.5 * (d[:, None] + d[None, :])


def _double_sum(c, w, q, t):
    """Re sum_i sum_j c_i conj(c_j) Q_ij e^{i (w_i - w_j) t} (one DOF)."""
    p = c[:, None] * np.conj(c)[None, :] * q
    e = np.exp(1j * np.subtract.outer(w, w)[None] * t[:, None, None])
    return np.real((p[None] * e).sum(axis=(1, 2)))


def _jonswap_components(n_fft, h, hs=2.0, tp=7.0, seed=0, wmax=None):
    dw = 2 * np.pi / (n_fft * h)
    wmax = 6 * 2 * np.pi / tp if wmax is None else wmax
    w = np.arange(1, int(wmax / dw) + 1) * dw
    s = fost.Jonswap(hs, tp).density(w)
    return w, s, dw, _core.random_components(s, dw, seed)


def test_streamed_drift_equals_the_direct_double_sum():
    """Newman and full QTF through the binding: equal to the double sum over pairs to 1e-12."""
    n_fft, h = 600, 0.5
    w, _, dw, c = _jonswap_components(n_fft, h, tp=8.0, wmax=1.6)
    d = 1e4 * np.sin(3 * w) - 2e3
    t = np.arange(300) * h
    newman = _core.DriftForce.newman(c, 1, np.ascontiguousarray(d[:, None]), n_fft, chunk=64)
    want = _double_sum(c, w, _newman_q(d), t)
    assert np.abs(newman.fill(0, 300)[:, 0] - want).max() < 1e-12 * np.abs(want).max()
    # A Hermitian QTF steep away from the diagonal, on its own coarser grid.
    qw = np.linspace(0.3, 1.5, 13)
    qg = (
        np.add.outer(qw, qw) * (1 + 2 * np.cos(6 * np.subtract.outer(qw, qw)))
        + 0.5j * np.subtract.outer(qw, qw)
    ) * 1e3
    full = _core.DriftForce.qtf(
        c, 1, dw, qw, np.ascontiguousarray(qg[:, :, None]), w.size, n_fft, chunk=50
    )
    # The pair values by bilinear interpolation in (w_i, w_j), zero outside the grid.
    from scipy.interpolate import RegularGridInterpolator

    f = RegularGridInterpolator((qw, qw), qg, bounds_error=False, fill_value=0.0)
    wi, wj = np.meshgrid(w, w, indexing="ij")
    qp = f(np.stack([wi.ravel(), wj.ravel()], axis=1)).reshape(w.size, w.size)
    want = _double_sum(c, w, qp, t)
    assert np.abs(full.fill(0, 300)[:, 0] - want).max() < 1e-12 * np.abs(want).max()


def test_mean_and_spectrum_of_the_newman_force_over_seeds():
    """The mean over one period is sum |c_k|^2 D_k = 2 int S D dw; the spectrum of the force
    over seeds is 8 int S(w) S(w + mu) T(w, w + mu)^2 dw (one-sided), T = (D(w) + D(w+mu))/2."""
    n_fft, h = 8192, 0.5
    w, s, dw, _ = _jonswap_components(n_fft, h)
    d = 2e4 * (1 + w) * np.tanh(4 * w)
    dfun = lambda x: 2e4 * (1 + x) * np.tanh(4 * x)  # noqa: E731
    sfun = fost.Jonswap(2.0, 7.0).density
    mean_exact = integrate.quad(
        lambda x: 2 * sfun(np.array([x]))[0] * dfun(x),
        1e-4,
        w[-1],
        points=[2 * np.pi / 7],
        limit=200,
    )[0]
    m_max = 200
    power = np.zeros(m_max)
    n_seeds = 60
    for seed in range(n_seeds):
        c = _core.random_components(s, dw, seed)
        f = _core.DriftForce.newman(c, 1, np.ascontiguousarray(d[:, None]), n_fft).fill(0, n_fft)[
            :, 0
        ]
        # Exact per realisation: the mean over the period is the diagonal sum.
        assert f.mean() == pytest.approx(np.sum(np.abs(c) ** 2 * d), rel=1e-12)
        spec = np.fft.rfft(f) * 2 / n_fft
        power += np.abs(spec[1 : m_max + 1]) ** 2 / n_seeds
    assert np.sum(2 * s * dw * d) == pytest.approx(mean_exact, rel=2e-3)
    # E|b_m|^2 = 16 dw^2 sum_j S_j S_{j+m} T^2, so S_F(m dw) = E|b_m|^2 / (2 dw).
    m = np.arange(1, m_max + 1)
    expect = np.array(
        [16 * dw**2 * np.sum(s[:-k] * s[k:] * (0.5 * (d[:-k] + d[k:])) ** 2) for k in m]
    )
    # Bands of 20 bins x 60 seeds: |b_m|^2 is near-exponential, so 1/sqrt(1200) ~ 3 % each.
    ratio = power.reshape(10, 20).sum(axis=1) / expect.reshape(10, 20).sum(axis=1)
    assert np.abs(ratio - 1).max() < 0.12, ratio
    # The discrete sum is the one-sided spectral integral 8 int S(w) S(w+mu) T^2 dw.
    for k in (5, 60, 150):
        mu = k * dw
        integral = integrate.quad(
            lambda x, mu=mu: (
                8
                * sfun(np.array([x]))[0]
                * sfun(np.array([x + mu]))[0]
                * (0.5 * (dfun(x) + dfun(x + mu))) ** 2
            ),
            1e-4,
            w[-1] - mu,
            points=[2 * np.pi / 7 - mu, 2 * np.pi / 7],
            limit=200,
        )[0]
        assert expect[k - 1] / (2 * dw) == pytest.approx(integral, rel=5e-3)


def _oscillator(drift_scale=1.0, quadratic=None):
    """A soft 1-DOF surge oscillator (T_n = 2 pi / 0.1 s, 10 % damping) with no first-order
    excitation and mean drift D(w) = 5e4 (1 + w) N/m^2, D < 0 below 0.3 rad/s."""
    omega = np.linspace(0.05, 4.0, 200)
    m, k = 1e6, 1e4
    zeta = 0.1
    b = 2 * zeta * np.sqrt(k * m)
    d = drift_scale * 5e4 * (omega - 0.3) * (1 + omega)
    hd = fost.HydroData(
        omega=omega,
        added_mass=np.zeros((omega.size, 1, 1)),
        damping=np.zeros((omega.size, 1, 1)),
        excitation=np.zeros((omega.size, 1, 1), complex),
        hydrostatics=[[k]],
        added_mass_inf=[[0.0]],
        mass=[[m]],
        drift=d[:, None, None],
        dof_names=["surge"],
    )
    body = fost.Body(
        hd, linear_damping=[[b]], quadratic_damping=None if quadratic is None else [[quadratic]]
    )
    return body, m, b, k


@pytest.mark.parametrize("quadratic", [None, 1e-30])
def test_one_dof_slow_drift_response_is_the_steady_state_of_the_synthesised_force(quadratic):
    """The simulated surge (closed-form linear step, and the general RK4 loop) equals the exact
    steady state b_0 / k + Re sum_m b_m H(m dw) e^{i m dw t} of the same force to 1e-6 of its
    range once the start-up has decayed; the force itself is ``Result.forces['drift']``."""
    body, m, b, k = _oscillator(quadratic=quadratic)
    wave = fost.Jonswap(2.0, 7.0, seed=3)
    dt, duration = 0.25, 3600.0
    res = fost.simulate(
        body, wave, duration, dt, radiation="none", second_order="newman", output_dt=1.0
    )
    assert res.attrs["second_order"] == "newman"
    n_samples, h = 2 * int(duration / dt) + 1, dt / 2
    s, dw, seed, k0, n_fft, _, _ = wave.sea(body, n_samples=n_samples, h=h)
    c = _core.random_components(s, dw, seed)
    w = (k0 + np.arange(s.size)) * dw
    d = np.interp(w, body.hydro.omega, body.hydro.drift[:, 0, 0], left=0.0, right=0.0)
    force = _core.DriftForce.newman(c, k0, np.ascontiguousarray(d[:, None]), n_fft)
    f = force.fill(0, n_fft)[:, 0]
    sel = res.time >= 20.0
    assert np.allclose(
        res.forces["drift"][sel, 0],
        f[:: int(2 / dt * 1.0)][: res.time.size][sel],
        rtol=0,
        atol=1e-12 * np.abs(f).max(),
    )
    spec = np.fft.fft(f) / n_fft
    mu = 2 * np.pi * np.fft.fftfreq(n_fft, h)
    x = np.real(np.fft.ifft(spec / (k - m * mu**2 + 1j * b * mu)) * n_fft)
    x_exact = x[:: int(2 / dt * 1.0)][: res.time.size]
    late = res.time >= 2400.0  # the start-up transient decays as e^{-0.01 t}
    err = np.abs(res.motion[late, 0] - x_exact[late]).max()
    assert err < 1e-6 * np.ptp(x_exact[late]), err


@pytest.mark.slow
def test_one_dof_slow_drift_std_equals_the_frequency_domain_value():
    """Over seeds, the surge variance about the mean equals int S_F(mu) |H(mu)|^2 dmu with the
    Newman force spectrum S_F = 8 int S S T^2 dw (stated tolerance: 20 seeds of 1 hour, 10 %;
    the fast variant is the exact steady-state test above, this one checks the spectrum's
    factor end to end)."""
    body, m, b, k = _oscillator()
    dt, duration = 0.5, 3600.0
    sfun = fost.Jonswap(2.0, 7.0).density
    om = body.hydro.omega
    dfun = lambda x: np.interp(x, om, body.hydro.drift[:, 0, 0], left=0.0, right=0.0)  # noqa: E731
    ws = np.linspace(1e-3, 6 * 2 * np.pi / 7, 4000)
    mus = np.linspace(1e-4, 0.6, 1500)
    sf = np.array(
        [
            np.trapezoid(8 * sfun(ws) * sfun(ws + u) * (0.5 * (dfun(ws) + dfun(ws + u))) ** 2, ws)
            for u in mus
        ]
    )
    var_fd = np.trapezoid(sf / np.abs(k - m * mus**2 + 1j * b * mus) ** 2, mus)
    ds = fost.simulate_many(
        body,
        fost.Jonswap(2.0, 7.0),
        duration + 600.0,
        dt,
        seeds=20,
        radiation="none",
        second_order="newman",
        start=600.0,
        output_dt=1.0,
        progress=False,
    )
    var_td = float((ds["std"].values[:, 0] ** 2).mean())
    assert ds.attrs["second_order"] == "newman"
    assert var_td == pytest.approx(var_fd, rel=0.10)
    mean_exact = 2 * np.trapezoid(sfun(ws) * dfun(ws), ws) / k
    assert float(ds["mean"].values[:, 0].mean()) == pytest.approx(mean_exact, rel=0.05)


def test_modes_and_bad_input():
    body, *_ = _oscillator()
    wave = fost.Jonswap(2.0, 7.0, seed=1)
    mean = fost.simulate(body, wave, 200.0, 0.5, radiation="none", second_order="mean")
    none = fost.simulate(body, wave, 200.0, 0.5, radiation="none", second_order=None)
    auto = fost.simulate(body, wave, 200.0, 0.5, radiation="none")
    assert auto.attrs["second_order"] == "newman" and none.attrs["second_order"] == "None"
    assert not none.forces["drift"].any()
    late = mean.time > 20.0
    assert np.ptp(mean.forces["drift"][late, 0]) == 0.0
    assert np.ptp(auto.forces["drift"][late, 0]) > 0.1 * abs(mean.forces["drift"][-1, 0])
    # A regular wave gets the mean drift A^2 D(w) under Newman.
    reg = fost.simulate(body, fost.RegularWave(1.0, 8.0), 100.0, 0.5, radiation="none")
    wr = 2 * np.pi / 8.0
    expect = np.interp(wr, body.hydro.omega, body.hydro.drift[:, 0, 0])
    assert reg.forces["drift"][-1, 0] == pytest.approx(expect, rel=1e-12)
    assert reg.attrs["second_order"] == "mean"
    with pytest.raises(fost.InputError, match="second_order"):
        fost.simulate(body, wave, 10.0, 0.5, second_order="full")
    with pytest.raises(fost.InputError, match="QTF"):
        fost.simulate(body, wave, 10.0, 0.5, radiation="none", second_order="qtf")
    hd = body.hydro.replace(drift=None)
    with pytest.raises(fost.InputError, match="drift"):
        fost.simulate(fost.Body(hd), wave, 10.0, 0.5, radiation="none", second_order="newman")
    # Drift data that miss most of the sea: a warning naming the range; none of it: an error.
    # (The data start at 0.05 rad/s; 1000 s runs have components 0.0063 rad/s apart.)
    with warnings.catch_warnings(record=True) as got:
        warnings.simplefilter("always")
        fost.simulate(body, fost.Jonswap(2.0, 150.0, seed=1), 1000.0, 0.5, radiation="none")
    assert any(
        "outside the drift coefficients' frequencies (0.05..4 rad/s)" in str(w.message) for w in got
    ), [str(w.message) for w in got]
    with warnings.catch_warnings(), pytest.raises(fost.InputError, match="cover none"):
        warnings.simplefilter("ignore")
        fost.simulate(
            body, fost.Jonswap(2.0, 150.0, seed=1, omega_max=0.045), 1000.0, 0.5, radiation="none"
        )


def test_elevation_record_drift_is_the_spectral_sea_drift():
    """A record of one whole period of a spectral sea has the sea's own components, so its
    slow-drift force equals the spectral run's."""
    body, *_ = _oscillator()
    wave = fost.Jonswap(2.0, 7.0, seed=2)
    dt = 0.5
    n_samples, h = 2025, dt / 2  # n_fft = 2025 = 3^4 5^2: the run's grid is one whole period
    s, dw, seed, k0, n_fft, tr, _ = wave.sea(body, n_samples=n_samples, h=h)
    assert n_fft == n_samples
    c = _core.random_components(s, dw, seed)
    eta = _core.ChunkedSea(c, k0, tr, n_fft).fill(0, n_fft)[:, 0]
    t = np.arange(n_fft) * h
    rec = fost.ElevationRecord(t, eta, ends="periodic")  # one period of a fost sea
    duration = (n_fft - 1) // 2 * dt
    a = fost.simulate(body, rec, duration, dt, radiation="none", ramp=0.0, output_dt=dt)
    ref = _core.DriftForce.newman(
        c,
        k0,
        np.ascontiguousarray(
            np.interp(
                (k0 + np.arange(c.size)) * dw,
                body.hydro.omega,
                body.hydro.drift[:, 0, 0],
                left=0,
                right=0,
            )[:, None]
        ),
        n_fft,
    ).fill(0, n_fft)[::2, 0][: a.time.size]
    assert a.attrs["second_order"] == "newman"
    assert np.abs(a.forces["drift"][:, 0] - ref).max() < 1e-9 * np.abs(ref).max()


def _real_qtf(shared_data, tmp_path, qtf_file, folder, stem):
    from test_io_second_order import real_run

    return fost.read_wamit(real_run(shared_data, tmp_path, qtf_file, folder, stem), headings=[0.0])


@pytest.mark.shared_data
@pytest.mark.parametrize(
    "case", [("marin_semi.12d", "OC4_Semi", "marin_semi"), ("oc3_hywind.12d", "OC3_Spar", "spar")]
)
def test_newman_against_the_full_qtf_on_real_files(shared_data, tmp_path, case):
    """JONSWAP Hs 6 m, Tp 10 s on the RAFT QTFs (docs/slow_drift.md reports the numbers): the
    streamed force's mean is sum |c|^2 Q-(w, w) (bilinear) for the QTF and sum |c|^2 D for
    Newman (D the QTF's diagonal); their slow-drift spectra (expected, 8 dw sum S S |T|^2)
    meet as mu -> 0, where Newman's approximation (from the same interpolated diagonal) is
    exact, to 3 %; and the streamed QTF force's
    periodogram over 32 seeds matches the expected spectrum within 15 % (bands of 20 bins, 4 %
    statistical spread each)."""
    hd = _real_qtf(shared_data, tmp_path, *case)
    qw, q = hd.qtf_omega, hd.qtf[:, :, 0]
    n_fft, h = 2048, 1.0
    dw = 2 * np.pi / (n_fft * h)
    w = np.arange(1, int(2.0 / dw) + 1) * dw
    s = fost.Jonswap(6.0, 10.0).density(w)
    from scipy.interpolate import RegularGridInterpolator

    dofs = (0, 2, 4)
    m_max = int(0.3 / dw)
    exp_q = np.zeros((m_max, 3))
    exp_n = np.zeros((m_max, 3))
    for a, i in enumerate(dofs):
        f = RegularGridInterpolator((qw, qw), q[:, :, i], bounds_error=False, fill_value=0.0)
        # D on the components as the QTF synthesis sees it: Q-(w, w), bilinear like the pairs.
        d = f(np.stack([w, w], axis=1)).real
        for m in range(1, m_max + 1):
            t = f(np.stack([w[m:], w[:-m]], axis=1))
            exp_q[m - 1, a] = 8 * dw * np.sum(s[m:] * s[:-m] * np.abs(t) ** 2)
            exp_n[m - 1, a] = 8 * dw * np.sum(s[m:] * s[:-m] * (0.5 * (d[m:] + d[:-m])) ** 2)
    qq = np.ascontiguousarray(q[:, :, list(dofs)])
    dd = np.ascontiguousarray(
        np.stack(
            [np.interp(w, qw, np.real(np.diagonal(q[:, :, i])), left=0.0, right=0.0) for i in dofs],
            axis=1,
        )
    )
    power = np.zeros((m_max, 3))
    n_seeds = 32
    for seed in range(n_seeds):
        c = _core.random_components(s, dw, seed)
        full = _core.DriftForce.qtf(c, 1, dw, qw, qq, m_max, n_fft).fill(0, n_fft)
        newman = _core.DriftForce.newman(c, 1, dd, n_fft).fill(0, n_fft)
        b0 = _core.difference_components(c, 1, dw, qw, qq, 0)[0].real
        np.testing.assert_allclose(full.mean(axis=0), b0, rtol=1e-9)
        np.testing.assert_allclose(newman.mean(axis=0), np.abs(c) ** 2 @ dd, rtol=1e-9)
        spec = np.fft.rfft(full, axis=0)[1 : m_max + 1] * 2 / n_fft
        power += np.abs(spec) ** 2 / n_seeds / (2 * dw)
    band = 20
    nb = m_max // band
    ratio = power[: nb * band].reshape(nb, band, 3).sum(axis=1) / exp_q[: nb * band].reshape(
        nb, band, 3
    ).sum(axis=1)
    assert np.abs(ratio - 1).max() < 0.15, ratio
    # Newman is exact at mu -> 0: the expected spectra meet at the lowest difference (dw =
    # 0.0031 rad/s), except the spar's pitch, whose QTF is steep right off the diagonal (its
    # imaginary part ten times the diagonal one grid step away): a factor 2.7 there already.
    near = [0, 1, 2] if "semi" in case[0] else [0, 1]
    assert np.allclose(exp_n[0, near], exp_q[0, near], rtol=0.03), (exp_n[0], exp_q[0])
    # Their ratio over 0 < mu < 0.3 rad/s, for docs/slow_drift.md.
    print(
        case[0],
        "std ratio Newman / QTF (surge, heave, pitch), mu < 0.1 and < 0.3 rad/s:",
        np.sqrt(exp_n[: int(0.1 / dw)].sum(0) / exp_q[: int(0.1 / dw)].sum(0)).round(3),
        np.sqrt(exp_n.sum(0) / exp_q.sum(0)).round(3),
    )


def _oscillator6(zeta=0.1):
    """The soft surge oscillator of ``_oscillator`` as a 6-DOF body (the other DOFs stiff and
    unforced), its drift in surge only: D(w) = 5e4 (w - 0.3) (1 + w) N/m^2, a quadratic."""
    omega = np.linspace(0.05, 4.0, 200)
    m, k = 1e6, 1e4
    b = 2 * zeta * np.sqrt(k * m)
    drift = np.zeros((omega.size, 1, 6))
    drift[:, 0, 0] = 5e4 * (omega - 0.3) * (1 + omega)
    z6 = np.zeros((omega.size, 6, 6))
    hd = fost.HydroData(
        omega=omega,
        added_mass=z6,
        damping=z6,
        excitation=np.zeros((omega.size, 1, 6), complex),
        hydrostatics=np.diag([k, k, 1e5, 1e7, 1e7, 1e7]),
        added_mass_inf=np.zeros((6, 6)),
        mass=np.diag([m, m, m, 1e8, 1e8, 1e8]),
        drift=drift,
        headings=[0.0],
    )
    return fost.Body(hd, linear_damping=np.diag([b, b, 2e5, 2e7, 2e7, 2e7]), drift="file"), m, b, k


def test_wave_drift_damping_is_aranhas_formula_and_damps_the_slow_surge():
    """Aranha's wave-drift damping B = sum_k a_k^2 (w_k / g) (4 D_k + w_k D'_k), a_k^2 = 2 S dw
    (D quadratic: its derivative on the grid and the linear interpolation of D' are exact),
    equals the formula to 1e-12; the simulated surge equals the exact steady state of the
    Newman force with the damping b + B to 1e-6 of its range; the force is reported apart as
    ``forces["wave_drift_damping"]`` = -B x' (1e-9) and no longer in ``linear_damping``."""
    body, m, b, k = _oscillator6()
    wave = fost.Jonswap(2.0, 7.0, seed=3)
    dt, duration = 0.25, 3600.0
    n_samples, h = 2 * int(duration / dt) + 1, dt / 2
    s, dw, seed, k0, n_fft, _, _ = wave.sea(body, n_samples=n_samples, h=h)
    w = (k0 + np.arange(s.size)) * dw
    om = body.hydro.omega
    inside = (w >= om[0]) & (w <= om[-1])
    d = np.interp(w, om, body.hydro.drift[:, 0, 0], left=0.0, right=0.0)
    dprime = np.where(inside, 5e4 * (2 * w + 0.7), 0.0)
    bwd = float(np.sum(2 * s * dw * (w / 9.81) * (4 * d + w * dprime)))
    got = fost.slow_drift.sea_drift_damping(body, wave, n_samples, h)
    assert got[0, 0] == pytest.approx(bwd, rel=1e-12)
    assert np.count_nonzero(got) == 1  # heading 0: surge against surge only
    assert 1.5 * b < bwd < 2 * b  # a case where it matters: 1.75 times the 10 % damping

    res = fost.simulate(
        body,
        wave,
        duration,
        dt,
        radiation="none",
        second_order="newman",
        output_dt=1.0,
        wave_drift_damping=True,
    )
    assert res.attrs["wave_drift_damping"] == "aranha"
    c = _core.random_components(s, dw, seed)
    f = _core.DriftForce.newman(c, k0, np.ascontiguousarray(d[:, None]), n_fft).fill(0, n_fft)[:, 0]
    spec = np.fft.fft(f) / n_fft
    mu = 2 * np.pi * np.fft.fftfreq(n_fft, h)
    x = np.real(np.fft.ifft(spec / (k - m * mu**2 + 1j * (b + bwd) * mu)) * n_fft)
    x_exact = x[:: int(2 / dt * 1.0)][: res.time.size]
    late = res.time >= 2400.0  # the start-up transient decays as e^{-0.0275 t}
    err = np.abs(res.motion[late, 0] - x_exact[late]).max()
    assert err < 1e-6 * np.ptp(x_exact[late]), err
    fwd = res.forces["wave_drift_damping"][:, 0]
    assert np.allclose(fwd, -bwd * res.velocity[:, 0], rtol=0, atol=1e-9 * np.abs(fwd).max())
    assert np.allclose(res.forces["linear_damping"][:, 0], -b * res.velocity[:, 0], rtol=1e-9)
    # Without it the slow surge is larger (10 % damping alone).
    plain = fost.simulate(
        body, wave, duration, dt, radiation="none", second_order="newman", output_dt=1.0
    )
    assert plain.attrs["wave_drift_damping"] == "none"
    assert "wave_drift_damping" not in plain.forces
    assert plain.motion[late, 0].std() > 1.1 * res.motion[late, 0].std()


def test_wave_drift_damping_bad_input():
    body, *_ = _oscillator6()
    wave = fost.Jonswap(2.0, 7.0, seed=1)
    with pytest.raises(fost.InputError, match="second-order model"):
        fost.simulate(body, wave, 10.0, 0.5, second_order=None, wave_drift_damping=True)
    with pytest.raises(fost.InputError, match="calm water"):
        fost.simulate(body, None, 10.0, 0.5, wave_drift_damping=True)
    with pytest.raises(fost.InputError, match="True or False"):
        fost.simulate(body, wave, 10.0, 0.5, wave_drift_damping="yes")
    with pytest.raises(fost.InputError, match="seas differ"):
        fost.simulate_many(
            body,
            [fost.Jonswap(2.0, 7.0), fost.Jonswap(3.0, 7.0)],
            10.0,
            0.5,
            wave_drift_damping=True,
            progress=False,
        )
    # the seeds of one sea share one damping (one prepared system)
    ds = fost.simulate_many(
        body, wave, 20.0, 0.5, seeds=2, wave_drift_damping=True, radiation="none", progress=False
    )
    assert ds.attrs["wave_drift_damping"] == "aranha"
    one, *_ = _oscillator()  # 1 DOF: no surge/sway/yaw block
    with pytest.raises(fost.InputError, match="6 per body"):
        fost.simulate(one, wave, 10.0, 0.5, wave_drift_damping=True)
