"""Ensembles: simulate_many and sweep equal single runs bit for bit; resumable sweeps; extremes."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from closed_form import hull6, kernel

import fost
from fost import _core


@pytest.fixture(scope="module")
def body():
    hd, terms = hull6()
    lines = [fost.MooringLine([10 * np.cos(a), 10 * np.sin(a), 0],
                              [110 * np.cos(a), 110 * np.sin(a), 0], 1e5, 1000.0)
             for a in np.deg2rad([45, 135, 225, 315])]
    return fost.Body(hd, kernel=kernel(terms, 6, np.arange(0, 60.0001, 0.05)), moorings=lines,
                     damping_ratio=[0.05, 0.05, 0, 0, 0, 0.05])


def _stats(res):
    return _core.summary(np.ascontiguousarray(res.coordinates), res.output_dt)


def test_simulate_many_equals_single_runs_bit_for_bit(body):
    waves = [fost.Jonswap(2.0, 8.0, seed=s) for s in range(3)]
    series = fost.simulate_many(body, waves, 120.0, 0.05, keep="series", progress=False)
    stats = fost.simulate_many(body, waves, 120.0, 0.05, progress=False)
    for k, w in enumerate(waves):
        single = fost.simulate(body, w, 120.0, 0.05)
        assert np.array_equal(series[k].motion, single.motion)
        assert np.array_equal(series[k].line_tensions, single.line_tensions)
        s = _stats(single)
        for j, name in enumerate(("max", "min", "mean", "std")):
            assert np.array_equal(stats[name].values[k], s[:, j])
        tens = _core.summary(np.ascontiguousarray(single.line_tensions), single.output_dt)
        assert np.array_equal(stats["tension_max"].values[k], tens[:, 0])
    assert list(stats["seed"].values) == [0, 1, 2]


def test_sweep_on_an_executor_resumes(body, tmp_path):
    cases = [dict(hs=1.5, tp=7.0), dict(hs=2.5, tp=9.0)]
    out = tmp_path / "sweep.nc"
    with ThreadPoolExecutor(2) as ex:
        ds = fost.sweep(cases, body=body, seeds=2, duration=60.0, dt=0.05, executor=ex, out=out)
    assert ds["max"].dims == ("case", "seed", "dof")
    single = fost.simulate(body, fost.Jonswap(2.5, 9.0, seed=1), 60.0, 0.05)
    assert np.array_equal(ds["std"].values[1, 1], _stats(single)[:, 3])
    assert list(ds["hs"].values) == [1.5, 2.5]
    # Resume: remove one finished part; only that one is run again.
    parts = sorted((tmp_path / "sweep.nc.parts").glob("*.nc"))
    assert len(parts) == 4
    stamps = {p.name: p.stat().st_mtime_ns for p in parts}
    parts[0].unlink()
    again = fost.sweep(cases, body=body, seeds=2, duration=60.0, dt=0.05, out=out)
    assert np.array_equal(again["max"].values, ds["max"].values)
    for p in parts[1:]:
        assert p.stat().st_mtime_ns == stamps[p.name]
    assert parts[0].is_file()


def test_sea_state_table_and_cli(body, tmp_path):
    table = tmp_path / "seas.csv"
    table.write_text("hs,tp,gamma,heading,probability\n1.0,6.0,2.0,0,0.3\n2.0,8.0,3.3,0,0.7\n")
    rows = fost.read_sea_states(table)
    assert rows[1] == dict(hs=2.0, tp=8.0, gamma=3.3, heading=0.0, probability=0.7)
    script = tmp_path / "body.py"
    script.write_text(
        "import sys, numpy as np\n"
        f"sys.path.insert(0, {str(__import__('pathlib').Path(__file__).parent)!r})\n"
        "import fost\nfrom closed_form import hull6, kernel\n"
        "hd, terms = hull6()\n"
        "body = fost.Body(hd, kernel=kernel(terms, 6, np.arange(0, 60.0001, 0.05)),\n"
        "    moorings=[fost.MooringStiffness(np.diag([2e5, 2e5, 0, 0, 0, 3e7]))])\n")
    from fost.cli import main

    out = tmp_path / "r.nc"
    assert main(["sweep", str(table), "--body", str(script), "--seeds", "2", "--duration",
                 "30", "--out", str(out)]) == 0
    import xarray as xr

    ds = xr.load_dataset(out, engine="h5netcdf")
    assert ds.sizes["case"] == 2 and ds.sizes["seed"] == 2
    assert list(ds["probability"].values) == [0.3, 0.7]


def test_gumbel_fit_recovers_its_distribution_and_rayleigh_formula():
    import scipy.stats

    x = scipy.stats.gumbel_r.rvs(10.0, 2.0, size=400, random_state=np.random.default_rng(1))
    ex = fost.gumbel_extremes(x, probability=0.9, n_boot=100)
    assert ex.location == pytest.approx(10.0, abs=0.3)
    assert ex.scale == pytest.approx(2.0, abs=0.2)
    assert ex.most_probable_ci[0] < 10.0 < ex.most_probable_ci[1]
    assert ex.percentile == pytest.approx(ex.location - ex.scale * np.log(-np.log(0.9)))
    # sigma sqrt(2 ln N): N = 10800 / 9 = 1200 up-crossings.
    assert fost.rayleigh_maximum(1.0, 9.0, 10800.0) == pytest.approx(np.sqrt(2 * np.log(1200)))


def test_dask_local_cluster_as_executor(body):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, distributed.Client(
            cluster) as client:
        ds = fost.sweep([dict(hs=1.0, tp=7.0)], body=body, seeds=2, duration=30.0, dt=0.05,
                        executor=client.get_executor())
    single = fost.simulate(body, fost.Jonswap(1.0, 7.0, seed=1), 30.0, 0.05)
    assert np.array_equal(ds["max"].values[0, 1], _stats(single)[:, 0])
