"""Shared-pole (MIMO) state-space realisation of the whole kernel matrix.

- a fully coupled hull (all 36 pairs non-zero) from closed-form kernels: the realisation has the
  true order (16 states: four distinct poles with residue ranks 4, 1, 2, 1) and reproduces K(t)
  and B(w), where the per-pair fit needs several times as many states;
- stability and passivity;
- state-space runs agree with convolution runs on the standard deviation of every DOF within
  0.5 % (30-minute JONSWAP runs, the fit weighted by the body's own response): the fully
  coupled hull (fast; ERA), the OC3 spar and RM3 as two bodies (slow; shared data; vector
  fitting, where ERA meets no tolerance) and the FOST solid and filled, with first-order waves
  and with its slow drift (slow).
"""

from __future__ import annotations

import numpy as np
import pytest
from closed_form import hull6_full, sampled_kernel
from closed_form import kernel as closed_kernel

import fost
import fost.examples

T_K = np.arange(0.0, 60.0 + 1e-9, 0.05)


def _kernel(terms, n):
    return sampled_kernel(T_K, closed_kernel(terms, n, T_K).values)


def test_fully_coupled_hull_true_order_and_exact_response():
    hd, terms, _ = hull6_full()
    kern = _kernel(terms, 6)
    assert (np.abs(kern.values).max(axis=0) > 0).all()  # all 36 pairs
    ss = fost.fit_state_space(kern, tol=1e-6, drop_tol=0.0)
    assert isinstance(ss, fost.SharedStateSpace)
    assert ss.converged and ss.stable and ss.passive
    assert ss.order == 16, ss.report()
    k = ss.impulse(T_K)
    peak = np.sqrt(np.einsum("ii->i", np.abs(kern.values).max(axis=0)))
    scale = np.outer(peak, peak)
    assert (np.abs(k - kern.values).max(axis=0) / scale).max() < 1e-6
    # the frequency response equals the exact B(w) (the transform of the closed form)
    h = ss.frequency_response(hd.omega)
    assert np.abs(h.real - hd.damping).max() < 1e-5 * np.abs(hd.damping).max()
    assert np.all(np.linalg.eigvals(ss.a).real < 0)
    # the per-pair fit of the same kernel repeats the shared poles pair by pair
    pp = fost.fit_state_space(kern, method="per_pair", tol=1e-3)
    assert pp.order > 3 * ss.order


def test_default_tolerances_and_save_load(tmp_path):
    hd, terms, _ = hull6_full()
    ss = fost.fit_state_space(_kernel(terms, 6), hd=hd)
    assert ss.converged and ss.stable and ss.passive and ss.order <= 16
    assert ss.stat("k_error") < 0.01 and ss.stat("b_error") < 0.01
    ss.save(tmp_path / "ss.npz")
    back = fost.SharedStateSpace.load(tmp_path / "ss.npz")
    np.testing.assert_array_equal(back.a, ss.a)
    np.testing.assert_array_equal(back.c, ss.c)
    assert "states" in back.report()
    with pytest.raises(fost.InputError, match="method"):
        fost.fit_state_space(hd, method="vector")


def _std_agreement(body, wave, duration, dt=0.05, output_dt=None, second_order="auto"):
    """max over DOFs of |std_ss / std_conv - 1| (after a 100 s start-up)."""
    out = {}
    for mode in ("convolution", "state_space"):
        res = fost.simulate(
            body,
            wave,
            duration,
            dt,
            radiation=mode,
            output_dt=output_dt,
            second_order=second_order,
        )
        y = res.motion
        start = int(100 / (output_dt or dt))
        out[mode] = y[start:].std(axis=0)
    conv, ss = out["convolution"], out["state_space"]
    live = conv > 1e-6 * conv.max()
    return np.abs(ss[live] / conv[live] - 1).max()


def test_fully_coupled_hull_runs_agree_on_every_std():
    hd, terms, t = hull6_full()
    moor = fost.MooringStiffness(t.T @ np.diag([2e5, 2e5, 0, 0, 0, 3e7]) @ t)
    body = fost.Body(hd, kernel=_kernel(terms, 6), moorings=[moor])
    ss = body.state_space
    assert isinstance(ss, fost.SharedStateSpace) and ss.converged, ss.report()
    assert ss.order <= 16
    err = _std_agreement(body, fost.Jonswap(3.0, 9.0, seed=3), 1800.0)
    assert err < 5e-3, err


# ------------------------------------------------------------------ real bodies (shared data)
def _oc3(shared):
    """The OC3 spar (OpenFAST data): 7.466e6 kg at z_G = -89.9 m, roll/pitch inertia 4.229e9
    and yaw 1.642e8 kg m^2 about G (Jonkman 2010, NREL/TP-500-47535, Table 3-1), linear mooring
    (ibid. Table 3-2: surge/sway 41 180 N/m, surge-pitch -2.821e6 N, heave 11 940 N/m, pitch
    3.111e8 N m/rad, yaw 1.156e7 + 9.834e7 N m/rad)."""
    hd = fost.read_wamit(shared / "openfast_5mw_via_bemrosetta" / "OC3_Spar" / "spar.1", rho=1025.0)
    k = np.zeros((6, 6))
    k[0, 0] = k[1, 1] = 4.118e4
    k[0, 4] = k[4, 0] = -2.821e6
    k[1, 3] = k[3, 1] = 2.821e6
    k[2, 2] = 1.194e4
    k[3, 3] = k[4, 4] = 3.111e8
    k[5, 5] = 1.156e7 + 9.834e7
    props = fost.MassProperties(
        7.466e6, center_of_gravity=(0.0, 0.0, -89.9), inertia=(4.229e9, 4.229e9, 1.642e8)
    )
    # the .hst holds the buoyancy part only (OpenFAST adds the structure's weight)
    restoring = hd.hydrostatics + props.gravity_restoring(hd.g)
    return fost.Body(hd, [props], hydrostatics=restoring, moorings=[fost.MooringStiffness(k)])


@pytest.mark.slow
@pytest.mark.shared_data
def test_oc3_spar_runs_agree_on_every_std(shared_data):
    body = _oc3(shared_data)
    ss = body.state_space
    assert isinstance(ss, fost.SharedStateSpace) and ss.converged and ss.passive, ss.report()
    wave = fost.Jonswap(4.0, 10.0, gamma=1.0, seed=2)
    err = _std_agreement(body, wave, 1800.0)
    assert err < 5e-3, (err, ss.report())


@pytest.mark.slow
@pytest.mark.shared_data
def test_rm3_two_bodies_runs_agree_on_every_std(shared_data):
    from test_sim_rm3_two_body import _system

    hd = fost.read_wamit(shared_data / "wecsim" / "rm3_wamit" / "rm3.out", rho=1000.0)
    body = _system(hd, fost.retardation(hd, T_K))
    ss = body.state_space
    assert ss.stable, ss.report()
    err = _std_agreement(body, fost.Jonswap(2.0, 8.0, seed=1), 1200.0)
    assert err < 5e-3, (err, ss.report())


@pytest.mark.slow
@pytest.mark.parametrize("case", ["solid", "filled"])
@pytest.mark.parametrize("second_order", [None, "auto"], ids=["first_order", "slow_drift"])
def test_fost_runs_agree_on_every_std(case, second_order):
    """First-order waves, and the FOST's own Newman slow drift (its default, since the hull
    holds Kochin functions), whose surge lives at the 63 s mode on the lines, below the BEM
    data: the per-pair fit holds the kernel's transform there (anchors at the body's natural
    frequencies, lines linearised). Without the anchors: 1.6 % (solid) and 1.7 % (filled)."""
    body = fost.examples.fost_tank(0.4, case)
    ss = body.state_space
    assert ss.stable, ss.report()
    assert ss.settings.get("anchors"), ss.report()
    err = _std_agreement(body, fost.Jonswap(3.0, 9.0, seed=1), 1200.0, second_order=second_order)
    assert err < 5e-3, (err, ss.report())
