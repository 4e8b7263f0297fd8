"""The shipped FOST hull coefficients (python/fost/data/fost_hull.nc) against physics, and the
Capytaine helpers that produced them (fost._bem_pitfalls, which scripts/fost_hull_bem.py calls
through fost.bem; skipped without capytaine)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from fost.errors import NumericalError
from fost.examples import fost_mass_properties

ROOT = Path(__file__).resolve().parents[1]
HULL = ROOT / "python" / "fost" / "data" / "fost_hull.nc"
DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")


@pytest.fixture(scope="module")
def ds() -> xr.Dataset:
    with xr.open_dataset(HULL, engine="h5netcdf") as d:
        d = d.load()
    for name in list(d.data_vars):
        if "complex" in d[name].dims:
            d[name] = d[name].sel(complex="re") + 1j * d[name].sel(complex="im")
    return d.drop_dims("complex").sel(influenced_dof=list(DOFS), radiating_dof=list(DOFS))


def _finite(ds):
    return ds.sel(omega=ds.omega[np.isfinite(ds.omega)])


def test_settings_are_recorded_and_match_the_loading(ds):
    p = fost_mass_properties(fill=float(ds.attrs["fill"]))
    assert ds.attrs["capytaine_version"].startswith("3.")
    assert float(ds.attrs["draft"]) == pytest.approx(p.draft, rel=1e-9)
    assert float(ds.attrs["water_depth_m"]) == 30.0
    assert 1.0 <= float(ds.attrs["panel_size_target"]) <= 2.0
    assert int(ds.attrs["lid_faces"]) > 0
    w = _finite(ds).omega.values
    assert 60 <= w.size <= 100 and w[-1] == pytest.approx(3.0)
    assert np.isinf(ds.omega.values).sum() == 1
    # the lowest frequency is the lowest one Capytaine's fit accepts (kh > 0.1), not below
    kh0 = float(ds.attrs["omega_min_kh"])
    assert 0.1 < kh0 < 0.3
    k = kh0 / 30.0
    assert w[0] == pytest.approx(math.sqrt(9.81 * k * math.tanh(kh0)), rel=1e-9)
    # the tightest Prony tolerance that worked, per frequency: Capytaine's default 1e-4 only
    # reaches the lowest k h; from 0.2 rad/s on it is 1e4 times tighter or better
    used = np.array(json.loads(ds.attrs["prony_tolerance_used_per_omega"]))
    assert used.size == w.size and used.max() <= 1e-4
    assert used[w >= 0.2].max() <= 1e-8
    # Delhommeau, not FinGreen3D (which returns NaN with a lid at z = 0); w = inf without lid
    assert ds.attrs["green_function"].startswith("Delhommeau")
    assert int(ds.attrs["omega_inf_solved_without_lid"]) == 1


def test_heave_added_mass_grows_as_omega_goes_to_zero(ds):
    """Finite depth: A33 grows without bound (logarithmically) as w -> 0, so the file carries no
    A(0); over the lowest frequencies A33 rises monotonically as w falls."""
    a33 = _finite(ds).added_mass.sel(influenced_dof="Heave", radiating_dof="Heave").values
    assert np.all(np.diff(a33[:6]) < 0)
    assert a33[0] > 1.5 * float(
        ds.added_mass.sel(omega=np.inf, influenced_dof="Heave", radiating_dof="Heave")
    )
    assert 0.0 not in ds.omega.values


def test_diagonal_damping_is_non_negative(ds):
    """B_ii >= 0 exactly after the script's clipping, and what it clipped was below 1 % of the
    DOF's peak (the script refuses to clip more)."""
    b = _finite(ds).radiation_damping.values
    for i in range(6):
        assert b[:, i, i].min() >= 0.0
    clipped = json.loads(ds.attrs["damping_clipped"])
    assert all(
        c["fraction_of_peak"] <= float(ds.attrs["negative_damping_tolerance"]) <= 0.01
        for c in clipped
    )


def test_damping_matrix_is_positive_semidefinite(ds):
    b = _finite(ds).radiation_damping.values
    scale = np.abs(b).max()
    for bk in b:
        assert np.linalg.eigvalsh(0.5 * (bk + bk.T)).min() >= -1e-3 * scale


def test_heave_excitation_tends_to_hydrostatic_force(ds):
    """X3 -> rho g A_wp as omega -> 0; and the Froude-Krylov part equals the exact box integral
    rho g cosh(k (h - T)) / cosh(k h) * B * 2 sin(k L / 2) / k (heading 0)."""
    rho, g, h, side = 1025.0, 9.81, 30.0, 35.0
    t = float(ds.attrs["draft"])
    f = _finite(ds)
    x3 = np.abs(f.excitation_force.sel(wave_direction=0.0, influenced_dof="Heave").values)
    ratio = x3 / (rho * g * side**2)
    assert ratio[0] == pytest.approx(1.0, abs=0.03)
    assert np.all(np.diff(ratio[:10]) < 0)  # approaches 1 from below as omega decreases
    k = f.wavenumber.values
    fk_exact = rho * g * np.cosh(k * (h - t)) / np.cosh(k * h) * side * 2 * np.sin(k * side / 2) / k
    fk = np.abs(f.Froude_Krylov_force.sel(wave_direction=0.0, influenced_dof="Heave").values)
    low = f.omega.values < 1.0
    np.testing.assert_allclose(fk[low], np.abs(fk_exact[low]), rtol=5e-3)


def test_added_mass_tends_to_its_infinite_frequency_value(ds):
    """Heave and pitch are within 2 % of A(inf) at 3 rad/s; surge, whose damping is still 9 % of
    its peak there (a deep wall-sided box), approaches A(inf) monotonically from below over the
    last third of the grid: the gap shrinks smoothly (a quadratic in omega) with scatter under
    0.3 % of A(inf) (no irregular-frequency spike; the scatter is the panel resolution)."""
    a = _finite(ds).added_mass.values
    a_inf = ds.added_mass.sel(omega=np.inf).values
    for i in (2, 4):
        assert abs(a[-1, i, i] / a_inf[i, i] - 1) < 0.02, DOFS[i]
    w = _finite(ds).omega.values[-30:]
    for i in (0, 2, 4):
        gap = a_inf[i, i] / a_inf[i, i] - a[-30:, i, i] / a_inf[i, i]
        fit = np.polyval(np.polyfit(w, gap, 2), w)
        assert gap.min() > 0 and np.all(np.diff(fit) < 0), DOFS[i]
        assert np.abs(gap - fit).max() < 3e-3, DOFS[i]


def test_infinite_frequency_added_mass_matches_the_method_of_images(ds):
    a_img = np.array(json.loads(ds.attrs["added_mass_inf_images"]))
    a_inf = ds.added_mass.sel(omega=np.inf).values
    for i in range(6):
        assert a_inf[i, i] == pytest.approx(a_img[i, i], rel=1e-3)


def test_box_symmetries(ds):
    a = ds.added_mass.values
    b = _finite(ds).radiation_damping.values
    for m in (a[np.isfinite(ds.omega.values)], b):
        scale = np.abs(m).max(axis=(1, 2))[:, None]
        np.testing.assert_allclose(m[:, 0, 0] / scale[:, 0], m[:, 1, 1] / scale[:, 0], atol=1e-5)
        np.testing.assert_allclose(m[:, 3, 3] / scale[:, 0], m[:, 4, 4] / scale[:, 0], atol=1e-5)
        np.testing.assert_allclose(m[:, 0, 4] / scale[:, 0], -m[:, 1, 3] / scale[:, 0], atol=1e-5)
        # uncoupled pairs of a doubly symmetric box vanish
        for i, j in ((0, 2), (0, 1), (2, 4), (2, 3), (0, 5), (2, 5)):
            np.testing.assert_allclose(m[:, i, j] / scale[:, 0], 0.0, atol=1e-5)
    x = _finite(ds).excitation_force
    x0 = x.sel(wave_direction=0.0).values
    x90 = x.sel(wave_direction=float(np.pi / 2)).values
    np.testing.assert_allclose(np.abs(x90[:, 1]), np.abs(x0[:, 0]), rtol=1e-5, atol=1.0)
    np.testing.assert_allclose(np.abs(x90[:, 3]), np.abs(x0[:, 4]), rtol=1e-5, atol=1.0)


def test_hydrostatics_and_mass_are_the_derived_loading(ds):
    p = fost_mass_properties(fill=float(ds.attrs["fill"]))
    np.testing.assert_allclose(ds.hydrostatic_stiffness.values, p.hydrostatic_matrix(), rtol=1e-12)
    np.testing.assert_allclose(ds.inertia_matrix.values, p.rigid_mass_matrix(), rtol=1e-12)
    # Capytaine's own panel quadrature of the same matrix agrees to its (dy^2/12) A_wp error
    c_capy = json.loads(ds.attrs["hydrostatic_stiffness_capytaine_diagonal"])
    assert c_capy[2] == pytest.approx(p.c33, rel=1e-9)
    assert c_capy[4] == pytest.approx(p.c55, rel=5e-3)


# --- the script's helpers (need capytaine) ---------------------------------------------------


@pytest.fixture(scope="module")
def bem():
    pytest.importorskip("capytaine")
    import capytaine as cpt

    import fost._bem_pitfalls as mod

    cpt.set_logging("ERROR")
    return mod


def test_dispersion_and_grid(bem):
    w = bem.omega_at_kh(0.5, 30.0)
    k = 0.5 / 30.0
    assert w**2 == pytest.approx(9.81 * k * math.tanh(0.5), rel=1e-12)


def test_image_series_satisfies_both_boundary_conditions(bem):
    """The images make G odd about z = 0 and even about z = -h (checked numerically)."""
    h, zeta = 30.0, -7.0
    imgs = [(0.0, False, 1)] + bem.image_series(h, 60)

    def g(x, z):
        zs = np.array([(-zeta if m else zeta) + s for s, m, _ in imgs])
        sg = np.array([sg for _, _, sg in imgs], dtype=float)
        return np.sum(sg / np.hypot(x, z - zs))

    assert abs(g(5.0, 0.0)) < 1e-12
    d = 1e-4
    dgdz = (g(5.0, -h + d) - g(5.0, -h - d)) / (2 * d)
    assert abs(dgdz) < 1e-6


def test_tight_prony_is_seeded_tight_and_restored(bem):
    import capytaine as cpt
    import capytaine.green_functions.delhommeau as dh
    import capytaine.tools.prony_decomposition as pd

    before = dh.find_best_exponential_decomposition, pd.RNG
    gf = cpt.Delhommeau()
    with bem.TightProny() as p1:
        r1 = gf.find_best_exponential_decomposition(2.0)
    with bem.TightProny() as p2:
        r2 = gf.find_best_exponential_decomposition(2.0)
    # The fit is not bitwise reproducible (the same tolerance and number of exponentials, but
    # amplitudes up to 28 % apart between calls in one process, single-threaded BLAS too: the
    # decomposition is ill-conditioned and numpy's SIMD sums vary in the last bit); the fitted
    # function, which is what the Green function uses, agrees far inside the fit tolerance.
    x = np.linspace(-0.1, 20.0, 2001)

    def fitted(r):
        lamda, a = r
        return (a[None, :] * np.exp(np.outer(x, lamda))).sum(axis=1)

    f1, f2 = fitted(r1), fitted(r2)
    assert np.abs(f1 - f2).max() < 1e-6 * np.abs(f1).max()  # measured: 3e-8
    assert p1.used == p2.used and p1.used[0][0] <= 1e-10
    assert (dh.find_best_exponential_decomposition, pd.RNG) == before
    with pytest.raises(NotImplementedError):  # Capytaine refuses kh <= 0.1
        gf.find_best_exponential_decomposition(0.1)
    assert 0.1 < bem.lowest_fittable_kh() < 0.3


def test_small_box_solve_clears_cache_and_images_agree(bem):
    """A coarse box: one frequency leaves no block-circulant matrices cached, and A33(inf) at
    finite depth from Capytaine (tight fit) equals the method of images."""
    import capytaine as cpt
    from capytaine.tools.block_circulant_matrices import NestedBlockCirculantMatrix

    mesh = cpt.mesh_parallelepiped(
        size=(10.0, 10.0, 4.0),
        center=(0.0, 0.0, -2.0),
        resolution=(4, 4, 2),
        missing_sides={"top"},
        reflection_symmetry=True,
    )
    body = cpt.FloatingBody(
        mesh=mesh,
        lid_mesh=mesh.generate_lid(z=0.0),
        dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0)),
    )
    solver = cpt.BEMSolver(green_function=cpt.Delhommeau())
    with bem.TightProny():
        solver.solve(
            cpt.RadiationProblem(body=body, omega=1.0, water_depth=15.0, radiating_dof="Heave"),
            keep_details=False,
        )
        bem.clear_block_circulant_cache()
        assert NestedBlockCirculantMatrix.to_BlockCirculantMatrix.cache_info().currsize == 0
        nolid = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0)))
        r = solver.solve(
            cpt.RadiationProblem(
                body=nolid, omega=np.inf, water_depth=15.0, rho=1025.0, radiating_dof="Heave"
            )
        )
    a_img = bem.added_mass_inf_images(mesh, 15.0, rho=1025.0)
    assert r.added_mass["Heave"] == pytest.approx(a_img[2, 2], rel=1e-3)


def test_damping_clip_notes_small_and_refuses_large(bem):
    w = np.array([1.0, 2.0, 3.0, np.inf])
    b = np.zeros((4, 6, 6))
    b[:, 2, 2] = [5.0, 1.0, -0.01, 0.0]
    b[:, 0, 0] = 1.0
    for i in (1, 3, 4, 5):
        b[:, i, i] = 1.0
    d = xr.Dataset(
        {"radiation_damping": (("omega", "influenced_dof", "radiating_dof"), b)},
        coords={"omega": w, "influenced_dof": list(DOFS), "radiating_dof": list(DOFS)},
    )
    notes = bem.clip_negative_damping(d, 0.01)
    assert notes == [{"dof": "Heave", "omega": 3.0, "value": -0.01, "fraction_of_peak": 0.002}]
    assert (
        float(d.radiation_damping.sel(omega=3.0, influenced_dof="Heave", radiating_dof="Heave"))
        == 0.0
    )
    d.radiation_damping.loc[
        {"omega": 2.0, "influenced_dof": "Heave", "radiating_dof": "Heave"}
    ] = -1.0
    with pytest.raises(NumericalError, match="not clipping"):
        bem.clip_negative_damping(d, 0.01)


def test_read_capytaine_reads_the_shipped_file():
    import fost
    import fost.data

    hd = fost.read_capytaine(fost.data.path("fost_hull.nc"))
    p = fost_mass_properties()
    assert hd.depth == 30.0 and hd.rho == 1025.0
    assert hd.dof_names[:6] == tuple(DOFS)
    assert hd.omega.size == 90 and hd.added_mass_inf is not None
    assert hd.added_mass_zero is None  # finite depth: A33 has no finite limit
    np.testing.assert_allclose(hd.hydrostatics, p.hydrostatic_matrix(), rtol=1e-12)
    np.testing.assert_allclose(hd.mass, p.rigid_mass_matrix(), rtol=1e-12)
    # fost's exp(+i w t): heave force in phase with the crest at low frequency
    x3 = hd.excitation[0, 0, 2]
    assert abs(np.angle(x3)) < 0.05


@pytest.mark.parametrize("fill", [0.2, 0.4, 0.6, 0.8])
def test_every_shipped_fill_is_at_its_equilibrium_draft(fill):
    """The hull files of the other fills: same settings, their own draft, same physics checks
    in brief (B_ii >= 0, A(inf) against the images, heave excitation -> rho g A_wp), and the
    Kochin functions on the stated grid (every fill drifts by its own motions)."""
    from fost.examples import fost_hull_name

    path = ROOT / "python" / "fost" / "data" / fost_hull_name(fill)
    with xr.open_dataset(path, engine="h5netcdf") as d:
        d = d.load()
    assert float(d.attrs["fill"]) == fill
    assert float(d.attrs["draft"]) == pytest.approx(fost_mass_properties(fill=fill).draft, rel=1e-9)
    fin = d.sel(omega=d.omega[np.isfinite(d.omega)])
    b = fin.radiation_damping.values
    assert all(b[:, i, i].min() >= 0 for i in range(6))
    a_img = np.array(json.loads(d.attrs["added_mass_inf_images"]))
    a_inf = d.added_mass.sel(omega=np.inf).values
    np.testing.assert_allclose(np.diag(a_inf), np.diag(a_img), rtol=1e-3)
    x = fin.excitation_force.sel(complex="re") + 1j * fin.excitation_force.sel(complex="im")
    x3 = abs(complex(x.sel(wave_direction=0.0, influenced_dof="Heave").values[0]))
    assert x3 / (1025 * 9.81 * 35**2) == pytest.approx(1.0, abs=0.03)
    assert int(d.sizes["theta"]) == 120
    kd = fin["kochin_diffraction"]
    assert np.isfinite(kd.values).all()


def test_kochin_functions_are_stored_on_the_stated_grid(ds):
    """Kochin functions of every problem on theta = 2 pi j / n (n = 120), NaN only at
    omega = inf; the box's symmetries hold (Capytaine solves it with both symmetry planes)."""
    if "theta" not in ds.dims:
        pytest.skip(
            "this fost_hull.nc holds no Kochin functions (regenerate it with "
            "scripts/fost_hull_bem.py)"
        )
    n = int(ds.sizes["theta"])
    assert n == 120
    np.testing.assert_allclose(ds["theta"].values, 2 * np.pi * np.arange(n) / n, atol=1e-12)
    assert str(n) in ds.attrs["kochin_theta_grid"]
    fin = _finite(ds)
    kd = fin["kochin_diffraction"].transpose("omega", "wave_direction", "theta").values
    kr = (
        fin["kochin_radiation"]
        .sel(radiating_dof=list(DOFS))
        .transpose("omega", "radiating_dof", "theta")
        .values
    )
    assert np.isfinite(kd).all() and np.isfinite(kr).all()
    assert np.isnan(ds["kochin_diffraction"].sel(omega=np.inf).values).all()
    heads = np.rad2deg(fin["wave_direction"].values)
    mirror = (-np.arange(n)) % n  # theta -> -theta
    diagonal = (n // 4 - np.arange(n)) % n  # theta -> pi/2 - theta
    h0 = kd[:, int(np.argmin(np.abs(heads)))]
    h45 = kd[:, int(np.argmin(np.abs(heads - 45)))]
    scale = np.abs(kd).max()
    assert np.abs(h0 - h0[:, mirror]).max() < 1e-6 * scale
    assert np.abs(h45 - h45[:, diagonal]).max() < 1e-6 * scale
    # surge radiates symmetrically in y, antisymmetrically in x: H1(-t) = H1(t) = -H1(pi - t)
    h1 = kr[:, 0]
    flip = (n // 2 - np.arange(n)) % n
    assert np.abs(h1 - h1[:, mirror]).max() < 1e-6 * np.abs(h1).max()
    assert np.abs(h1 + h1[:, flip]).max() < 1e-6 * np.abs(h1).max()
