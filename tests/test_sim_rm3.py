"""RM3 (WAMIT, two bodies): the float's time-domain RAO equals the frequency-domain RAO, with
fost's own kernel from the BEM data; the two-body system with its hydrodynamic coupling."""

from __future__ import annotations

import numpy as np
import pytest

import fost

pytestmark = pytest.mark.shared_data

FLOAT_MASS = 725_833.0  # rho V with rho = 1000 kg/m^3, V = 725.833 m^3 (WEC-Sim RM3)
FLOAT_INERTIA = (20_907_301.0, 21_306_091.0, 37_085_481.0)  # WEC-Sim RM3 example, kg m^2


@pytest.fixture(scope="module")
def rm3(request):
    from conftest import SHARED

    if not SHARED.is_dir():
        pytest.skip(f"{SHARED} not present")
    return fost.read_wamit(SHARED / "wecsim" / "rm3_wamit" / "rm3.out", rho=1000.0)


def _float(hd):
    s = slice(0, 6)
    sub = fost.HydroData(
        omega=hd.omega,
        added_mass=hd.added_mass[:, s, s],
        damping=hd.damping[:, s, s],
        excitation=hd.excitation[:, :, s],
        headings=hd.headings,
        added_mass_inf=hd.added_mass_inf[s, s],
        hydrostatics=hd.hydrostatics[s, s],
        rho=hd.rho,
        g=hd.g,
        body_names=["float"],
        reference_points=hd.reference_points[:1],
    )
    mass = np.diag([FLOAT_MASS] * 3 + list(FLOAT_INERTIA))
    t = np.arange(0, 60.0 + 1e-9, 0.05)
    kern = fost.retardation(sub, t)
    return fost.Body(
        sub,
        mass,
        kernel=kern,
        damping_ratio=[0.05, 0.05, 0, 0, 0, 0.05],
        moorings=[fost.MooringStiffness(np.diag([2e5, 2e5, 0, 0, 0, 2e7]))],
    )


PERIODS = np.array([3.0, 4.0, 5.0, 6.0, 8.0, 11.0, 15.0])


def _kernel_model(body, omega):
    """The frequency-domain model of the kernel itself: A, B rebuilt from K (Kramers-Kronig)."""
    w = np.sort(omega)
    a, b = fost.kramers_kronig(body.kernel, w, body.added_mass_inf)
    hd = body.hydro
    x = body.excitation_at(w, 0.0)[:, None, :]
    sub = fost.HydroData(
        omega=w,
        added_mass=a,
        damping=b,
        excitation=x,
        added_mass_inf=body.added_mass_inf,
        hydrostatics=hd.hydrostatics,
        rho=hd.rho,
        g=hd.g,
        body_names=hd.body_names,
        reference_points=hd.reference_points,
    )
    return fost.Body(
        sub,
        body.mass,
        linear_damping=body.linear_damping,
        moorings=[fost.MooringStiffness(body.mooring_matrix)],
    )


def test_rm3_float_time_domain_rao_equals_frequency_domain(rm3):
    body = _float(rm3)
    td = fost.rao_time_domain(body, PERIODS, dt=0.025)
    # Against the frequency-domain model the kernel represents: surge, heave and pitch.
    fd = _kernel_model(body, td.omega).rao(td.omega)
    for i in (0, 2, 4):
        ratio = td.rao[:, i] / fd[:, i]
        assert np.abs(np.abs(ratio) - 1).max() < 5e-3, (i, np.abs(ratio))
        assert np.abs(np.angle(ratio)).max() < 1e-2, (i, np.angle(ratio))
    # Against the BEM data's own A(w), B(w): heave, whose data are causal to 0.1 %. (Surge and
    # pitch are not: A_11 and A_15 rebuilt from this kernel and the printed A_inf differ from
    # the data by 4-35 %, which moves those RAOs by several per cent; see the kernel checks.)
    ratio = td.rao[:, 2] / body.rao(td.omega)[:, 2]
    assert np.abs(np.abs(ratio) - 1).max() < 5e-3, np.abs(ratio)
    assert np.abs(np.angle(ratio)).max() < 1e-2


def test_rm3_float_fitted_state_space_against_convolution(rm3):
    """fost.fit_state_space's realisation (1 % tolerance on K) stepped with the hull."""
    body = _float(rm3)
    wave = fost.Jonswap(2.0, 8.0, seed=3)
    conv = fost.simulate(body, wave, 1800.0, 0.05, output_dt=0.5)
    ss = fost.simulate(body, wave, 1800.0, 0.05, output_dt=0.5, radiation="state_space")
    for i in (0, 2, 4):
        s_c, s_s = conv.motion[:, i].std(), ss.motion[:, i].std()
        assert abs(s_s / s_c - 1) < 5e-3, (i, s_c, s_s)
        assert np.abs(conv.motion[:, i] - ss.motion[:, i]).max() < 0.03 * s_c
    # The float's realisation (65 states) is stepped in the eigenbasis of its step matrix, the
    # cheapest loop at both output rates (its dense one-step matrix would cost more than the
    # four stages recorded every step): same RK4 answer to rounding at either rate.
    system = body.prepare(0.05, radiation="state_space").system
    assert system.is_linear() and system.modal(1) and system.modal(10)
    assert system.closed_form(1) and system.closed_form(10)
    with pytest.raises(fost.InputError, match="output_every"):
        system.closed_form(0)
    with pytest.raises(fost.InputError, match="output_every"):
        system.modal(0)
    every = fost.simulate(body, wave, 300.0, 0.05, radiation="state_space")
    tenth = fost.simulate(body, wave, 300.0, 0.05, output_dt=0.5, radiation="state_space")
    scale = np.abs(tenth.motion).max(axis=0)
    assert np.all(np.abs(every.motion[::10] - tenth.motion) <= 1e-11 * scale)
    td = fost.rao_time_domain(body, PERIODS, dt=0.025, radiation="state_space")
    fd = _kernel_model(body, td.omega).rao(td.omega)
    for i in (0, 2, 4):
        ratio = td.rao[:, i] / fd[:, i]
        # The fit's own tolerance (1 % of max|K| per pair) bounds the RAO difference.
        assert np.abs(np.abs(ratio) - 1).max() < 1e-2, (i, np.abs(ratio))
        assert np.abs(np.angle(ratio)).max() < 2e-2, (i, np.angle(ratio))
