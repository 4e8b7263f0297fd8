"""Retardation kernels (issue 3): closed-form kernels, BEMIO's stored IRFs, WAMIT's A_inf."""

from __future__ import annotations

import numpy as np
import pytest
from kernel_helpers import closed_form_hydro, load_bemio

import fost

T60 = np.linspace(0.0, 60.0, 1201)


def _rel_err(k: np.ndarray, ref: np.ndarray) -> float:
    return float(np.abs(k - ref).max() / np.abs(ref).max())


def test_closed_form_kernel_damping_with_tail_within_half_percent():
    hd, kc = closed_form_hydro()
    kern = fost.retardation(hd, T60)
    exact = kc.k(T60)
    for s in range(2):
        assert _rel_err(kern.values[:, s, s], (1 + s) * exact) < 5e-3
    assert not kern.active[0, 1] and np.all(kern.values[:, 0, 1] == 0.0)
    # the estimate is an upper bound of the actual error, and the tail was needed
    actual = np.abs(kern.values[:, 0, 0] - exact).max()
    assert kern.error[0, 0] >= actual
    no_tail = fost.retardation(hd, T60, tail=False)
    assert _rel_err(no_tail.values[:, 0, 0], exact) > 4 * _rel_err(kern.values[:, 0, 0], exact)


@pytest.mark.parametrize("method", ["added_mass", "combined"])
def test_closed_form_kernel_other_forms(method):
    hd, kc = closed_form_hydro()
    kern = fost.retardation(hd, T60, method=method)
    assert _rel_err(kern.values[:, 0, 0], kc.k(T60)) < 1e-2


def test_resampling_step_converges_to_the_filon_result():
    hd, kc = closed_form_hydro()
    coarse = fost.retardation(hd, T60, interpolation="linear", quadrature="trapezoid", domega=0.05)
    fine = fost.retardation(hd, T60, interpolation="linear", quadrature="trapezoid", domega=0.001)
    filon = fost.retardation(hd, T60, interpolation="linear")
    ref = filon.values[:, 0, 0]
    assert _rel_err(fine.values[:, 0, 0], ref) < 1e-4
    assert _rel_err(coarse.values[:, 0, 0], ref) > 10 * _rel_err(fine.values[:, 0, 0], ref)


@pytest.mark.parametrize(
    ("folder", "file"),
    [
        ("rm3_bemio_reference", "hydros.mat"),
        ("sphere_bemio_reference", "wamit_aqwa_cap_sphere.mat"),
    ],
)
def test_bemio_irf_reproduced_and_default_difference_is_the_tail(shared_data, folder, file):
    hd, t, k_ref, ra_w = load_bemio(shared_data / "wecsim" / folder / file)
    assert ra_w[0] == pytest.approx(hd.omega[0]) and ra_w[-1] == pytest.approx(hd.omega[-1])
    bemio = fost.retardation(hd, t, recipe="bemio")
    peak = np.abs(k_ref).max(axis=0)
    diag = np.diag(peak)
    on = peak > 1e-3 * np.sqrt(np.outer(diag, diag))  # pairs above numerical noise
    err = np.abs(bemio.values - k_ref).max(axis=0)
    assert np.all(err[on] <= 1e-6 * peak[on]), float((err[on] / peak[on]).max())
    # The same integrand without fost's extensions, integrated exactly (Filon) on the data's own
    # grid instead of resampled, agrees with BEMIO to 1e-3 ...
    bare = fost.retardation(hd, t, tail=False, low_frequency=False, interpolation="linear")
    same = np.abs(bare.values - k_ref).max(axis=0)
    assert np.all(same[on] <= 1e-3 * peak[on]), float((same[on] / peak[on]).max())
    # ... and fost's default differs from BEMIO by its high-frequency tail: what is left after
    # removing the tail (the [0, w_0] extension and cubic interpolation) is below 0.2 % of max|K|
    default = fost.retardation(hd, t)
    no_tail = fost.retardation(hd, t, tail=False)
    diff = np.abs(default.values - k_ref).max(axis=0)
    resid = np.abs(no_tail.values - k_ref).max(axis=0)
    assert np.all(resid[on] <= 0.1 * diff[on] + 2e-3 * peak[on])
    assert np.abs(default.values - no_tail.values).max(axis=0)[on] == pytest.approx(
        default.tail[on], rel=1e-12
    )
