"""Mean drift of the solid and filled FOST (fost.study.drift, fost.plot.drift_coefficients)."""

from __future__ import annotations

import numpy as np
import pytest

import fost
import fost.plot
from fost.study.drift import drift_peaks, fost_drift_coefficients


@pytest.fixture(scope="module")
def fost_drift():  # type: ignore[no-untyped-def]
    from fost.examples import fost_hull

    if fost_hull(0.4).kochin_theta is None:
        pytest.skip(
            "the shipped fost_hull.nc holds no Kochin functions (regenerate it with "
            "scripts/fost_hull_bem.py)"
        )
    return fost_drift_coefficients(fill=0.4)


def test_solid_and_filled(fost_drift) -> None:  # type: ignore[no-untyped-def]
    da = fost_drift
    assert da.dims == ("case", "omega", "dof")
    assert list(da["case"].values) == ["solid", "filled"]
    surge = da.isel(dof=0)
    # head seas on a doubly symmetric hull: no sway force, no yaw moment (to rounding)
    assert float(np.abs(da.isel(dof=1)).max()) < 1e-6 * float(np.abs(surge).max())
    assert float(np.abs(da.isel(dof=2)).max()) < 1e-4 * float(np.abs(surge).max()) * 35.0
    # the cases share the hull: the drift differs only through the motions, and does
    diff = np.abs(surge.sel(case="filled") - surge.sel(case="solid"))
    assert float(diff.max()) > 0.05 * float(np.abs(surge).max())
    # both equal the body's own drift table used by the time domain
    from fost.examples import fost_tank

    body = fost_tank(0.4, case="filled")
    np.testing.assert_array_equal(body.drift_table(0.0)[:, 0], surge.sel(case="filled").values)
    peaks = drift_peaks(da)
    assert [p.case for p in peaks] == ["solid", "filled"]
    assert all(p.value == float(surge.sel(case=p.case).max()) for p in peaks)
    assert "kN/m^2" in str(peaks[0])


def test_plot(fost_drift) -> None:  # type: ignore[no-untyped-def]
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    axes = fost.plot.drift_coefficients(fost_drift)
    assert len(axes) == 2 and len(axes[0].lines) == 2
    assert "kN/m$^2$" in axes[0].get_ylabel() and axes[1].get_xlabel()
    plt.close("all")
