"""fost.bem and ``fost bem``: Capytaine runs of a box, a cylinder and a mesh file, against closed
forms and against Capytaine called directly (coarse meshes, a few frequencies: seconds)."""

from __future__ import annotations

import json
import math
import sys

import numpy as np
import pytest

from fost.errors import InputError, ValidityWarning

RHO, G = 1025.0, 9.81


def test_missing_capytaine_names_the_extra(monkeypatch):
    import fost.bem as fb

    monkeypatch.setitem(sys.modules, "capytaine", None)  # import capytaine -> ImportError
    with pytest.raises(fb.MissingDependencyError, match=r"pip install 'fost\[bem\]'"):
        fb.solve(fb.Box(10, 6, 3), cog_z=-1.0)
    assert issubclass(fb.MissingDependencyError, ImportError)


def test_wavenumber_solves_the_dispersion_relation():
    from fost.bem import wavenumber

    for w in (0.05, 0.3, 1.0, 3.0):
        for h in (5.0, 30.0, 1000.0):
            k = wavenumber(w, h, G)
            assert G * k * math.tanh(k * h) == pytest.approx(w**2, rel=1e-13)
        assert wavenumber(w, math.inf, G) == w**2 / G


def test_panel_counts():
    from fost.bem import box_resolution, cylinder_resolution, kochin_theta

    assert box_resolution(35.0, 35.0, 12.9, 1.5) == (24, 24, 9)
    assert box_resolution(10.0, 3.0, 2.0, 4.0) == (4, 2, 1)  # even for the symmetry planes
    nr, nth, nz = cylinder_resolution(4.0, 3.0, 1.0)
    assert (nr, nz) == (4, 3) and nth % 4 == 0 and nth >= 2 * math.pi * 4
    np.testing.assert_allclose(kochin_theta(8), np.arange(8) * np.pi / 4, atol=0)
    with pytest.raises(InputError, match="at least 8"):
        kochin_theta(4)


# --- with capytaine -------------------------------------------------------------------------


@pytest.fixture(scope="module")
def cpt():
    return pytest.importorskip("capytaine")


def _solve(hull, **kw):
    import fost.bem as fb

    opts = dict(n_omega=3, omega_max=1.0, headings_deg=[0.0], n_theta=8)
    opts.update(kw)
    return fb.solve(hull, **opts)


def test_bad_inputs_are_named(cpt, tmp_path):
    import fost.bem as fb

    with pytest.raises(InputError, match="box draft"):
        _solve(fb.Box(10, 6, -3), cog_z=-1.0)
    with pytest.raises(InputError, match="sea floor"):
        _solve(fb.Box(10, 6, 3), cog_z=-1.0, depth=2.0)
    with pytest.raises(InputError, match="omega_min = 0.9 must be below omega_max"):
        _solve(fb.Box(10, 6, 3), cog_z=-1.0, omega_min=0.9, omega_max=0.5)
    with pytest.raises(InputError, match="no such mesh file"):
        _solve(fb.MeshFile(tmp_path / "none.gdf"), cog_z=-1.0)
    (tmp_path / "bad.gdf").write_text("not a mesh\n")
    with pytest.raises(InputError, match="Capytaine cannot read this mesh"):
        _solve(fb.MeshFile(tmp_path / "bad.gdf"), cog_z=-1.0)
    with pytest.raises(InputError, match="radii_of_gyration"):
        _solve(fb.Box(4, 4, 2), cog_z=-1.0, panel=2.0, radii_of_gyration=[1.0, 2.0])


def test_finite_depth_frequency_floor_is_the_fit_limit(cpt, monkeypatch):
    """At finite depth the grid starts at the lowest k h Capytaine's Prony fit works at (about
    0.15; ``lowest_fittable_kh`` is itself tested in test_fost_hull_data.py, and stubbed here
    with its value to save its 13 s scan); a lower omega_min is refused with that frequency in
    the message."""
    import fost._bem_pitfalls as pit
    import fost.bem as fb
    from fost._bem_pitfalls import omega_at_kh

    kh0 = 0.14
    monkeypatch.setattr(pit, "lowest_fittable_kh", lambda: kh0)
    floor = omega_at_kh(kh0, 30.0)
    with pytest.raises(InputError, match=rf"omega_min >= {floor:.4g}"):
        _solve(fb.Box(10, 6, 3), cog_z=-1.0, depth=30.0, omega_min=0.5 * floor)
    grid, kh = fb._omega_grid(30.0, G, None, 3.0, 10)
    assert kh == kh0 and grid[0] == pytest.approx(max(0.05, floor), rel=1e-12)
    grid, kh = fb._omega_grid(math.inf, G, None, 3.0, 10)
    assert kh is None and grid[0] == 0.05 and grid[-1] == 3.0


@pytest.fixture(scope="module")
def box(cpt):
    """A 10 m x 6 m box at 3 m draft in deep water, 2 m panels, lid, 3 frequencies."""
    import fost.bem as fb

    return _solve(fb.Box(10.0, 6.0, 3.0), cog_z=-1.0, panel=2.0)


def test_box_hydrostatics_and_mass_in_closed_form(box):
    """C33 = rho g L B, C44 = rho g (L B^3 / 12 + V z_B) - m g z_G, C55 likewise with B L^3 / 12,
    m = rho V; Capytaine's panel integrals give C33 exactly and C44, C55 low by the midpoint
    rule's error of int y^2 dA, (dy^2 / 12) A_wp with dy the panel width (2 m: 5 x 3 ... here
    the box is meshed 6 x 4 in plan, dy = 1.5 m, dx = 1.667 m)."""
    ln, br, t, zg = 10.0, 6.0, 3.0, -1.0
    vol = ln * br * t
    m = RHO * vol
    c = box["hydrostatic_stiffness"].values
    assert c[2, 2] == pytest.approx(RHO * G * ln * br, rel=1e-14)
    assert c[3, 3] == pytest.approx(
        RHO * G * (ln * br**3 / 12 - vol * t / 2) - m * G * zg, rel=1e-14
    )
    assert c[4, 4] == pytest.approx(
        RHO * G * (br * ln**3 / 12 - vol * t / 2) - m * G * zg, rel=1e-14
    )
    assert np.count_nonzero(c) == 3
    capy = json.loads(box.attrs["hydrostatic_stiffness_capytaine_diagonal"])
    dx, dy = ln / 6, br / 4
    assert capy[2] == pytest.approx(c[2, 2], rel=1e-12)
    assert capy[3] == pytest.approx(c[3, 3] - RHO * G * dy**2 / 12 * ln * br, rel=1e-12)
    assert capy[4] == pytest.approx(c[4, 4] - RHO * G * dx**2 / 12 * ln * br, rel=1e-12)
    mm = box["inertia_matrix"].values
    assert mm[0, 0] == mm[2, 2] == pytest.approx(m, rel=1e-14)
    assert mm[0, 4] == pytest.approx(m * zg) and mm[1, 3] == pytest.approx(-m * zg)
    # uniform solid about its centroid, moved to G by the parallel-axis theorem
    assert mm[3, 3] == pytest.approx(m * ((br**2 + t**2) / 12 + zg**2), rel=1e-13)
    assert mm[5, 5] == pytest.approx(m * (ln**2 + br**2) / 12, rel=1e-13)
    assert float(box.attrs["hull_length"]) == ln and float(box.attrs["hull_draft"]) == t


def test_box_agrees_with_capytaine_called_directly(box, cpt):
    """The same mesh, lid and problem through plain Capytaine: A, B and X to rounding."""
    mesh = cpt.mesh_parallelepiped(
        size=(10.0, 6.0, 3.0),
        center=(0, 0, -1.5),
        resolution=(6, 4, 2),
        missing_sides={"top"},
        reflection_symmetry=True,
    )
    body = cpt.FloatingBody(
        mesh=mesh,
        lid_mesh=mesh.generate_lid(z=0.0),
        dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0)),
    )
    solver = cpt.BEMSolver(green_function=cpt.Delhommeau())
    w = float(box.omega.values[1])
    rad = solver.solve(cpt.RadiationProblem(body=body, omega=w, rho=RHO, radiating_dof="Pitch"))
    dif = solver.solve(cpt.DiffractionProblem(body=body, omega=w, rho=RHO, wave_direction=0.0))
    a = box["added_mass"].sel(omega=w, radiating_dof="Pitch")
    b = box["radiation_damping"].sel(omega=w, radiating_dof="Pitch")
    for dof in ("Surge", "Pitch"):
        assert float(a.sel(influenced_dof=dof)) == pytest.approx(rad.added_mass[dof], rel=1e-10)
        assert float(b.sel(influenced_dof=dof)) == pytest.approx(
            rad.radiation_damping[dof], rel=1e-10
        )
    x = box["diffraction_force"].sel(omega=w, wave_direction=0.0, influenced_dof="Surge")
    assert complex(float(x.sel(complex="re")), float(x.sel(complex="im"))) == pytest.approx(
        dif.forces["Surge"], rel=1e-10
    )


def test_box_file_is_what_fost_reads_with_kochin_and_drift(box, tmp_path):
    """Written, read back by fost.load: SI, Surge..Yaw, A(inf), hydrostatics, mass, Kochin on
    the stated grid; the far-field mean drift is computed from it (finite, surge drift >= 0 in
    head seas from the energy balance of a body without forward speed)."""
    import fost
    import fost.bem as fb

    p = fb.write(box, tmp_path / "box.nc")
    hd = fost.load(p)
    assert hd.dof_names == fost.DOF_NAMES and hd.n_omega == 3 and hd.depth == math.inf
    assert hd.added_mass_inf is not None and hd.added_mass_zero is None
    np.testing.assert_array_equal(hd.hydrostatics, box["hydrostatic_stiffness"].values)
    np.testing.assert_allclose(hd.kochin_theta, np.arange(8) * np.pi / 4, atol=1e-15)
    drift = fost.drift_coefficients(fost.Body(hd, hd.mass))
    assert np.isfinite(drift.values).all()
    surge = drift.sel(dof="Surge").values
    assert surge.min() >= -1e-4 * surge.max() and surge.max() > 0
    # head seas on a body symmetric about y = 0: no sway drift, no yaw moment
    for dof in ("Sway", "Yaw"):
        assert np.abs(drift.sel(dof=dof).values).max() < 1e-9 * surge.max()
    # diagonal damping non-negative; what was clipped is recorded, here rounding only (yaw of
    # a box at 0.05 rad/s, 1.6e-12 of its peak)
    b = hd.damping
    assert all(b[:, i, i].min() >= 0 for i in range(6))
    assert all(c["fraction_of_peak"] < 1e-9 for c in json.loads(box.attrs["damping_clipped"]))


def test_run_bem_returns_what_its_file_holds(cpt, tmp_path):
    import fost
    import fost.bem as fb

    hd = fb.run_bem(
        fb.Box(4.0, 4.0, 2.0),
        cog_z=-0.5,
        panel=2.0,
        n_omega=2,
        omega_max=1.0,
        headings_deg=[0.0],
        n_theta=8,
        out=tmp_path / "small.nc",
    )
    back = fost.load(tmp_path / "small.nc")
    assert isinstance(hd, fost.HydroData) and hd.dof_names == back.dof_names
    for name in ("omega", "added_mass", "damping", "excitation", "added_mass_inf", "mass"):
        np.testing.assert_array_equal(getattr(hd, name), getattr(back, name), err_msg=name)
    np.testing.assert_array_equal(hd.kochin_diffraction, back.kochin_diffraction)


def _write_gdf(mesh, path):
    """A WAMIT GDF file of ``mesh`` (one panel of 4 vertices per line, triangles repeat one)."""
    m = mesh.merged() if hasattr(mesh, "merged") else mesh
    quads = m.vertices[m.faces]
    lines = ["fost test mesh", f"1.0 {G}", "0 0", str(len(quads))]
    lines += [" ".join(f"{x:.15g}" for x in q.ravel()) for q in quads]
    path.write_text("\n".join(lines) + "\n")


def test_hemisphere_mesh_file_infinite_frequency_heave_added_mass(cpt, tmp_path):
    """A floating hemisphere from a mesh file (the part above z = 0 clipped). At w = inf
    (phi = 0 on z = 0) its heave potential is that of a whole sphere in unbounded fluid,
    phi = -U R^3 z / (2 r^3), odd in z, so A33(inf) = half the sphere's rho 2/3 pi R^3, i.e.
    rho pi R^3 / 3 exactly. Constant panels converge slowly at the waterline, where source and
    image meet: +3.9 % with these 144 panels (+3.0 % with 400, +2.2 % with 900, measured), so
    5 % here; the method of images on the same panels agrees to 1e-6. Volume 2/3 pi R^3 and
    C33 = rho g pi R^2 from Capytaine's panel integrals within the faceting error (3 %)."""
    import fost._bem_pitfalls as pit
    import fost.bem as fb

    r = 2.0
    sphere = cpt.mesh_sphere(radius=r, center=(0, 0, 0), resolution=(12, 24))
    _write_gdf(sphere, tmp_path / "sphere.gdf")
    ds = _solve(fb.MeshFile(tmp_path / "sphere.gdf"), cog_z=-0.5, n_omega=2)
    a33 = float(ds["added_mass"].sel(omega=np.inf, influenced_dof="Heave", radiating_dof="Heave"))
    assert a33 == pytest.approx(RHO * math.pi * r**3 / 3, rel=0.05)
    assert a33 > RHO * math.pi * r**3 / 3  # approached from above as the panels shrink
    wet = cpt.load_mesh(tmp_path / "sphere.gdf").immersed_part()
    a_img = pit.added_mass_inf_images(wet, math.inf, rho=RHO)
    assert a33 == pytest.approx(a_img[2, 2], rel=1e-6)
    assert float(ds.attrs["displaced_volume"]) == pytest.approx(2 / 3 * math.pi * r**3, rel=0.03)
    c = ds["hydrostatic_stiffness"].values
    assert c[2, 2] == pytest.approx(RHO * G * math.pi * r**2, rel=0.03)
    assert float(ds.attrs["hull_draft"]) == pytest.approx(r, rel=1e-12)
    assert ds.attrs["hydrostatic_stiffness_source"].startswith("Capytaine")


def test_cylinder_hydrostatics_and_coarse_panels_warn_once(cpt):
    """The cylinder's restoring in closed form (A_wp = pi R^2, I = pi R^4 / 4); panels larger
    than an eighth of the wavelength give one ValidityWarning, not one per problem."""
    import fost.bem as fb

    rad, t, zg = 3.0, 4.0, -1.0
    with pytest.warns(ValidityWarning, match="eighth of the wavelength") as rec:
        ds = _solve(fb.VerticalCylinder(rad, t), cog_z=zg, panel=2.5, omega_max=3.0)
    assert len([w for w in rec if issubclass(w.category, ValidityWarning)]) == 1
    vol = math.pi * rad**2 * t
    c = ds["hydrostatic_stiffness"].values
    assert c[2, 2] == pytest.approx(RHO * G * math.pi * rad**2, rel=1e-14)
    assert c[3, 3] == pytest.approx(
        RHO * G * (math.pi * rad**4 / 4 - vol * t / 2) - RHO * vol * G * zg, rel=1e-14
    )
    # Capytaine's panel integral sees the mesh's inscribed polygon of n sides, area
    # (n / 2) R^2 sin(2 pi / n), exactly (here n = 8: 10 % below pi R^2); the mesh has no top
    _, n, _ = fb.cylinder_resolution(rad, t, 2.5)
    capy = json.loads(ds.attrs["hydrostatic_stiffness_capytaine_diagonal"])
    assert n == 8
    polygon = n / 2 * rad**2 * math.sin(2 * math.pi / n)
    assert capy[2] == pytest.approx(RHO * G * polygon, rel=1e-12)
    # grid 0.05, 1.525, 3 rad/s: only at 3 rad/s (wavelength 6.85 m) are the panels too large
    assert float(ds.attrs["omega_above_which_panels_exceed_wavelength_over_8"]) == 3.0


BEM_CASE = """\
title = "a box from fost bem"
[hull]
file = "box.nc"
[mass]
mass = {mass}
center_of_gravity = [0.0, 0.0, -1.0]
radii_of_gyration = [5.0, 5.0, 6.0]
[damping]
ratio = [0.02, 0.02, 0.0, 0.02, 0.02, 0.0]
[[moorings]]
fairlead = [8.0, 0.0, 0.0]
anchor = [60.0, 0.0, 0.0]
stiffness = 2e4
[[moorings]]
fairlead = [-8.0, 0.0, 0.0]
anchor = [-60.0, 0.0, 0.0]
stiffness = 2e4
[study]
periods = [8.0]
kernel_steps = [0.05]
[study.decay]
Heave = 0.2
[study.irregular]
duration = 200.0
settle = 20.0
seeds = 1
history = 100.0
"""


@pytest.fixture(scope="module")
def bem_box_file(cpt, tmp_path_factory):
    """``fost bem --box 16 12 4 ... -o box.nc`` (deep water, 4 m panels, 6 frequencies)."""
    from fost.cli import main

    out = tmp_path_factory.mktemp("bem") / "box.nc"
    args = ["bem", "--box", "16", "12", "4", "--cog-z", "-1", "--panel", "4", "--n-omega", "6"]
    args += ["--omega-max", "1.5", "--headings", "0", "--n-theta", "8", "-o", str(out)]
    assert main([*args, "--no-progress"]) == 0
    return out


def _case(path, mass=RHO * 16 * 12 * 4):
    case = path.parent / "case.toml"
    case.write_text(BEM_CASE.format(mass=mass))
    return case


def test_fost_bem_writes_the_file_fost_run_takes(bem_box_file, capsys):
    """The CLI: ``fost bem`` writes the file; ``fost run``'s case check accepts it, takes the
    hull's dimensions from its attributes, finds structure and displacement equal (no
    warning), and its hydrostatics; a wrong option is refused in the user's terms."""
    from fost.cli import main
    from fost.study.case import read_case

    case = read_case(_case(bem_box_file), quick=True)
    rows = {r[0]: r for r in case.inputs}
    assert rows["hull length (m)"][1] == 16.0 and rows["hull breadth (m)"][1] == 12.0
    assert rows["hull draft (m)"][1] == 4.0
    assert rows["displacement (kg)"][1] == pytest.approx(RHO * 16 * 12 * 4, rel=1e-14)
    assert case.warnings == []
    assert main(["bem", "--box", "16", "12", "-4", "--cog-z", "-1", "-o", "x.nc"]) == 1
    assert "box draft (m) must be a positive number" in capsys.readouterr().err
    assert main(["bem", "--mesh", "none.gdf", "--cog-z", "-1", "-o", "x.nc"]) == 1
    assert "no such mesh file" in capsys.readouterr().err


@pytest.mark.slow
def test_fost_bem_then_fost_run(bem_box_file):
    """End to end: the box of ``fost bem`` through ``fost run`` (about a minute on 2 cores), with
    a single regular-wave period (whose RAO plot once failed on a grid of equal frequencies)."""
    from fost.cli import main

    case = str(_case(bem_box_file))
    report = bem_box_file.parent / "report"
    assert main(["run", case, "--out", str(report), "--quick", "--no-progress"]) == 0
    page = (report / "report.html").read_text()
    assert "box.nc" in page


def test_fost_hull_script_is_a_thin_caller(cpt):
    """scripts/fost_hull_bem.py (the shipped FOST hull files) runs fost.bem.solve: it imports,
    and its helpers are the package's (on a coarse mesh its every data variable was bitwise
    the same as the script's before the move, 2026-12-17)."""
    import importlib.util
    from pathlib import Path

    import fost._bem_pitfalls as pit

    path = Path(__file__).resolve().parents[1] / "scripts" / "fost_hull_bem.py"
    spec = importlib.util.spec_from_file_location("fost_hull_bem", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert (
        mod.TightProny is pit.TightProny and mod.added_mass_inf_images is pit.added_mass_inf_images
    )
    assert "bem.solve(" in path.read_text()
