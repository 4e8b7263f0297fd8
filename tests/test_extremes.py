"""Gumbel fits against known distributions, the Rayleigh estimate against its formula."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
import scipy.stats
from ensemble_helpers import moored_hull6

import fost

GAMMA = 0.5772156649015329


def test_moments_fit_reproduces_the_sample_moments():
    x = np.random.default_rng(3).gumbel(5.0, 0.7, size=25)
    f = fost.fit_gumbel(x, method="moments")
    # Closed-form moments of the Gumbel: mean mu + gamma beta, variance pi^2 beta^2 / 6.
    assert f.location + GAMMA * f.scale == pytest.approx(x.mean(), rel=1e-14)
    assert np.pi**2 * f.scale**2 / 6 == pytest.approx(x.var(ddof=1), rel=1e-13)


def test_mle_equals_scipy():
    x = np.random.default_rng(8).gumbel(-2.0, 3.0, size=40)
    f = fost.fit_gumbel(x, method="mle")
    loc, scale = scipy.stats.gumbel_r.fit(x)
    assert f.location == pytest.approx(loc, rel=1e-6, abs=1e-7)
    assert f.scale == pytest.approx(scale, rel=1e-6)


@pytest.mark.parametrize("method", ["mle", "moments"])
def test_seeded_samples_from_a_known_gumbel(method):
    mu, beta, n = 12.0, 1.5, 20_000
    x = np.random.default_rng(21).gumbel(mu, beta, size=n)
    f = fost.fit_gumbel(x, method=method)
    for p in (np.exp(-1), 0.9):
        truth = mu - beta * np.log(-np.log(p))
        lo, hi = f.interval(p, confidence=0.9999)  # +-3.9 standard errors
        assert lo < truth < hi, (p, lo, truth, hi)
        assert abs(f.quantile(p) - truth) < 5e-3 * truth
    assert f.most_probable == f.location == pytest.approx(f.quantile(np.exp(-1)), abs=1e-12)
    assert f.cdf(f.quantile(0.9)) == pytest.approx(0.9, rel=1e-12)


def test_interval_width_is_the_asymptotic_standard_error():
    # MLE: Var(x_p) = beta^2 / n (1 + 6 (y_p + 1 - gamma)^2 / pi^2), y_p = -ln(-ln p).
    x = np.random.default_rng(0).gumbel(0.0, 2.0, size=50)
    f = fost.fit_gumbel(x)
    y = -np.log(-np.log(0.9))
    se = f.scale / np.sqrt(50) * np.sqrt(1 + 6 * (y + 1 - GAMMA) ** 2 / np.pi**2)
    lo, hi = f.interval(0.9, confidence=0.95)
    assert (hi - lo) / 2 == pytest.approx(1.959963984540054 * se, rel=1e-12)


def test_maxima_without_spread_give_the_degenerate_fit():
    f = fost.fit_gumbel([2.5, 2.5, 2.5])
    assert (f.location, f.scale, f.most_probable, f.quantile(0.9)) == (2.5, 0.0, 2.5, 2.5)
    assert f.interval(0.9) == (2.5, 2.5)
    np.testing.assert_array_equal(f.cdf([2.4, 2.5, 2.6]), [0.0, 1.0, 1.0])
    g = pickle.loads(pickle.dumps(f))
    assert (g.location, g.scale, g.quantile(0.9)) == (2.5, 0.0, 2.5)


def test_bad_input():
    with pytest.raises(fost.InputError):
        fost.fit_gumbel([1.0, 2.0])
    with pytest.raises(fost.InputError):
        fost.fit_gumbel([1.0, 2.0, 3.0], method="lsq")


def test_rayleigh_against_the_analytic_formula():
    sigma, sigma_v, dur = np.array([0.5, 2.0]), np.array([0.3, 0.5]), 10800.0
    r = fost.rayleigh_maximum(sigma, sigma_v, dur, probability=0.9)
    tz = 2 * np.pi * sigma / sigma_v
    n = dur / tz
    assert np.allclose(r.tz, tz, rtol=1e-14) and np.allclose(r.n_cycles, n, rtol=1e-14)
    assert np.allclose(r.most_probable, sigma * np.sqrt(2 * np.log(n)), rtol=1e-14)
    assert np.allclose(
        r.expected, sigma * (np.sqrt(2 * np.log(n)) + GAMMA / np.sqrt(2 * np.log(n))), rtol=1e-14
    )
    # P(max <= x_p) = (1 - exp(-x_p^2 / 2 sigma^2))^N = p.
    assert np.allclose((1 - np.exp(-(r.quantile**2) / (2 * sigma**2))) ** n, 0.9, rtol=1e-12)


def test_spectral_moments_of_pierson_moskowitz():
    hs, tp = 4.0, 10.0
    w = np.linspace(0.05, 40.0, 200_000)
    s = fost.PiersonMoskowitz(hs, tp).density(w)
    m0, m2 = fost.spectral_moments(w, s)
    wp = 2 * np.pi / tp
    assert m0 == pytest.approx(hs**2 / 16, rel=1e-6)
    assert m2 == pytest.approx(np.sqrt(5 * np.pi) * hs**2 * wp**2 / 32, rel=2e-3)


def test_extreme_values_of_an_ensemble():
    body = moored_hull6()
    ds = fost.simulate_many(
        body,
        [fost.Jonswap(3.0, 9.0), fost.Jonswap(2.0, 7.0)],
        300.0,
        0.1,
        seeds=4,
        start=50.0,
        progress=False,
    )
    ev = fost.extreme_values(ds, probability=0.9, confidence=0.9)
    assert ev["max_mpm"].dims == ("sea_state", "dof") and ev.sizes["sea_state"] == 2
    for g in range(2):
        maxima = ds["max"].values[ds["sea_state"].values == g]
        for i in (0, 2, 4):
            f = fost.fit_gumbel(maxima[:, i])
            assert ev["max_mpm"].values[g, i] == f.most_probable
            assert ev["max_p"].values[g, i] == pytest.approx(f.quantile(0.9), rel=1e-14)
            lo, hi = f.interval(0.9, 0.9)
            assert ev["max_p_lower"].values[g, i] == pytest.approx(lo, rel=1e-14)
            assert ev["max_p_upper"].values[g, i] == pytest.approx(hi, rel=1e-14)
            first = np.flatnonzero(ds["sea_state"].values == g)[0]
            r = fost.rayleigh_maximum(
                ds["std"].values[first, i], ds["velocity_std"].values[first, i], 250.0
            )
            assert ev["rayleigh_mpm"].values[g, i] == pytest.approx(
                ds["mean"].values[first, i] + r.most_probable, rel=1e-14
            )
    assert ev["tension_max_mpm"].dims == ("sea_state", "line")
    low = fost.extreme_values(ds, variables=("min",))
    assert (low["min_mpm"].values[:, 2] < 0).all()
    assert (low["min_mpm_lower"].values <= low["min_mpm_upper"].values).all()
