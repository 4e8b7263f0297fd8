"""Progress of one long run: the steps of a marching run, the one-period runs of a shooting
(``tank_model="kernel"``), reported from the core without holding the GIL in its loop."""

from __future__ import annotations

import time

import numpy as np
import pytest
from closed_form import hull6, kernel

import fost
import fost.examples
import fost.progress


@pytest.fixture(scope="module")
def filled():
    return fost.examples.fost_tank(0.4, "filled")


@pytest.fixture(scope="module")
def hull():
    hd, terms = hull6()
    return fost.Body(
        hd,
        kernel=kernel(terms, 6, np.arange(0, 60.0001, 0.05)),
        moorings=[fost.MooringStiffness(np.diag([2e5, 2e5, 0, 0, 0, 3e7]))],
    )


def _check(calls: list[tuple[int, int]]) -> None:
    """Reports were made, done never falls, never exceeds the total, and ends at it."""
    assert calls, "no progress reported"
    dones = [d for d, _ in calls]
    assert dones == sorted(dones), calls
    assert all(d <= t for d, t in calls), calls
    assert calls[-1][0] == calls[-1][1], calls


def _march(body: fost.Body) -> list[tuple[int, int]]:
    calls: list[tuple[int, int]] = []
    fost.simulate(
        body,
        fost.RegularWave(0.5, 9.0),
        2000.0,
        0.05,
        on_progress=lambda d, t: calls.append((d, t)),
    )
    return calls


def test_a_marching_run_reports_its_steps(filled):
    """40 000 steps: the count ends at the run's steps, out of that total."""
    calls = _march(filled)
    _check(calls)
    assert calls[-1] == (40000, 40000)
    assert {t for _, t in calls} == {40000}


@pytest.mark.resources
def test_a_marching_run_reports_while_it_runs(filled):
    """The 40 000 steps take about 0.7 s here (0.3 s on an idle core), the reports come every
    0.1 s: the count moves during the run, not only at its end."""
    calls = _march(filled)
    assert len(calls) >= 2 and 0 < calls[0][0] < 40000, calls


def test_a_shooting_run_reports_its_one_period_runs(filled):
    """The kernel model's run: the shooting's one-period runs (40 steps each: the first, one per
    unknown of the periodic state, at least N_P of them, one per Newton step) and the final run's
    80 steps, out of a total that may grow (the exact mooring geometry asks a second Newton
    step) and is reached at the end."""
    calls: list[tuple[int, int]] = []
    res = fost.simulate(
        filled,
        fost.RegularWave(0.05, 8.0),
        16.0,
        0.2,
        tank_model="kernel",
        second_order=None,
        on_progress=lambda d, t: calls.append((d, t)),
    )
    _check(calls)
    n_p, n_steps = 40, 80
    assert calls[-1][1] >= (n_p + 2) * n_p + n_steps
    assert (calls[-1][1] - n_steps) % n_p == 0  # whole one-period runs
    assert res.time.size == n_steps + 1


def test_simulate_shows_a_bar_of_steps(hull, capsys):
    fost.simulate(hull, fost.RegularWave(1.0, 9.0), 50.0, 0.05, progress=True)
    err = capsys.readouterr().err
    assert "simulate" in err and "1000/1000" in err and "step" in err


@pytest.mark.resources
def test_rao_time_domain_bar_moves_inside_each_period(filled, monkeypatch):
    """The per-period bar takes fractional values during a period's run (the shooting's, about
    0.8 s here: the reports come every 0.1 s)."""
    seen: list[float] = []
    call = fost.progress.ProgressBar.__call__

    def spy(self, done):  # type: ignore[no-untyped-def]
        seen.append(done)
        call(self, done)

    monkeypatch.setattr(fost.progress.ProgressBar, "__call__", spy)
    fost.rao_time_domain(filled, [8.0], 0.05, dt=0.2, tank_model="kernel", n_fit=1, progress=True)
    assert seen[-1] == 1
    assert any(0 < x < 1 for x in seen), seen
    assert seen == sorted(seen)


class _Stop(Exception):
    pass


def test_an_exception_from_the_progress_callback_stops_the_run(hull):
    """A callback that raises stops a 100-hour run at its first report (within 0.1 s) and its
    exception is raised (the path Ctrl-C takes too)."""

    def stop(done: int, total: int) -> None:
        raise _Stop(done, total)

    t0 = time.perf_counter()
    with pytest.raises(_Stop) as err:
        fost.simulate(hull, None, 3.6e5, 0.05, output_dt=100.0, on_progress=stop)
    assert time.perf_counter() - t0 < 30.0
    done, total = err.value.args
    assert total == 7_200_000 and 0 <= done < total


def test_the_prepared_system_says_whether_its_runs_start_periodic(filled):
    """The kernel model's system starts periodic (its load says so to the core); the modal and
    frozen ones, and the kernel model of a body without tanks, march. tank_model is checked in
    one place (fost.tank_models)."""
    assert filled.prepare(0.2, tank_model="kernel", wave_period=8.0).system.starts_periodic
    for model in ("modal", "frozen"):
        assert not filled.prepare(0.2, tank_model=model, wave_period=8.0).system.starts_periodic
    hd, terms = hull6()
    bare = fost.Body(hd, kernel=kernel(terms, 6, np.arange(0, 60.0001, 0.2)))
    assert not bare.prepare(0.2, tank_model="kernel").system.starts_periodic
    with pytest.raises(fost.InputError, match="expected 'modal', 'kernel' or 'frozen'"):
        fost.simulate(filled, fost.RegularWave(0.05, 8.0), 16.0, 0.2, tank_model="kernal")
    with pytest.raises(fost.InputError, match="regular waves"):
        filled.prepare(0.2, tank_model="kernel")


def test_a_fractional_bar_shows_a_fixed_point_count(capsys):
    with fost.progress.ProgressBar(2000, True, "periods", unit="period", fractional=True) as bar:
        bar(1234.56)
    err = capsys.readouterr().err
    assert "1234.6/2000" in err and "e+" not in err
