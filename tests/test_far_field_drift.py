"""Far-field mean drift (``fost.drift_coefficients``, ``fost._core.far_field_drift``).

Checks, each against an answer computed independently of fost's formula:
- MacCamy and Fuchs' exact scattering by a bottom-mounted vertical cylinder: its Kochin function
  in closed form gives the drift of the momentum balance (Longuet-Higgins 1977) as a Bessel
  series; fost's quadrature equals it to 1e-10 (finite and infinite depth), and the series
  tends to Havelock's (1940) short-wave limit (2/3) rho g a;
- Capytaine 3.0.0's ``far_field_mean_drift_force`` on the same dataset and RAO (a barge, stored
  in ``tests/data/far_field_drift`` by ``scripts/make_far_field_drift_reference.py``; live when
  Capytaine is importable);
- a Capytaine BEM run of the cylinder against the closed form (live only);
- the short-wave wall limit rho g B / 2 of the fixed FOST hull (shipped data).
"""

from __future__ import annotations

import functools
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
import scipy.special as sp

import fost
from fost import _core

DATA = Path(__file__).parent / "data" / "far_field_drift"
RHO, G = 1025.0, 9.81


# ------------------------------------------------------------------ MacCamy-Fuchs closed form
def wave_number(w: float, depth: float) -> float:
    k = w * w / G
    if math.isinf(depth):
        return k
    for _ in range(100):
        f = G * k * math.tanh(k * depth) - w * w
        df = G * math.tanh(k * depth) + G * k * depth / math.cosh(k * depth) ** 2
        k -= f / df
    return k


def mf_amplitudes(ka: float, n_max: int) -> np.ndarray:
    """a_n of the far-field amplitude A(theta) = sum a_n cos(n theta) of MacCamy-Fuchs.

    Scattered elevation eta_s = sum eps_n i^n (-J_n'(ka) / H_n'(ka)) H_n(kr) cos(n theta)
    (exp(-i w t), H = H^(1); MacCamy & Fuchs 1954), so that far away
    eta_s ~ A(theta) sqrt(2 / (pi k r)) exp(i (k r - pi / 4)), a_n = -eps_n J_n' / H_n'.
    """
    n = np.arange(n_max + 2)
    eps = np.where(n == 0, 1.0, 2.0)
    return -eps * sp.jvp(n, ka) / sp.h1vp(n, ka)


def mf_drift_series(ka: float, a: float, depth: float) -> float:
    """Mean surge drift (N/m^2) of the fixed cylinder: (rho g Cg / (pi k C)) int |A|^2 (1 - cos).

    Momentum flux = energy flux / phase speed (Longuet-Higgins 1977); for a body that absorbs
    nothing the optical theorem turns the interference term into int |A|^2 cos(beta).
    The integrals by orthogonality: int cos(n t) cos(m t) = pi (1 + delta_n0) delta_nm and
    cos(n t) cos(t) = (cos((n + 1) t) + cos(|n - 1| t)) / 2.
    """
    k = ka / a
    n_max = int(ka) + 40
    an = mf_amplitudes(ka, n_max)
    norm = np.where(np.arange(an.size) == 0, 2 * np.pi, np.pi)
    i0 = float(np.sum(np.abs(an) ** 2 * norm))
    i1 = 0.0
    for n in range(n_max + 1):
        for p in (n + 1, abs(n - 1)):
            i1 += 0.5 * float((an[n] * np.conj(an[p])).real) * norm[p]
    kh = k * depth
    cg_c = 0.5 if math.isinf(depth) else 0.5 * (1 + 2 * kh / math.sinh(2 * kh))
    return RHO * G * cg_c / (math.pi * k) * (i0 - i1)


def mf_kochin_fost(
    ka: float, a: float, depth: float, theta: np.ndarray
) -> tuple[float, np.ndarray]:
    """(omega, fost-convention Kochin function) of the MacCamy-Fuchs cylinder on ``theta``.

    Capytaine's Kochin function H relates to the far-field amplitude by
    A = (2 pi w X / g) H, X = k / (tanh kh + kh / cosh^2 kh) (k in deep water) (see
    ``rust/fost-core/src/far_field_drift.rs``; checked against a BEM run below); fost stores
    conj(H).
    """
    k = ka / a
    w = math.sqrt(G * k * (1.0 if math.isinf(depth) else math.tanh(k * depth)))
    kh = k * depth
    x = k if math.isinf(depth) else k / (math.tanh(kh) + kh / math.cosh(kh) ** 2)
    an = mf_amplitudes(ka, int(ka) + 40)
    amp = an @ np.cos(np.outer(np.arange(an.size), theta))
    h_capy = amp * G / (2 * math.pi * w * x)
    return w, np.conj(h_capy)


def fixed_drift(
    w: float, theta: np.ndarray, h_fost: np.ndarray, depth: float, heading: float = 0.0
) -> np.ndarray:
    """Drift (3,) of a fixed body (no motion) from its diffraction Kochin function."""
    out = _core.far_field_drift(
        np.array([w]),
        heading,
        theta,
        h_fost[None, :].astype(complex),
        np.zeros((1, 1, theta.size), complex),
        np.zeros((1, 1), complex),
        RHO,
        G,
        depth,
    )
    return out[0]


@pytest.mark.parametrize(
    ("ka", "kh"), [(0.5, 1.0), (1.5, 1.0), (3.0, 0.6), (1.5, math.inf), (6.0, math.inf)]
)
def test_cylinder_closed_form(ka: float, kh: float) -> None:
    a = 1.0
    depth = kh * a / ka if math.isfinite(kh) else math.inf
    theta = 2 * np.pi * np.arange(128) / 128
    w, h = mf_kochin_fost(ka, a, depth, theta)
    got = fixed_drift(w, theta, h, depth)
    want = mf_drift_series(ka, a, depth)
    assert got[0] == pytest.approx(want, rel=1e-10)
    assert abs(got[1]) < 1e-10 * want and abs(got[2]) < 1e-10 * want * a
    # the same cylinder, waves from 90 deg: the drift turns with them
    h90 = np.roll(h, 32)  # H(theta - pi/2) on the grid
    got90 = fixed_drift(w, theta, h90, depth, heading=np.pi / 2)
    assert got90[1] == pytest.approx(want, rel=1e-10)
    assert abs(got90[0]) < 1e-10 * want


def test_cylinder_short_wave_limit() -> None:
    """Havelock (1940): the drift of a vertical cylinder tends to (2/3) rho g a in short waves
    (the reflection of the illuminated half, (1/2) rho g int cos^3 over -pi/2..pi/2)."""
    limit = 2 / 3 * RHO * G * 1.0
    errs = [abs(mf_drift_series(ka, 1.0, math.inf) / limit - 1) for ka in (20.0, 60.0, 150.0)]
    assert errs[0] < 1e-2 and errs[1] < 3e-3 and errs[2] < 1e-3
    assert errs[0] > errs[1] > errs[2]


# ------------------------------------------------------------------ Capytaine's formula
@functools.cache
def _barge(tag: str) -> tuple[fost.HydroData, object]:
    import xarray as xr

    from fost.io.capytaine import merge_complex

    hd = fost.read_capytaine(DATA / f"barge_{tag}.nc")
    with xr.open_dataset(DATA / f"barge_{tag}.nc", engine="h5netcdf") as ds:
        ref = merge_complex(ds.load())
    return hd, ref


def _capytaine_reference(ref, name: str, depth: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Capytaine's drift (n_w, n_heading, 3) with fost's finite-depth coefficients.

    Capytaine 3.0.0 uses c1 = 2 pi rho w and c2 = 2 pi rho k nu^2 / (h (k^2 - nu^2) + nu) at
    finite depth, fost c1 / tanh(kh) and c2 / tanh^2(kh) (MacCamy-Fuchs test above). The
    reference file holds F(H) and F(2H), so the term linear in H, T1 = 2 F(H) - F(2H) / 2,
    and the quadratic one, T2 = (F(2H) - 2 F(H)) / 2, can each be scaled.
    """
    f1 = ref[name].values
    if math.isinf(depth):
        return f1
    f2 = ref[name + "_x2"].values
    t2 = (f2 - 2 * f1) / 2
    t1 = f1 - t2
    th = np.tanh(ref["wavenumber"].values * depth)[:, None, None]
    return t1 / th + t2 / th**2


def _compare(got: np.ndarray, want: np.ndarray, rtol: tuple[float, float, float]) -> None:
    """Per DOF, |got - want| <= rtol * max|want| over frequencies and headings."""
    for c, tol in enumerate(rtol):
        scale = np.abs(want[..., c]).max()
        err = np.abs(got[..., c] - want[..., c]).max()
        assert err <= tol * scale, (c, err / scale)


@pytest.mark.parametrize("tag", ["deep", "h15"])
@pytest.mark.parametrize("moored", [False, True])
def test_matches_capytaine_stored(tag: str, moored: bool) -> None:
    """Same dataset, same RAO: surge and sway to 1e-9 of their largest value (the same
    trapezoidal sums), yaw to 1e-3 (Capytaine's central-difference derivative on its 0.5 deg
    grid against fost's spectral one on the stored 5 deg grid)."""
    hd, ref = _barge(tag)
    kw = {}
    if moored:
        kw = {
            "stiffness": ref["extra_stiffness"].values,
            "linear_damping": ref["extra_damping"].values,
        }
    body = fost.Body(hd, **kw)
    got = np.stack([fost.drift_coefficients(body, heading=b).values for b in hd.headings], axis=1)
    name = "capytaine_drift_moored" if moored else "capytaine_drift"
    want = _capytaine_reference(ref, name, hd.depth)
    _compare(got, want, (1e-9, 1e-9, 1e-3))
    # the moorings and damping change the drift (near the soft modes by orders of magnitude):
    # the check above is not blind to the RAO
    if moored:
        free = _capytaine_reference(ref, "capytaine_drift", hd.depth)
        assert (np.abs(free - want)[..., 0] > 0.5 * np.abs(want[..., 0])).any()


@pytest.mark.slow
def test_matches_capytaine_live() -> None:
    """Capytaine 3.0.0 run here on a small sphere in deep water: fost equals its
    far_field_mean_drift_force in surge and sway to 1e-9 and in yaw to 1e-3 (0.5 deg grid)."""
    cpt = pytest.importorskip("capytaine")
    import xarray as xr
    from capytaine.post_pro import far_field_mean_drift_force, rao

    cpt.set_logging("ERROR")
    mesh = cpt.mesh_sphere(radius=2.0, center=(0.5, -0.3, 0.0), resolution=(8, 16)).immersed_part()
    body = cpt.FloatingBody(
        mesh=mesh,
        dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0)),
        center_of_mass=(0.5, -0.3, -0.5),
    )
    body.mass = body.disp_mass(rho=RHO)
    n = 360
    theta = np.concatenate([[-2 * np.pi / n], 2 * np.pi * np.arange(n + 1) / n])
    omega = np.array([1.2])
    heading = np.deg2rad([20.0, 50.0])
    test = xr.Dataset(
        coords={
            "omega": omega,
            "wave_direction": heading,
            "radiating_dof": list(fost.DOF_NAMES),
            "water_depth": [np.inf],
            "rho": [RHO],
            "g": [G],
            "theta": theta,
        }
    )
    ds = cpt.BEMSolver().fill_dataset(test, body, progress_bar=False)
    ds["hydrostatic_stiffness"] = body.compute_hydrostatic_stiffness(rho=RHO, g=G)
    ds["inertia_matrix"] = body.compute_rigid_body_inertia(rho=RHO)
    f = far_field_mean_drift_force(rao(ds), ds)
    want = np.stack(
        [
            np.stack([f[c].values[:, i, i].real for i in range(2)], axis=1)
            for c in ("drift_force_surge", "drift_force_sway", "drift_force_yaw")
        ],
        axis=-1,
    )
    hd = fost.read_capytaine(ds.isel(theta=slice(1, n + 1)))
    body = fost.Body(hd)
    got = np.stack(
        [fost.drift_coefficients(body, heading=float(b)).values for b in heading], axis=1
    )
    _compare(got, want, (1e-9, 1e-9, 1e-3))


@pytest.mark.slow
def test_cylinder_bem_matches_closed_form() -> None:
    """Capytaine's Kochin function of a bottom-mounted cylinder (ka = 1.5, kh = 1, 48 x 6
    panels) through fost's formula against MacCamy-Fuchs: 3 % (the mesh); Capytaine's own
    finite-depth coefficients give 20 % less."""
    cpt = pytest.importorskip("capytaine")
    cpt.set_logging("ERROR")
    a, ka, kh = 1.0, 1.5, 1.0
    k = ka / a
    depth = kh / k
    w = math.sqrt(G * k * math.tanh(kh))
    mesh = cpt.mesh_vertical_cylinder(
        length=depth, radius=a, center=(0, 0, -depth / 2), resolution=(0, 48, 6)
    )
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs())
    pb = cpt.DiffractionProblem(
        body=body, omega=w, water_depth=depth, rho=RHO, g=G, wave_direction=0.0
    )
    res = cpt.BEMSolver().solve(pb, keep_details=True)
    theta = 2 * np.pi * np.arange(120) / 120
    h = np.conj(cpt.post_pro.compute_kochin(res, theta))
    got = fixed_drift(w, theta, h, depth)[0]
    want = mf_drift_series(ka, a, depth)
    assert got == pytest.approx(want, rel=0.03)
    # the far-field amplitude itself (normalisation of mf_kochin_fost): 3 %
    _, h_exact = mf_kochin_fost(ka, a, depth, theta)
    assert np.abs(h - h_exact).max() < 0.03 * np.abs(h_exact).max()


def _radiated_power_ratio(hd: fost.HydroData, dofs: tuple[int, ...]) -> np.ndarray:
    """B_jj (data) over the damping implied by the radiation Kochin function, (n_w, len(dofs)).

    A motion xi_j radiates the mean power (1/2) B_jj w^2 |xi|^2 (Newman 1977, sec. 6.18); the
    far-field wave carries rho g Cg |A_j|^2 / (pi k) |xi|^2 through a large circle, with
    A_j = (2 pi w X / g) H_j, so B_jj = 2 c2 int |H_j|^2 dtheta / (w k) with fost's c2 (the
    same c2 as the drift's quadratic term; Capytaine 3.0.0's is tanh^2(kh) smaller).
    """
    d = 2 * np.pi / hd.kochin_theta.size
    out = np.zeros((hd.omega.size, len(dofs)))
    for q, w in enumerate(hd.omega):
        k = wave_number(float(w), hd.depth)
        nu = w * w / G
        if math.isinf(hd.depth):
            c2 = 2 * np.pi * hd.rho * k * k
        else:
            c2 = 2 * np.pi * hd.rho * k**3 / (hd.depth * (k * k - nu * nu) + nu)
        for c, j in enumerate(dofs):
            energy = 2 * c2 * np.sum(np.abs(hd.kochin_radiation[q, j]) ** 2) * d / (w * k)
            out[q, c] = hd.damping[q, j, j] / energy
    return out


@pytest.mark.parametrize("tag", ["deep", "h15"])
def test_radiation_kochin_carries_the_damping(tag: str) -> None:
    """Energy: the barge's surge, heave and pitch damping equal the power their Kochin
    functions radiate within 7 % (the 1 m mesh: the ratio is the same, to 3 %, in deep water and
    at 15 m depth, where Capytaine's finite-depth c2 would give 13 % of it at 0.3 rad/s)."""
    hd, _ = _barge(tag)
    r = _radiated_power_ratio(hd, (0, 2, 4))
    assert np.abs(r - 1).max() < 0.07
    deep = _radiated_power_ratio(_barge("deep")[0], (0, 2, 4))
    assert np.abs(r / deep - 1).max() < 0.03


# ------------------------------------------------------------------ body integration
def _barge_body(**kw: object) -> fost.Body:
    hd, _ = _barge("deep")
    return fost.Body(hd, **kw)  # type: ignore[arg-type]


def test_drift_table_is_the_own_drift() -> None:
    body = _barge_body()
    assert body.drift_source() == "own"
    for b in body.hydro.headings:
        d = fost.drift_coefficients(body, heading=float(b))
        table = body.drift_table(float(b))
        assert table is not None and table.shape == (body.hydro.omega.size, 6)
        np.testing.assert_array_equal(table[:, [0, 1, 5]], d.values)
        assert not table[:, 2:5].any()
    assert len(body._drift_cache) == 2
    # labelled, in the DOF names of the data
    d = fost.drift_coefficients(body, heading=0.0)
    assert d.dims == ("omega", "dof")
    assert list(d["dof"].values) == [body.hydro.dof_names[i] for i in (0, 1, 5)]


def test_drift_between_headings_and_frequencies() -> None:
    body = _barge_body()
    h = body.hydro.headings
    mid = 0.5 * (h[0] + h[1])
    np.testing.assert_allclose(
        fost.drift_coefficients(body, heading=float(mid)).values,
        0.5
        * (
            fost.drift_coefficients(body, heading=float(h[0])).values
            + fost.drift_coefficients(body, heading=float(h[1])).values
        ),
        rtol=1e-12,
    )
    w = body.hydro.omega
    wm = np.array([0.5 * (w[2] + w[3])])
    d = fost.drift_coefficients(body, omega=wm, heading=float(h[1])).values
    full = fost.drift_coefficients(body, heading=float(h[1])).values
    np.testing.assert_allclose(d[0], 0.5 * (full[2] + full[3]), rtol=1e-12)
    with pytest.raises(fost.InputError, match="omega"):
        fost.drift_coefficients(body, omega=[10.0])


def test_yaw_about_the_reference_point() -> None:
    """Mz about the body's reference point (x_r, y_r): Mz_0 - (x_r Fy - y_r Fx)."""
    import dataclasses

    hd, _ = _barge("deep")
    body0 = fost.Body(hd)
    d0 = fost.drift_coefficients(body0, heading=float(hd.headings[1])).values
    moved = dataclasses.replace(hd, reference_points=np.array([[2.0, -1.0, 0.0]]))
    d1 = fost.drift_coefficients(fost.Body(moved), heading=float(hd.headings[1])).values
    np.testing.assert_allclose(d1[:, :2], d0[:, :2], rtol=1e-13)
    np.testing.assert_allclose(
        d1[:, 2],
        d0[:, 2] - (2.0 * d0[:, 1] + 1.0 * d0[:, 0]),
        rtol=1e-12,
        atol=1e-12 * np.abs(d0[:, 2]).max(),
    )


def test_drift_option_and_warning() -> None:
    hd, _ = _barge("deep")
    no_kochin = fost.HydroData(
        omega=hd.omega,
        added_mass=hd.added_mass,
        damping=hd.damping,
        excitation=hd.excitation,
        headings=hd.headings,
        hydrostatics=hd.hydrostatics,
        mass=hd.mass,
        rho=hd.rho,
        g=hd.g,
        depth=hd.depth,
        drift=np.ones((hd.omega.size, hd.headings.size, 6)),
    )
    with pytest.raises(fost.InputError, match="Kochin"):
        fost.Body(no_kochin, drift="own").drift_table(0.0)
    with pytest.raises(fost.InputError, match="drift"):
        fost.Body(hd, drift="near")
    # 'auto' falls back to the file's drift: silent for the free hull...
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert fost.Body(no_kochin).drift_table(0.0)[0, 0] == 1.0
        assert fost.Body(no_kochin, drift="file", stiffness=np.eye(6)).drift_table(0.0)[0, 0] == 1.0
    # ... and warns once for a body whose motions differ from the BEM run's
    moored = fost.Body(no_kochin, stiffness=np.eye(6))
    with pytest.warns(UserWarning, match="moorings"):
        moored.drift_table(0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        moored.drift_table(0.0)
    # the file's drift on demand even where Kochin functions exist
    with_file = fost.HydroData(**{**_fields(hd), "drift": np.ones((hd.omega.size, 2, 6))})
    assert fost.Body(with_file, drift="file").drift_table(0.0)[0, 0] == 1.0
    assert fost.Body(with_file).drift_source() == "own"


def _fields(hd: fost.HydroData) -> dict:
    import dataclasses

    return {f.name: getattr(hd, f.name) for f in dataclasses.fields(hd)}


def test_bad_input_names_the_field() -> None:
    theta = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    with pytest.raises(fost.InputError, match="theta"):
        _core.far_field_drift(
            np.array([1.0]),
            0.0,
            theta,
            np.zeros((1, 5), complex),
            np.zeros((1, 1, 5), complex),
            np.zeros((1, 1), complex),
            RHO,
            G,
            math.inf,
        )
    theta = 2 * np.pi * np.arange(8) / 8
    kd = np.zeros((1, 8), complex)
    kd[0, 2] = np.nan
    with pytest.raises(fost.InputError, match="theta index 2"):
        _core.far_field_drift(
            np.array([1.0]),
            0.0,
            theta,
            kd,
            np.zeros((1, 1, 8), complex),
            np.zeros((1, 1), complex),
            RHO,
            G,
            math.inf,
        )


# ------------------------------------------------------------------ short-wave wall limit
def test_fixed_fost_hull_tends_to_the_wall_limit() -> None:
    """A fixed wall-sided body in short waves reflects like a wall: each illuminated face of
    length L at incidence angle a (between the wave direction and the face) takes
    (1/2) rho g sin^2(a) L along its normal (Faltinsen 1990, ch. 5). The FOST (35 m square):
    head seas D -> rho g B / 2 in surge; 45 deg: rho g B / 4 in surge and in sway. From the
    shipped hull's diffraction Kochin functions (motions zero), on the band where the mesh
    resolves the waves (1.2 rad/s, k B = 5, up to the frequency where its 1.5 m panels reach
    a wavelength / 8, 2.27 rad/s): the drift oscillates about the limit by the interference of
    the faces' reflection with the diffraction at the corners (+-5 % here, measured), so each
    value lies within 7 % of it and the band's mean within 4 %. (Above 2.27 rad/s the panels
    under-resolve the waves and the head-sea value sinks to -6 % at 3 rad/s.)"""
    from fost.examples import fost_hull

    hd = fost_hull(0.4)
    if hd.kochin_theta is None:
        pytest.skip(
            "the shipped fost_hull.nc holds no Kochin functions (regenerate it with "
            "scripts/fost_hull_bem.py)"
        )
    b = 35.0
    w = hd.omega
    n = hd.n_dof
    zero_rad = np.zeros((w.size, n, hd.kochin_theta.size), complex)
    zero_x = np.zeros((w.size, n), complex)
    out = {}
    for k, beta in enumerate(hd.headings):
        out[round(float(np.rad2deg(beta)))] = _core.far_field_drift(
            w,
            float(beta),
            hd.kochin_theta,
            np.ascontiguousarray(hd.kochin_diffraction[:, k]),
            zero_rad,
            zero_x,
            hd.rho,
            hd.g,
            hd.depth,
        )
    wall = hd.rho * hd.g * b / 2
    head = out[0][:, 0] / wall
    oblique = out[45][:, :2] / (wall / 2)
    lam = 2 * np.pi * hd.g / w**2  # deep water at these k h (> 5)
    band = (w > 1.2) & (lam / 8 >= 1.5)
    assert band.sum() >= 25
    for r in (head[band], oblique[band, 0], oblique[band, 1]):
        assert np.abs(r - 1).max() < 0.07
        assert abs(r.mean() - 1) < 0.04
    # and long waves pass the body: far below the limit at k B < 1
    assert head[w < 0.15].max() < 0.02
