"""Short reprs, labelled kernel errors, plots that do not magnify noise, warnings above bars."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from closed_form import hull6, kernel

import fost
import fost.data
import fost.examples


@pytest.fixture(scope="module")
def body():
    hd, terms = hull6()
    return fost.Body(
        hd,
        kernel=kernel(terms, 6, np.arange(0, 60.0001, 0.05)),
        moorings=[fost.MooringStiffness(np.diag([2e5, 2e5, 0, 0, 0, 3e7]))],
    )


def test_result_and_decay_reprs_are_one_short_line(body):
    res = fost.simulate(body, fost.RegularWave(1.0, 9.0), 200.0, 0.05)
    r = repr(res)
    assert r.startswith("Result(6 DOF, 4001 samples 0..200 s, dt 0.05 s, forces: ")
    assert len(r) < 300 and "\n" not in r
    dec = fost.decay_test(body, 2, 0.5)
    d = repr(dec)
    assert d.startswith("DecayAnalysis(") and f"T_n {dec.period:.4g} s" in d
    assert len(d) < 200
    td = fost.rao_time_domain(body, [9.0], transient=100.0, n_fit=2)
    assert repr(td) == "TimeDomainRAO(1 periods 9..9 s, 6 DOF, heading 0 rad, 0 results kept)"


def test_kernel_check_worst_names_the_pair_and_skips_numerically_zero_pairs():
    hd = fost.load(fost.data.path("sphere.out"))
    chk = fost.retardation(hd, np.linspace(0, 60, 1201)).check(hd)
    # the raw maxima come from pairs that symmetry makes zero (noise over noise): > 100 %
    assert chk.damping_error.max() > 1.0 and chk.added_mass_error.max() > 1.0
    w = chk.worst()
    names = [str(d) for d in hd.dof_names]
    i, j = names.index(w.damping_pair[0]), names.index(w.damping_pair[1])
    assert w.damping == chk.damping_error[i, j] < 0.01  # the heave pair, a real one
    assert w.damping_pair == (names[2], names[2])
    assert w.added_mass_pair == (names[2], names[2])
    assert "% at " in str(w) and "numerically zero pairs left out" in str(w)


def test_time_history_plot_gives_noise_a_floor(body):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from fost.plot import plot_time_history

    res = fost.simulate(body, fost.RegularWave(1.0, 9.0), 100.0, 0.05)
    surge_peak = np.abs(res.motion[:, 0]).max()
    assert np.abs(res.motion[:, 1]).max() < 1e-9 * surge_peak  # sway: numerical zero
    axes = plot_time_history(res, dofs=[0, 1], elevation=False)
    lo, hi = axes[1].get_ylim()
    assert hi - lo == pytest.approx(1e-3 * surge_peak, rel=1e-9)
    lo0, hi0 = axes[0].get_ylim()
    assert hi0 - lo0 > surge_peak  # the real signal keeps matplotlib's own range
    plt.close("all")


def test_study_warnings_print_above_the_bars_and_are_recorded(capsys):
    from fost.study.runner import _collect_warnings

    found: list[str] = []
    with _collect_warnings(found, progress=True):
        warnings.warn("kernel tail is steep", UserWarning, stacklevel=1)
        warnings.warn("kernel tail is steep", UserWarning, stacklevel=1)
        np.float64(1.0) / np.float64(0.0)  # numpy's RuntimeWarning: left out
    assert found == ["UserWarning: kernel tail is steep"]
    assert capsys.readouterr().err.count("warning: UserWarning: kernel tail is steep") == 1


def test_rao_time_domain_shows_progress(body, capsys):
    """The bar counts periods and says which single (Rust) run is going on: its period and
    steps, or for tank_model="kernel" the shooting and its steps per period."""
    fost.rao_time_domain(body, [8.0, 9.0], transient=50.0, n_fit=2, progress=True)
    err = capsys.readouterr().err
    assert "rao_time_domain" in err and "2.0/2" in err
    assert "T = 8 s: 1440 steps" in err  # (7 transient + 2 fitted periods) x 160 steps
    filled = fost.examples.fost_tank(0.4, "filled")
    fost.rao_time_domain(filled, [8.0], 0.05, dt=0.2, tank_model="kernel", n_fit=1, progress=True)
    assert "T = 8 s: shooting, 40 steps per period" in capsys.readouterr().err
