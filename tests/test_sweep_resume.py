"""sweep resumes only its own file: a body fingerprint, and damaged files named and explained."""

from __future__ import annotations

import importlib
import subprocess
import sys

import numpy as np
import pytest
from ensemble_helpers import moored_hull6

import fost
from fost.fingerprint import fingerprint

CASES = [dict(hs=2.0, tp=7.0)]
KW = dict(seeds=[0], duration=20.0, dt=0.1, progress=False)


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep") / "s.nc"
    ds = fost.sweep(CASES, body=moored_hull6(), out=out, **KW)
    return out, ds


def test_fingerprint_same_body_same_digest_changed_number_other(written):
    a, b = moored_hull6(), moored_hull6()
    assert fingerprint(a) == fingerprint(b)
    m = b.mass.copy()
    m[0, 0] *= 1 + 1e-12
    b.mass = m
    assert fingerprint(a) != fingerprint(b)
    # the same in another process (no dependence on hash randomisation or addresses)
    code = (
        "import sys; sys.path.insert(0, 'tests'); from ensemble_helpers import moored_hull6;"
        "from fost.fingerprint import fingerprint; print(fingerprint(moored_hull6()))"
    )
    other = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        env={"PYTHONHASHSEED": "123", **__import__("os").environ},
    )
    assert other.stdout.strip() == fingerprint(moored_hull6())


def test_resume_same_body_runs_nothing(written, monkeypatch):
    out, ds = written
    assert len(ds.attrs["sweep_body"]) == 64 and ds.attrs["sweep_fost_version"]
    sw = importlib.import_module("fost.sweep")
    monkeypatch.setattr(sw, "run_case", lambda *a: pytest.fail("a finished case ran again"))
    again = fost.sweep(CASES, body=moored_hull6(), out=out, **KW)
    assert np.array_equal(again["max"].values, ds["max"].values)


def test_resume_refuses_another_body(written):
    out, _ = written
    other = moored_hull6()
    other.extra_stiffness = other.extra_stiffness + np.diag([1.0, 0, 0, 0, 0, 0])
    with pytest.raises(
        fost.InputError,
        match=r"s\.nc holds the results of another body "
        r"\(fingerprint [0-9a-f]{12}, this body's",
    ):
        fost.sweep(CASES, body=other, out=out, **KW)


def test_damaged_file_named_and_explained(written, tmp_path):
    out, _ = written
    cut = tmp_path / "cut.nc"
    cut.write_bytes(out.read_bytes()[:2000])
    with pytest.raises(
        fost.InputError,
        match=r"cut\.nc exists but cannot be read as a fost "
        r"sweep file .*move it away to start",
    ):
        fost.sweep(CASES, body=moored_hull6(), out=cut, **KW)


def test_fingerprint_unchanged_by_the_caches_a_run_fills():
    """A body's drift tables (filled by its first run) leave its fingerprint as it was."""
    import fost.examples

    body = fost.examples.fost_tank(0.4, "solid")
    before = fingerprint(body)
    assert body.drift_table(0.0) is not None and body._drift_cache
    assert fingerprint(body) == before == fingerprint(fost.examples.fost_tank(0.4, "solid"))
    body.linear_damping = body.linear_damping * 2.0  # a setting still counts
    assert fingerprint(body) != before
