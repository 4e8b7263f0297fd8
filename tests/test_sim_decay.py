"""Free decay against the exact solution, radiation work and energy balance."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
import scipy.linalg
from closed_form import hull6, kernel, one_dof_hydro, state_space

import fost


def _exact(body, ss, x0, t):
    """Exact free decay of (M + A_inf) x'' + C z + D1 x' + K x = 0, z' = A z + B x', by the
    matrix exponential of the first-order system [x, x', z] (no convolution involved)."""
    n = body.n
    nz = ss.a.shape[0]
    minv = np.linalg.inv(body.mass_with_added_inf())
    k = body.hydrostatics + body.mooring_matrix + body.extra_stiffness
    big = np.zeros((2 * n + nz, 2 * n + nz))
    big[:n, n : 2 * n] = np.eye(n)
    big[n : 2 * n, :n] = -minv @ k
    big[n : 2 * n, n : 2 * n] = -minv @ (body.linear_damping + ss.d)
    big[n : 2 * n, 2 * n :] = -minv @ ss.c
    big[2 * n :, n : 2 * n] = ss.b
    big[2 * n :, 2 * n :] = ss.a
    step = scipy.linalg.expm(big * (t[1] - t[0]))
    s = np.concatenate([x0, np.zeros(n + nz)])
    out = np.empty((t.size, n))
    for r in range(t.size):
        out[r] = s[:n]
        s = step @ s
    return out


def _bodies():
    hd1, t1 = one_dof_hydro()
    b1 = fost.Body(
        hd1, kernel=kernel(t1, 1, np.arange(0, 40.0001, 0.05)), state_space=state_space(t1, 1)
    )
    hd6, t6 = hull6()
    b6 = fost.Body(
        hd6,
        kernel=kernel(t6, 6, np.arange(0, 60.0001, 0.05)),
        state_space=state_space(t6, 6),
        moorings=[fost.MooringStiffness(np.diag([2e5, 2e5, 0, 0, 0, 3e7]))],
    )
    return [(b1, t1, np.array([0.5])), (b6, t6, np.array([1.0, 0.5, 0.4, 0.02, 0.03, 0.01]))]


@pytest.mark.parametrize("case", [0, 1])
def test_free_decay_equals_exact_solution(case):
    body, terms, x0 = _bodies()[case]
    ss = state_space(terms, body.n)
    res_c = fost.simulate(body, None, 120.0, 0.05, x0=x0)
    res_s = fost.simulate(body, None, 120.0, 0.05, x0=x0, radiation="state_space")
    ex = _exact(body, ss, x0, res_c.time)
    scale = np.abs(x0).max()
    # State space: the exact realisation stepped by RK4 with the states' exponential weights
    # (ETDRK4), O(dt^4).
    assert np.abs(res_s.motion - ex).max() < 1e-5 * scale
    # Convolution: trapezoid memory integral, O(dt^2): 0.1 % of the initial offset at dt = 0.05.
    err = np.abs(res_c.motion - ex).max(axis=0)
    assert err.max() < 1e-3 * scale, err
    # Halving dt divides the convolution error by about four (second order).
    res_h = fost.simulate(body, None, 120.0, 0.025, x0=x0, output_dt=0.05)
    err_h = np.abs(res_h.motion - ex).max()
    assert 3.5 < err.max() / err_h < 4.5


def test_a_fast_realisation_mode_is_stable_and_accurate_at_a_coarse_step():
    """A user realisation with a fast real mode (-200 rad/s, a fifth of the radiation damping):
    at dt = 0.05 s (|lambda dt| = 10, beyond classical RK4's stability bound of 2.79 had the
    states been stepped by it) the free decay stays stable and within 0.1 % of the initial offset
    of the exact solution (measured 0.06 %: the states' decay is exact in the exponential step;
    the forced part converges at reduced order there, `fost_core::cummins::etd`), and within
    1e-7 (measured 6e-8) once the step resolves the mode (dt = 0.0025 s, |lambda dt| = 0.5)."""
    hd1, t1 = one_dof_hydro()
    ss = state_space(t1, 1)
    nz = ss.a.shape[0]
    a = np.zeros((nz + 1, nz + 1))
    a[:nz, :nz] = ss.a
    a[nz, nz] = -200.0
    k0 = np.abs(ss.c).max()
    fast = SimpleNamespace(
        a=a,
        b=np.vstack([ss.b, [[1.0]]]),
        c=np.hstack([ss.c, [[0.2 * 200.0 * k0]]]),
        d=ss.d,
    )
    body = fost.Body(hd1, state_space=fast)
    x0 = np.array([0.5])
    for dt, tol in [(0.05, 1e-3), (0.0025, 1e-7)]:
        res = fost.simulate(body, None, 60.0, dt, x0=x0, radiation="state_space", output_dt=0.05)
        ex = _exact(body, fast, x0, np.arange(0.0, 60.0 + 0.0125, 0.0025))[::20]
        err = np.abs(res.motion - ex[: len(res.time)]).max()
        assert np.isfinite(res.motion).all() and err < tol * 0.5, (dt, err)


@pytest.mark.parametrize("case", [0, 1])
def test_radiation_work_is_never_negative_and_energy_balance_closes(case):
    body, _, x0 = _bodies()[case]
    dt = 0.05
    res = fost.simulate(body, None, 150.0, dt, x0=x0)
    v = res.velocity
    x = res.motion
    m = body.mass_with_added_inf()
    k = body.hydrostatics + body.mooring_matrix
    energy = 0.5 * np.einsum("ti,ij,tj->t", v, m, v) + 0.5 * np.einsum("ti,ij,tj->t", x, k, x)
    p_rad = -np.einsum("ti,ti->t", v, res.forces["radiation"][:, : body.n])
    p_lin = -np.einsum("ti,ti->t", v, res.forces["linear_damping"][:, : body.n])
    # Cumulative Simpson (pairs of steps) of the dissipated power.
    w_rad = np.concatenate(
        [[0.0], np.cumsum((p_rad[:-2:2] + 4 * p_rad[1:-1:2] + p_rad[2::2]) * dt / 3)]
    )
    w_lin = np.concatenate(
        [[0.0], np.cumsum((p_lin[:-2:2] + 4 * p_lin[1:-1:2] + p_lin[2::2]) * dt / 3)]
    )
    e0 = energy[0]
    assert w_rad.min() >= -1e-9 * e0
    assert w_rad[-1] > 0.5 * e0  # most of the energy leaves through radiation
    balance = energy[::2] + w_rad + w_lin - e0
    assert np.abs(balance).max() < 2e-5 * e0, np.abs(balance).max() / e0
