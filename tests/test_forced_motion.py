"""Forced-motion driver (HydroDyn style): fost.radiation_force of a prescribed sinusoid equals
the numpy convolution of fost's own kernel and, in steady state, the frequency-domain force;
fost.excitation_force equals the simulator's forcing; Result.forces carries -A_inf x'';
elevation records state how their ends are treated."""

from __future__ import annotations

import numpy as np
import pytest
from closed_form import hull6

import fost
import fost.data


@pytest.fixture(scope="module")
def sphere() -> fost.HydroData:
    return fost.load(fost.data.path("sphere.out"))


def _trapezoid_memory(k: np.ndarray, v: np.ndarray, dt: float) -> np.ndarray:
    """mu_k = dt [sum_{l=0}^{k} K_l v_{k-l} - K_0 v_k / 2 - K_k v_0 / 2] for k < len(K), plus
    the lag-0 end correction (dt^2/12) (K'(0) v_k - K(0) v'_k) (Euler-Maclaurin; K'(0) by the
    one-sided second-order difference, v' by second-order differences, the kernel sampled at
    dt)."""
    nt, n = v.shape
    mu = np.zeros((nt, n))
    for kk in range(nt):
        w = np.ones(kk + 1)
        w[0] *= 0.5
        w[-1] *= 0.5
        if kk == 0:
            w[:] = 0.0
        mu[kk] = dt * np.einsum("l,lij,lj->i", w, k[: kk + 1], v[kk::-1])
    dk0 = (-3.0 * k[0] + 4.0 * k[1] - k[2]) / (2.0 * dt)
    acc = np.gradient(v, dt, axis=0, edge_order=2)
    return mu + dt**2 / 12.0 * (v @ dk0.T - acc @ k[0].T)


def test_memory_force_is_the_numpy_convolution_of_its_own_kernel(sphere):
    dt, w, a = 0.1, 0.9, 0.4
    t = np.arange(0.0, 20.0 + dt / 2, dt)
    kern = fost.retardation(sphere, np.arange(0.0, 30.0 + dt / 2, dt))
    x = np.zeros((t.size, 6))
    v = np.zeros_like(x)
    acc = np.zeros_like(x)
    for i, amp in ((0, 0.3 * a), (2, a), (4, 0.05 * a)):  # surge, heave, pitch (coupled)
        x[:, i] = amp * np.sin(w * t)
        v[:, i] = amp * w * np.cos(w * t)
        acc[:, i] = -amp * w**2 * np.sin(w * t)
    out = fost.radiation_force(sphere, t, x, v, acc, kernel=kern)
    mu = _trapezoid_memory(kern.values, v, dt)
    np.testing.assert_allclose(
        out["memory_force"].values, -mu, rtol=0, atol=1e-10 * np.abs(mu).max()
    )
    np.testing.assert_allclose(
        out["added_mass_force"].values, -acc @ sphere.added_mass_inf.T, rtol=1e-14, atol=0
    )
    np.testing.assert_allclose(
        out["radiation_force"].values, out["added_mass_force"].values + out["memory_force"].values
    )
    assert out.attrs["start"].startswith("at rest") and out["time"].attrs["units"] == "s"
    assert list(out["dof"].values)[2] == "Heave"


def test_steady_state_equals_the_frequency_domain_force(sphere):
    """After the start-up transient, -A_inf x'' - mu = -A(w) x'' - B(w) x' to 0.5 % of its
    amplitude (kernel 60 s, dt 0.05 s) for heave at w = 1.2 rad/s (derivatives by second-order
    differences; the one-sided ones of the last samples are left out)."""
    dt, w = 0.05, 1.2
    t = np.arange(0.0, 150.0 + dt / 2, dt)
    x = np.zeros((t.size, 6))
    x[:, 2] = np.sin(w * t)
    out = fost.radiation_force(sphere, t, displacement=x)  # derivatives by differences
    a33 = np.interp(w, sphere.omega, sphere.added_mass[:, 2, 2])
    b33 = np.interp(w, sphere.omega, sphere.damping[:, 2, 2])
    fd = a33 * w**2 * np.sin(w * t) - b33 * w * np.cos(w * t)
    late = (t > 90.0) & (t < t[-1] - 0.5)
    f = out["radiation_force"].values[late, 2]
    assert np.abs(f - fd[late]).max() < 5e-3 * np.abs(fd[late]).max()


def test_excitation_force_is_the_simulators_forcing_without_ramp():
    hd, _ = hull6()
    body = fost.Body(hd)
    wave = fost.RegularWave(1.5, 9.0, heading=0.0)
    dt = 0.1
    t = np.arange(0.0, 30.0 + dt / 2, dt)
    ex = fost.excitation_force(body, wave, t)
    res = fost.simulate(body, wave, 30.0, dt, radiation="none", ramp=0.0)
    np.testing.assert_allclose(
        ex["excitation_force"].values,
        res.forces["excitation"][:, :6],
        rtol=1e-12,
        atol=1e-9 * np.abs(ex["excitation_force"]).max(),
    )
    np.testing.assert_allclose(ex["wave_elevation"].values, res.wave_elevation, atol=1e-12)
    assert ex.attrs["ramp"] == "none"
    with pytest.raises(fost.InputError, match="must start at 0"):
        fost.excitation_force(body, wave, t + 1.0)


def test_result_forces_hold_the_added_mass_part_and_balance(sphere):
    """M x'' = sum of every force in Result.forces, once -A_inf x'' is among them."""
    body = fost.Body(
        sphere,
        mass=fost.MassProperties(
            sphere.rho * 261.36, center_of_gravity=(0, 0, -2.0), inertia=(1e6, 1e6, 1e6)
        ),
    )
    res = fost.simulate(body, fost.RegularWave(0.5, 7.0), 20.0, 0.05)
    f_am = res.forces["radiation_added_mass"][:, :6]
    np.testing.assert_allclose(f_am, -res.acceleration @ body.added_mass_inf.T, rtol=1e-14)
    total = sum(f[:, :6] for f in res.forces.values())
    lhs = res.acceleration @ body.mass.T
    assert np.abs(total - lhs).max() < 1e-6 * np.abs(lhs).max()
    assert "ramp_shape" in res.attrs and res.attrs["ramp"] == pytest.approx(14.0)


def test_periodic_record_reproduces_the_periodic_sea_at_its_ends():
    hd, _ = hull6()
    body = fost.Body(hd)
    h, n = 0.05, 4096  # a fast FFT size: the spectral sea is periodic over n h
    r = fost.Jonswap(3.0, 9.0, seed=5).realise(body, n_samples=n, h=h)
    t = np.arange(n) * h
    rec = fost.ElevationRecord(t, r.elevation, ends="periodic")
    r2 = rec.realise(body, n_samples=n, h=h)
    for i in (0, 2, 4):
        np.testing.assert_allclose(
            r2.force[:, i], r.force[:, i], rtol=0, atol=1e-9 * np.abs(r.force[:, i]).max()
        )
    zero = fost.ElevationRecord(t, r.elevation, ends="zero").realise(body, n_samples=n, h=h)
    assert np.abs(zero.force[:40, 2] - r.force[:40, 2]).max() > 0.05 * np.abs(r.force[:, 2]).max()
    with pytest.warns(UserWarning, match=r"tapered to zero over its first and last 20 s"):
        tap = fost.ElevationRecord(t, r.elevation).realise(body, n_samples=n, h=h)
    mid = slice(1200, n - 1200)
    np.testing.assert_allclose(
        tap.force[mid, 2], r.force[mid, 2], rtol=0, atol=2e-2 * np.abs(r.force[:, 2]).max()
    )
    with pytest.raises(fost.InputError, match="not a multiple of dt / 2"):
        fost.ElevationRecord(t * 1.01, r.elevation, ends="periodic").realise(body, n_samples=n, h=h)
