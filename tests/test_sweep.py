"""sweep: bit-for-bit with single runs, incremental NetCDF and resume, executors, tables, CLI."""

from __future__ import annotations

import concurrent.futures as cf
import pickle
import sys

import numpy as np
import pytest
from ensemble_helpers import moored_hull6, same_statistics

import fost

CASES = [
    dict(hs=2.0, tp=7.0),
    dict(hs=3.0, tp=9.0, gamma=2.0),
    dict(hs=1.5, tp=6.0, spectrum="pierson_moskowitz"),
]
KW = dict(seeds=[0, 5], duration=120.0, dt=0.1, progress=False)


@pytest.fixture(scope="module")
def body():
    return moored_hull6()


@pytest.fixture(scope="module")
def full(body):
    return fost.sweep(CASES, body=body, **KW)


class Recording(cf.Executor):
    """Runs each task at once and records its case."""

    def __init__(self):
        self.cases = []

    def submit(self, fn, *args, **kwargs):
        self.cases.append(args[1])
        pickle.dumps(args)  # what a process or cluster executor would send
        f = cf.Future()
        f.set_result(fn(*args, **kwargs))
        return f


def test_sweep_equals_single_runs(body, full):
    assert full.sizes["case"] == 3 and full.sizes["seed"] == 2
    assert full["done"].values.all()
    assert full["hs"].values.tolist() == [2.0, 3.0, 1.5]
    assert full["spectrum"].values.tolist() == ["jonswap", "jonswap", "pierson_moskowitz"]
    waves = {
        0: lambda s: fost.Jonswap(2.0, 7.0, seed=s),
        1: lambda s: fost.Jonswap(3.0, 9.0, gamma=2.0, seed=s),
        2: lambda s: fost.PiersonMoskowitz(1.5, 6.0, seed=s),
    }
    for c, make in waves.items():
        for k, s in enumerate([0, 5]):
            one = fost.simulate(body, make(s), 120.0, 0.1)
            same_statistics(full.isel(case=c, seed=k), one)


def test_interrupted_sweep_resumes_without_redoing_cases(body, full, tmp_path, monkeypatch):
    sweep_module = sys.modules["fost.sweep"]  # the module (fost.sweep is the function)

    out = tmp_path / "results.nc"
    real, calls = sweep_module.run_case, []

    def interrupted(*args):
        calls.append(args[1])
        if len(calls) == 2:
            raise KeyboardInterrupt  # Ctrl-C (or a killed job) during the second case
        return real(*args)

    monkeypatch.setattr(sweep_module, "run_case", interrupted)
    with pytest.raises(KeyboardInterrupt):
        fost.sweep(CASES, body=body, out=out, **KW)
    monkeypatch.setattr(sweep_module, "run_case", real)
    import xarray as xr

    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds["done"].values.tolist() == [True, False, False]
    second = Recording()
    res = fost.sweep(CASES, body=body, executor=second, out=out, **KW)
    assert [c["hs"] for c in second.cases] == [3.0, 1.5]
    assert res["done"].values.all()
    for name in ("max", "std", "tension_max", "tz"):
        assert np.array_equal(res[name].values, full[name].values, equal_nan=True), name
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert np.array_equal(ds["max"].values, full["max"].values)
    third = Recording()
    fost.sweep(CASES, body=body, executor=third, out=out, **KW)
    assert third.cases == []
    with pytest.raises(fost.InputError, match="another sweep"):
        fost.sweep(CASES, body=body, out=out, **{**KW, "seeds": [0, 6]})


def test_thread_pool_executor(body, full):
    with cf.ThreadPoolExecutor(2) as ex:
        res = fost.sweep(CASES, body=body, executor=ex, workers=1, **KW)
    assert np.array_equal(res["max"].values, full["max"].values)


def test_dask_local_cluster_of_two_workers(body, full):
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        res = fost.sweep(CASES, body=body, executor=client.get_executor(), **KW)
    assert np.array_equal(res["max"].values, full["max"].values)
    assert np.array_equal(res["tension_std"].values, full["tension_std"].values)


def test_sea_state_tables(tmp_path):
    p = tmp_path / "list.csv"
    p.write_text("# a list\nHs [m],Tp [s],probability,heading_deg\n2.0,7.0,3,90\n3.0,9.0,1,\n")
    t = fost.read_sea_states(p)
    assert t.hs.tolist() == [2.0, 3.0] and t.tp.tolist() == [7.0, 9.0]
    assert t.probability.tolist() == [0.75, 0.25]
    assert t.heading == pytest.approx([np.pi / 2, 0.0])
    assert t.gamma.tolist() == [3.3, 3.3]
    s = tmp_path / "scatter.csv"
    s.write_text("Hs\\Tp,6,8,10\n1.0,10,5,\n2.0,0,20,15\n")
    d = fost.read_sea_states(s)
    assert list(zip(d.hs, d.tp, strict=True)) == [(1.0, 6.0), (1.0, 8.0), (2.0, 8.0), (2.0, 10.0)]
    assert d.probability.sum() == pytest.approx(1.0) and d.probability[0] == 10 / 50
    bad = tmp_path / "bad.csv"
    bad.write_text("hs,tp\n2.0,seven\n")
    with pytest.raises(fost.ParseError, match="seven"):
        fost.read_sea_states(bad)
    with pytest.raises(fost.InputError, match="unknown keys"):
        fost.sweep([dict(hs=1.0, tp=5.0, period=3)], body=None, dt=0.1)


def test_cli_sweep(tmp_path, capsys):
    from fost.cli import main

    table = tmp_path / "table.csv"
    table.write_text("hs,tp\n2.0,7.0\n3.0,9.0\n")
    script = tmp_path / "body.py"
    here = str(__import__("pathlib").Path(__file__).parent)
    script.write_text(
        f"import sys\nsys.path.insert(0, {here!r})\n"
        "from ensemble_helpers import moored_hull6\nbody = moored_hull6()\n"
    )
    out = tmp_path / "results.nc"
    rc = main(
        [
            "sweep",
            str(table),
            "--body",
            str(script),
            "--seeds",
            "2",
            "--out",
            str(out),
            "--duration",
            "60",
            "--dt",
            "0.1",
            "--no-progress",
        ]
    )
    assert rc == 0 and out.exists()
    import xarray as xr

    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds.sizes["case"] == 2 and ds.sizes["seed"] == 2 and ds["done"].all()
        assert np.isnan(ds["probability"].values).all()
    assert "2 cases" in capsys.readouterr().out


def test_extreme_values_of_a_sweep(body):
    ds = fost.sweep(
        [dict(hs=2.0, tp=7.0), dict(hs=3.0, tp=9.0)],
        body=body,
        seeds=3,
        duration=100.0,
        dt=0.1,
        progress=False,
    )
    ev = fost.extreme_values(ds, method="moments", probability=0.95)
    assert ev["max_mpm"].dims == ("case", "dof")
    # sway in head seas: maxima without spread have the degenerate fit (value, scale 0)
    maxima = ds["max"].values
    flat = maxima.max(axis=1) == maxima.min(axis=1)
    assert flat.any()
    np.testing.assert_array_equal(ev["max_mpm"].values[flat], maxima[:, 0][flat])
    np.testing.assert_array_equal(ev["max_p"].values[flat], maxima[:, 0][flat])
    assert (ev["max_scale"].values[flat] == 0).all() and (ev["max_scale"].values[~flat] > 0).all()
    for c in range(2):
        f = fost.fit_gumbel(ds["max"].values[c, :, 2], method="moments")
        assert ev["max_mpm"].values[c, 2] == f.most_probable
        assert ev["max_p"].values[c, 2] == pytest.approx(f.quantile(0.95), rel=1e-14)
        r = fost.rayleigh_maximum(
            ds["std"].values[c, 0, 2], ds["velocity_std"].values[c, 0, 2], 100.0
        )
        assert ev["rayleigh_mpm"].values[c, 2] == pytest.approx(
            ds["mean"].values[c, 0, 2] + r.most_probable, rel=1e-14
        )
