"""The core's objects across the binding: built once, read by name, errors naming their field."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest
from closed_form import sampled_kernel

import fost
import fost.data
from fost import _core, tanks


def test_a_tank_builds_its_core_model_once(monkeypatch):
    made = []
    real = _core.SloshTank

    def counting(*args):
        made.append(args)
        return real(*args)

    monkeypatch.setattr(tanks._core, "SloshTank", counting)
    tank = fost.CylindricalTank(radius=16.0, fill_height=5.28, density=870.0, n_modes=3)
    w = np.linspace(0.2, 2.0, 7)
    for _ in range(2):
        tank.mass, tank.restoring(), tank.modal_system(), tank.added_mass(w), tank.modes()
    assert len(made) == 1
    # another reference point or g is another model; the first is kept
    tank.restoring(reference_point=(1.0, 0.0, 0.0))
    tank.mass  # noqa: B018
    assert len(made) == 2
    # the liquid mass is rho pi R^2 h exactly
    assert tank.mass == pytest.approx(870.0 * math.pi * 16.0**2 * 5.28, rel=1e-14)


def test_a_tank_changed_after_use_gets_a_new_model():
    tank = fost.CylindricalTank(radius=16.0, fill_height=5.28, density=870.0)
    m1 = tank.mass
    tank.fill_height = 2 * 5.28
    assert tank.mass == pytest.approx(2 * m1, rel=1e-14)


def test_a_gumbel_fit_evaluates_its_quantiles_without_refitting():
    # no maxima at all: a refit would fail; the quantile is mu - beta ln(-ln p) exactly
    fit = fost.GumbelFit(2.0, 0.5, 10, "mle", np.array([]))
    assert fit.quantile(0.9) == pytest.approx(2.0 - 0.5 * math.log(-math.log(0.9)), abs=1e-15)
    # the MLE interval is x_p +- z beta / sqrt(n) sqrt(1 + 6 (y + 1 - gamma)^2 / pi^2)
    y = -math.log(-math.log(0.9))
    se = 0.5 / math.sqrt(10) * math.sqrt(1 + 6 * (y + 1 - 0.5772156649015329) ** 2 / math.pi**2)
    lo, hi = fit.interval(0.9, confidence=0.95)
    z = 1.959963984540054
    assert (lo, hi) == pytest.approx((fit.quantile(0.9) - z * se, fit.quantile(0.9) + z * se))
    assert hi - lo == pytest.approx(2 * z * se, rel=1e-12)
    # a fit pickles (for executors) and keeps its answers
    back = pickle.loads(pickle.dumps(fit))
    assert (back.location, back.scale, back.n, back.method) == (2.0, 0.5, 10, "mle")
    assert back.interval(0.9, confidence=0.95) == (lo, hi)


def test_the_kernel_result_is_read_by_name():
    hd = fost.load(fost.data.path("sphere.out"))
    st = _core.KernelSettings(zero_tol=1e-3)
    k = _core.retardation(hd.omega, hd.damping, np.linspace(0, 10, 11), st)
    assert k.values.shape == (11, 6, 6) and k.active.dtype == bool
    # a pair is computed when max|B_ij| >= zero_tol sqrt(max|B_ii| max|B_jj|), else K_ij = 0
    peak = np.abs(hd.damping).max(axis=0)
    d = np.diag(peak)
    expected = peak >= 1e-3 * np.sqrt(np.outer(d, d))
    assert (k.active == expected).all() and 0 < expected.sum() < 36
    assert (k.values[:, ~k.active] == 0).all()
    assert k.error.shape == k.tail.shape == k.tail_exponent.shape == (6, 6)


def test_core_input_errors_expose_their_field():
    with pytest.raises(fost.InputError) as e:
        _core.SloshTank("cube", [1.0], 1.0, 1000.0, 9.81, 2, 0, [0, 0, 0], 0.0, [0, 0, 0], 0.0)
    assert e.value.field == "shape" and str(e.value).startswith("shape: unknown tank shape")
    with pytest.raises(fost.InputError) as e:
        _core.gumbel_fits(np.array([[1.0, 2.0, 3.0], [1.0, 2.0, np.nan]]), method="mle")
    assert e.value.field == "maxima[1]"
    # fost's own checks name theirs the same way
    with pytest.raises(fost.InputError) as e:
        fost.CylindricalTank(radius=-1.0, fill_height=1.0, density=1000.0)
    assert e.value.field == "radius"


def test_kernel_settings_hold_the_cores_defaults_and_recipes():
    st = _core.KernelSettings()
    assert (st.method, st.interpolation, st.quadrature) == ("damping", "cubic", "filon")
    assert (st.tail, st.low_frequency, st.tail_points, st.zero_tol) == (True, True, 5, 1e-8)
    assert st.domega is None and st.n_resample is None and st.omega_range is None
    bemio = _core.KernelSettings.recipe("bemio")
    assert (bemio.interpolation, bemio.quadrature, bemio.n_resample) == (
        "linear",
        "trapezoid",
        1001,
    )
    assert not bemio.tail and not bemio.low_frequency and bemio.resample_over_omega
    with pytest.raises(fost.InputError) as e:
        _core.KernelSettings(domega=0.01, n_resample=10)
    assert e.value.field == "domega"
    with pytest.raises(fost.InputError) as e:
        _core.KernelSettings.recipe("wamit")
    assert e.value.field == "recipe"


def test_the_kernel_defaults_are_the_cores():
    hd = fost.load(fost.data.path("sphere.out"))
    t = np.linspace(0, 10, 21)
    core = _core.retardation(hd.omega, hd.damping, t)  # every option from Settings::default()
    public = fost.retardation(hd, t)  # the documented defaults of fost.retardation
    assert np.array_equal(core.values, public.values)
    assert np.array_equal(core.error, public.error)


def test_state_space_statistics_are_read_by_name():
    hd = fost.load(fost.data.path("sphere.out"))
    ss = fost.fit_state_space(hd, method="per_pair")
    assert ss.stats.shape[1] == len(_core.PAIR_STATS) == 7
    assert int(ss.stat("order").sum()) == ss.order == ss.a.shape[0]
    assert [b.order for b in ss.blocks] == [int(x) for x in ss.stat("order")]
    with pytest.raises(fost.InputError) as e:
        ss.stat("orders")
    assert e.value.field == "name"


def test_a_modal_fit_from_its_table_is_the_closed_form():
    # one real pole on (0, 0), p e^{s t}, and one complex pair on (1, 0),
    # e^{sigma t} (p cos(w t) + q sin(w t)); frequency response p / (i w - s) for the real pole
    pair = np.array([[0, 0], [1, 0]], dtype=np.int64)
    par = np.array([[-0.5, 0.0, 2.0, 0.0], [-0.2, 1.5, 1.0, 0.3]])
    fit = _core.ModalFit(2, pair, par)
    t = np.linspace(0.0, 5.0, 11)
    k = fit.impulse(t)
    assert np.allclose(k[:, 0, 0], 2.0 * np.exp(-0.5 * t), rtol=1e-14, atol=0)
    expected = np.exp(-0.2 * t) * (np.cos(1.5 * t) + 0.3 * np.sin(1.5 * t))
    assert np.allclose(k[:, 1, 0], expected, rtol=1e-13, atol=1e-15)
    assert (k[:, :, 1] == 0).all()
    w = np.array([0.0, 0.7, 2.0])
    assert np.allclose(fit.frequency_response(w)[:, 0, 0], 2.0 / (1j * w + 0.5), rtol=1e-14)
    a, b, c, d = fit.assemble()
    assert a.shape == (3, 3) and np.allclose(np.sort(np.linalg.eigvals(a).real), [-0.5, -0.2, -0.2])
    assert (d == 0).all()
    assert np.array_equal(fit.mode_pair, pair) and np.array_equal(fit.mode_params, par)
    assert np.isnan(fit.stats[:, _core.PAIR_STATS.index("k_error")]).all()


def test_a_fitted_state_space_answers_as_its_table_does():
    hd = fost.load(fost.data.path("sphere.out"))
    ss = fost.fit_state_space(hd, method="per_pair")
    again = fost.StateSpace(
        n_dof=ss.n_dof,
        mode_pair=ss.mode_pair,
        mode_params=ss.mode_params,
        stats=ss.stats,
        fitted_pairs=ss.fitted_pairs,
        dropped=ss.dropped,
    )
    t = np.linspace(0.0, 20.0, 41)
    assert np.array_equal(ss.impulse(t), again.impulse(t))
    assert np.array_equal(ss.a, again.a) and np.array_equal(ss.c, again.c)


def test_a_shared_fit_from_its_pole_table_is_the_closed_form():
    # one real pole s = -0.5 (state 0) and one pair -0.2 +- 1.5 i (states 1, 2), 2 DOFs:
    # K(t) = C e^{A t} B with e^{A t} = diag(e^{s t}, e^{sigma t} [[cos, sin], [-sin, cos]])
    table = np.array([[-0.5, 0.0], [-0.2, 1.5]])
    b = np.array([[1.0, 0.0], [0.0, 2.0], [1.0, 0.0]])
    c = np.array([[3.0, 0.0, 0.0], [0.0, 1.0, 0.5]])
    fit = _core.SharedFit(table, b, c, k_error=1e-3, converged=False, era_order=7)
    assert (fit.n, fit.order) == (2, 3)
    t = np.linspace(0.0, 5.0, 11)
    k = fit.impulse(t)
    assert np.allclose(k[:, 0, 0], 3.0 * np.exp(-0.5 * t), rtol=1e-14, atol=0)
    e, co, si = np.exp(-0.2 * t), np.cos(1.5 * t), np.sin(1.5 * t)
    # row 1 of C = (0, 1, 0.5): K_1j = x1 + x2 / 2 with x1 = e (co B_1j + si B_2j),
    # x2 = e (-si B_1j + co B_2j); column 0: B_.0 = (0, 1), column 1: B_.1 = (2, 0)
    assert np.allclose(k[:, 1, 0], e * (si + 0.5 * co), rtol=1e-13, atol=1e-15)
    assert np.allclose(k[:, 1, 1], e * (2 * co - si), rtol=1e-13, atol=1e-15)
    w = np.array([0.0, 0.7, 2.0])
    h = fit.frequency_response(w)
    assert np.allclose(h[:, 0, 0], 3.0 / (1j * w + 0.5), rtol=1e-14)
    a, bb, cc, d = fit.assemble()
    assert np.array_equal(a, [[-0.5, 0, 0], [0, -0.2, 1.5], [0, -1.5, -0.2]])
    assert np.array_equal(bb, b) and np.array_equal(cc, c) and (d == 0).all() and d.shape == (2, 2)
    # the statistics are read by name; those not given are NaN or zero
    assert (fit.k_error, fit.converged, fit.era_order, fit.reflected) == (1e-3, False, 7, 0)
    assert np.isnan(fit.b_error) and np.isnan(fit.motion_error) and fit.hankel_sv.size == 0
    assert fit.method == "era" and _core.SharedFit(table, b, c, method="vector_fit").method == (
        "vector_fit"
    )
    with pytest.raises(fost.InputError) as err:
        _core.SharedFit(table, b, c, method="prony")
    assert err.value.field == "method"
    with pytest.raises(fost.InputError) as err:
        _core.SharedFit(table, b[:2], c)
    assert err.value.field == "b/c"


def test_a_shared_state_space_pickles_and_saves_by_name(tmp_path):
    t = np.arange(0.0, 40.0 + 1e-9, 0.05)
    vals = (2.0 * np.exp(-0.3 * t) * np.cos(0.9 * t))[:, None, None]
    kern = sampled_kernel(t, vals)
    ss = fost.fit_state_space(kern, method="shared", tol=1e-6)
    assert isinstance(ss, fost.SharedStateSpace) and ss.order == 2 and ss.converged
    assert ss.stat("k_error") == ss.k_error < 1e-6
    with pytest.raises(fost.InputError) as err:
        ss.stat("order")
    assert err.value.field == "name"
    back = pickle.loads(pickle.dumps(ss))
    assert np.array_equal(back.impulse(t), ss.impulse(t))
    ss.save(tmp_path / "ss.npz")
    read = fost.SharedStateSpace.load(tmp_path / "ss.npz")
    assert (read.k_error, read.era_order, read.converged) == (ss.k_error, ss.era_order, True)
    assert read.pole_method == ss.pole_method in ("era", "vector_fit")
    assert np.array_equal(read.frequency_response([0.5]), ss.frequency_response([0.5]))


def test_an_internal_kernel_and_a_rayleigh_estimate_are_read_by_name():
    # a(w) = a_inf + m w_n^2 / (w_n^2 - w^2): k(t) = (1/2) m w_n^2 cos(w_n t) sgn(t) exactly
    w = np.linspace(0.05, 6.0, 400)
    wn, m, ainf = 1.234, 3.0, 0.5
    a = (ainf + m * wn**2 / (wn**2 - w**2))[:, None, None]
    t = np.linspace(0.1, 10.0, 12)
    ik = _core.internal_retardation(
        w, np.ascontiguousarray(a), t, [wn], added_mass_inf=np.full((1, 1), ainf)
    )
    assert np.allclose(ik.values[:, 0, 0], 0.5 * m * wn**2 * np.cos(wn * t), rtol=1e-6, atol=1e-6)
    assert ik.added_mass_inf[0, 0] == ainf and ik.pole_masses.shape == (1, 1, 1)
    assert ik.pole_masses[0, 0, 0] == pytest.approx(m, rel=1e-6) and ik.remainder.shape == (1, 1)
    # Tz = 2 pi sqrt(m0 / m2), N = T / Tz, most probable maximum sqrt(2 m0 ln N)
    r = _core.rayleigh_estimate(np.array([4.0]), np.array([1.0]), duration=3600.0, probability=0.9)
    tz = 2 * math.pi * 2.0
    assert r.tz[0] == pytest.approx(tz, rel=1e-15)
    assert r.n_cycles[0] == pytest.approx(3600.0 / tz, rel=1e-15)
    assert r.most_probable[0] == pytest.approx(
        2.0 * math.sqrt(2 * math.log(3600.0 / tz)), rel=1e-14
    )
    assert r.probability == 0.9 and r.quantile[0] > r.expected[0] > r.most_probable[0]


def test_a_summary_is_read_by_column_name():
    x = np.array([[0.0, 1.0], [2.0, -1.0], [1.0, 3.0], [-1.0, 1.0]])
    s = _core.summary(x, 0.1)
    col = {name: k for k, name in enumerate(_core.SUMMARY_STATS)}
    assert _core.SUMMARY_STATS == ("max", "min", "mean", "std", "tz")
    assert np.array_equal(s[:, col["max"]], [2.0, 3.0]) and np.array_equal(
        s[:, col["min"]], [-1.0, -1.0]
    )
    assert np.allclose(s[:, col["mean"]], x.mean(axis=0), rtol=1e-15)
