"""Hull coefficients from Capytaine for your own hull: a mesh file, a box or a vertical cylinder.

``run_bem(hull, cog_z=...)`` returns a :class:`fost.HydroData`; :func:`solve` returns the
dataset in Capytaine's NetCDF layout (the file ``fost bem ... -o hull.nc`` writes and
``fost run case.toml`` reads) and :func:`write` writes it. Needs the optional extra
``pip install 'fost[bem]'`` (Capytaine 3.0), imported only when a solve starts.

What a run does (each pitfall is described in :mod:`fost._bem_pitfalls`):

- the wetted surface: a :class:`Box` or :class:`VerticalCylinder` meshed with panels of about
  ``panel`` m and their symmetry planes, or a :class:`MeshFile` (any format
  ``capytaine.load_mesh`` reads: ``.stl``, ``.gdf``, ``.pnl``, ``.hst``, ``.mar``, ``.msh``,
  ...) clipped at the waterline z = 0;
- a lid in the waterplane against irregular frequencies (``lid=True``), Delhommeau's Green
  function, the finite-depth Prony fit at the tightest tolerance that works with a fixed seed,
  and Capytaine's block-circulant cache cleared after each frequency;
- frequencies from a floor (at finite depth the lowest k h at which the fit works, about
  kh = 0.15; a lower ``omega_min`` is refused) to ``omega_max``, and w = inf solved without
  the lid; no A(0) at finite depth (A33 grows without bound as w -> 0);
- radiation of the 6 rigid DOFs about (0, 0, 0) (on the waterline) and diffraction at
  ``headings_deg``; the Kochin functions of every problem on theta = 2 pi j / n_theta, so that
  the far-field mean drift (:func:`fost.drift_coefficients`, ``Body(drift="auto")``) works on
  the result;
- slightly negative diagonal damping (at most ``negative_damping_tol`` of the DOF's peak)
  clipped to 0 and listed, larger values refused; A(inf) checked against an independent
  method of images at finite depth;
- hydrostatics and mass of the body floating freely at this draft (m = rho V, G on the
  vertical through the centre of buoyancy B at height ``cog_z``): the box and the cylinder in
  closed form (below), a mesh by Capytaine's panel integrals.

Hydrostatic restoring about the origin O on the waterline (Faltinsen 1990, *Sea Loads on Ships
and Offshore Structures*, eq. 2.111 ff.; :mod:`fost.rigid`)::

    C33 = rho g A_wp,   C44 = rho g (I_xx + V z_B) - m g z_G,   C55 = rho g (I_yy + V z_B) - m g z_G

with, for a box L x B at draft T, A_wp = L B, I_xx = L B^3 / 12, I_yy = B L^3 / 12, V = L B T,
z_B = -T / 2; for a vertical cylinder of radius R, A_wp = pi R^2, I_xx = I_yy = pi R^4 / 4,
V = pi R^2 T, z_B = -T / 2. The restoring contains the whole weight (``fost run`` takes off
each tank's liquid itself), so ``cog_z`` is the height of G of the loaded structure, liquid
frozen. Without ``radii_of_gyration`` the inertia about G is that of the displaced volume
filled uniformly about its own centroid (box: k_x^2 = (B^2 + T^2) / 12, k_y^2 = (L^2 + T^2) / 12,
k_z^2 = (L^2 + B^2) / 12; cylinder: k_x^2 = k_y^2 = R^2 / 4 + T^2 / 12, k_z^2 = R^2 / 2); ``fost
run`` uses only the mass (the displacement) of the file and takes the structure's inertia from
its own ``[mass]``.
"""

from __future__ import annotations

import json
import logging
import math
import time
import warnings
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _bem_pitfalls as pit
from .errors import FostError, InputError, ValidityWarning
from .hydro import HydroData
from .progress import ProgressBar
from .rigid import MassProperties

__all__ = [
    "Box",
    "MeshFile",
    "MissingDependencyError",
    "VerticalCylinder",
    "run_bem",
    "solve",
    "write",
]

DOFS = pit.DOFS
#: Directions of the stored Kochin functions: n evenly spaced on [0, 2 pi), endpoint excluded.
DEFAULT_N_THETA = 120
#: Lowest frequency of a default grid (rad/s), raised to the finite-depth fit's floor.
DEFAULT_OMEGA_MIN = 0.05


class MissingDependencyError(FostError, ImportError):
    """An optional dependency of fost is not installed (the message names the extra)."""


@dataclass(frozen=True)
class Box:
    """A wall-sided rectangular hull: ``length`` along x, ``breadth`` along y, ``draft`` (m).

    Centred on the origin, keel at z = -draft; meshed with both symmetry planes.
    """

    length: float
    breadth: float
    draft: float


@dataclass(frozen=True)
class VerticalCylinder:
    """A vertical circular cylinder of ``radius`` and ``draft`` (m), axis on z.

    Meshed with its x = 0 symmetry plane.
    """

    radius: float
    draft: float


@dataclass(frozen=True)
class MeshFile:
    """A mesh file Capytaine reads (``capytaine.load_mesh``), z up with z = 0 the waterline.

    Panels above z = 0 are clipped off; coefficients are about the file's origin.
    """

    path: str | PathLike[str]


Hull = Box | VerticalCylinder | MeshFile


def import_capytaine() -> Any:
    """Return the ``capytaine`` module, or raise :class:`MissingDependencyError`."""
    try:
        import capytaine as cpt
    except ImportError:
        raise MissingDependencyError(
            "fost bem needs Capytaine: pip install 'fost[bem]' (Capytaine 3.0)"
        ) from None
    return cpt


@contextmanager
def _quiet_capytaine() -> Iterator[None]:
    """Capytaine's log lines below ERROR off for the duration.

    Its one warning on these runs, a panel too large for the wavelength, is logged once per
    problem; :func:`_resolution_warning` says it once instead.
    """
    log = logging.getLogger("capytaine")
    level = log.level
    log.setLevel(logging.ERROR)
    try:
        yield
    finally:
        log.setLevel(level)


def _positive(value: float, what: str) -> float:
    x = float(value)
    if not (math.isfinite(x) and x > 0):
        raise InputError(f"{what} must be a positive number, got {value!r}")
    return x


def kochin_theta(n_theta: int) -> NDArray[np.float64]:
    """Return the stored Kochin directions, 2 pi j / n_theta (rad), j = 0 ... n_theta - 1."""
    if n_theta < 8:
        raise InputError(f"n_theta (Kochin directions) must be at least 8, got {n_theta}")
    return 2 * np.pi * np.arange(n_theta) / n_theta


def box_resolution(
    side_x: float, side_y: float, draft: float, panel: float
) -> tuple[int, int, int]:
    """Panels along x and y (even, for the symmetry planes) and down the draft, ~``panel`` m."""
    n_x = 2 * max(1, math.ceil(side_x / panel / 2))
    n_y = 2 * max(1, math.ceil(side_y / panel / 2))
    n_z = max(1, math.ceil(draft / panel))
    return n_x, n_y, n_z


def cylinder_resolution(radius: float, draft: float, panel: float) -> tuple[int, int, int]:
    """Panels along the radius, around (even, multiple of 4) and down the draft, ~``panel`` m."""
    n_r = max(1, math.ceil(radius / panel))
    n_theta = 4 * max(2, math.ceil(2 * math.pi * radius / panel / 4))
    n_z = max(1, math.ceil(draft / panel))
    return n_r, n_theta, n_z


@dataclass(frozen=True)
class _Geometry:
    """What the solve needs of a hull: mesh, exact properties where known, extent, notes."""

    mesh: Any
    volume: float
    center_of_buoyancy: NDArray[np.float64]
    hydrostatics_exact: NDArray[np.float64] | None  # buoyancy part, no weight term
    radii_uniform: tuple[float, float, float] | None
    extent: dict[str, float]
    shape: str
    resolution: str


def _default_panel(hull: Box | VerticalCylinder) -> float:
    """About 8 panels over the smallest dimension."""
    if isinstance(hull, Box):
        return min(hull.length, hull.breadth, hull.draft) / 8
    return min(2 * hull.radius, hull.draft) / 8


def _geometry(cpt: Any, hull: Hull, panel: float | None, name: str) -> _Geometry:
    """Mesh the hull and give its closed-form properties (see the module docstring)."""
    if isinstance(hull, Box):
        ln = _positive(hull.length, "box length (m)")
        br = _positive(hull.breadth, "box breadth (m)")
        t = _positive(hull.draft, "box draft (m)")
        p = _positive(panel if panel is not None else _default_panel(hull), "panel size (m)")
        nx, ny, nz = box_resolution(ln, br, t, p)
        mesh = cpt.mesh_parallelepiped(
            size=(ln, br, t),
            center=(0.0, 0.0, -t / 2),
            resolution=(nx, ny, nz),
            missing_sides={"top"},
            reflection_symmetry=True,
            name=name,
        )
        vol, awp, ixx, iyy = ln * br * t, ln * br, ln * br**3 / 12, br * ln**3 / 12
        radii = (
            math.sqrt((br**2 + t**2) / 12),
            math.sqrt((ln**2 + t**2) / 12),
            math.sqrt((ln**2 + br**2) / 12),
        )
        extent = {"length": ln, "breadth": br, "draft": t}
        shape, res = "box", f"{nx} x {ny} panels in plan, {nz} down the draft"
    elif isinstance(hull, VerticalCylinder):
        r = _positive(hull.radius, "cylinder radius (m)")
        t = _positive(hull.draft, "cylinder draft (m)")
        p = _positive(panel if panel is not None else _default_panel(hull), "panel size (m)")
        nr, nth, nz = cylinder_resolution(r, t, p)
        # a cylinder twice the draft, centred on the waterline, clipped there: no top disk
        full = cpt.mesh_vertical_cylinder(
            length=2 * t,
            radius=r,
            center=(0.0, 0.0, 0.0),
            resolution=(nr, nth, 2 * nz),
            reflection_symmetry=True,
            name=name,
        )
        mesh = full.immersed_part()
        vol, awp, ixx = math.pi * r**2 * t, math.pi * r**2, math.pi * r**4 / 4
        iyy = ixx
        kxy = math.sqrt(r**2 / 4 + t**2 / 12)
        radii = (kxy, kxy, r / math.sqrt(2))
        extent = {"length": 2 * r, "breadth": 2 * r, "draft": t}
        shape = "vertical cylinder"
        res = f"{nr} panels along the radius, {nth} around, {nz} down the draft"
    elif isinstance(hull, MeshFile):
        path = Path(hull.path)
        if not path.is_file():
            raise InputError(f"{path}: no such mesh file")
        try:
            raw = cpt.load_mesh(path)
        except Exception as exc:  # noqa: BLE001 - Capytaine's readers raise many kinds
            raise InputError(
                f"{path}: Capytaine cannot read this mesh ({type(exc).__name__}: {exc})"
            ) from None
        mesh = raw.immersed_part()
        if mesh.nb_faces == 0:
            raise InputError(f"{path}: no panel lies below the waterline z = 0")
        v = np.asarray(mesh.merged().vertices if hasattr(mesh, "merged") else mesh.vertices)
        vol = float(mesh.disp_volume)
        if not vol > 0:
            raise InputError(
                f"{path}: the wetted mesh encloses no positive volume ({vol:.4g} m^3): "
                "are its normals pointing out of the hull, into the water?"
            )
        extent = {
            "length": 2 * float(np.abs(v[:, 0]).max()),
            "breadth": 2 * float(np.abs(v[:, 1]).max()),
            "draft": -float(v[:, 2].min()),
        }
        return _Geometry(
            mesh,
            vol,
            np.asarray(mesh.center_of_buoyancy, dtype=float),
            None,
            None,
            extent,
            f"mesh file {path.name}",
            f"{mesh.nb_faces} wetted panels",
        )
    else:
        raise InputError(
            f"hull: expected fost.bem.Box, VerticalCylinder or MeshFile, got {type(hull).__name__}"
        )
    c = np.zeros((6, 6))
    c[2, 2] = awp
    c[3, 3] = ixx + vol * (-t / 2)
    c[4, 4] = iyy + vol * (-t / 2)
    return _Geometry(mesh, vol, np.array([0.0, 0.0, -t / 2]), c, radii, extent, shape, res)


def wavenumber(omega: float, depth: float, g: float) -> float:
    """Wavenumber k (rad/m) of w^2 = g k tanh(k h) (linear dispersion; deep water k = w^2 / g).

    Newton's iteration from the deep-water root, which lies below the finite-depth one; the
    iteration is monotone since k tanh(k h) is increasing and concave in k.
    """
    k = omega**2 / g
    if not math.isfinite(depth):
        return k
    k = max(k, omega / math.sqrt(g * depth))  # shallow-water root, also below the root
    for _ in range(100):
        th = math.tanh(k * depth)
        f = g * k * th - omega**2
        df = g * (th + k * depth * (1 - th**2))
        step = f / df
        k -= step
        if abs(step) < 1e-14 * k:
            break
    return k


def _resolution_warning(
    meshes: Sequence[Any], omegas: NDArray[np.float64], depth: float, g: float
) -> float:
    """Warn once where panels exceed an eighth of the wavelength; return that frequency.

    Capytaine's own criterion (``capytaine.bem.problems_checks``: the largest panel radius
    against wavelength / 8), which it logs once per problem.
    """
    r_max = max(float(np.max(m.faces_radiuses)) for m in meshes if m is not None)
    lam = np.array([2 * math.pi / wavenumber(float(w), depth, g) for w in omegas])
    bad = omegas[r_max > lam / 8]
    if bad.size:
        warnings.warn(
            f"panels up to {r_max:.3g} m in radius exceed an eighth of the wavelength above "
            f"{bad[0]:.3g} rad/s ({bad.size} of {omegas.size} frequencies, up to "
            f"{omegas[-1]:.3g} rad/s): coefficients there may be inaccurate; use smaller "
            "panels or a lower omega_max",
            ValidityWarning,
            stacklevel=3,
        )
        return float(bad[0])
    return math.inf


def _omega_grid(
    depth: float, g: float, omega_min: float | None, omega_max: float, n_omega: int
) -> tuple[NDArray[np.float64], float | None]:
    """Return the frequency grid and, at finite depth, the k h of its floor (pitfall 3)."""
    if n_omega < 2:
        raise InputError(f"n_omega must be at least 2, got {n_omega}")
    omega_max = _positive(omega_max, "omega_max (rad/s)")
    kh0 = None
    floor = 0.0
    if math.isfinite(depth):
        kh0 = pit.lowest_fittable_kh()
        floor = pit.omega_at_kh(kh0, depth, g=g)
    w0 = max(DEFAULT_OMEGA_MIN, floor) if omega_min is None else float(omega_min)
    if not (math.isfinite(w0) and w0 > 0):
        raise InputError(f"omega_min must be a positive number (rad/s), got {omega_min!r}")
    if w0 < floor * (1 - 1e-12):
        raise InputError(
            f"omega_min = {w0:.4g} rad/s is below the lowest frequency Capytaine's finite-depth "
            f"Green function can be fitted at in {depth:g} m of water (kh = {kh0:.3g}, "
            f"omega = {floor:.4g} rad/s); give omega_min >= {floor:.4g} or leave it out"
        )
    if not w0 < omega_max:
        raise InputError(f"omega_min = {w0:.4g} must be below omega_max = {omega_max:.4g} rad/s")
    return np.linspace(w0, omega_max, n_omega), kh0


def solve(
    hull: Hull,
    *,
    cog_z: float,
    panel: float | None = None,
    depth: float = math.inf,
    rho: float = 1025.0,
    g: float = 9.81,
    omega_min: float | None = None,
    omega_max: float = 3.0,
    n_omega: int = 40,
    headings_deg: Sequence[float] = (0.0, 45.0, 90.0),
    radii_of_gyration: ArrayLike | None = None,
    lid: bool = True,
    lid_z: float = 0.0,
    n_theta: int = DEFAULT_N_THETA,
    negative_damping_tol: float = 0.01,
    check_inf: bool = True,
    n_images: int = 10,
    name: str = "hull",
    mass: float | None = None,
    hydrostatics: ArrayLike | None = None,
    inertia_matrix: ArrayLike | None = None,
    progress: bool = False,
) -> Any:
    """Solve radiation and diffraction for ``hull``; return the dataset :func:`write` writes.

    Parameters
    ----------
    hull
        :class:`Box`, :class:`VerticalCylinder` or :class:`MeshFile`.
    cog_z
        Height of the centre of gravity of the floating structure (liquid frozen) above the
        waterline, m (negative below); G lies on the vertical through the centre of buoyancy.
    panel
        Target panel size of a box or cylinder (m); default about 8 panels over its smallest
        dimension. Ignored for a mesh file.
    depth
        Water depth (m), ``math.inf`` for deep water.
    rho, g
        Water density (kg/m^3) and gravity (m/s^2).
    omega_min, omega_max, n_omega
        ``n_omega`` evenly spaced frequencies (rad/s); ``omega_min`` defaults to 0.05 rad/s,
        raised at finite depth to the lowest frequency Capytaine's fit works at (a lower one
        given is refused).
    headings_deg
        Wave headings of the diffraction problems (deg, direction the waves travel to).
    radii_of_gyration
        Roll, pitch, yaw radii of gyration about G (m) of the file's mass matrix; default those
        of the displaced volume filled uniformly (box, cylinder; a mesh: Capytaine's volume
        integrals).
    lid, lid_z
        Close the waterplane with a lid at ``lid_z`` (<= 0) against irregular frequencies.
    n_theta
        Kochin directions, evenly spaced on [0, 2 pi).
    negative_damping_tol
        Largest negative B_ii, as a fraction of the DOF's peak, clipped to 0 (else refused).
    check_inf, n_images
        At finite depth compare A(inf) with a method of images (``n_images`` periods).
    name
        Body name in the dataset.
    mass, hydrostatics, inertia_matrix
        Override the displacement mass (kg), the 6 x 6 restoring and the 6 x 6 mass matrix
        about the origin with values the caller knows exactly (the FOST script does).
    progress
        Show a progress bar over the frequencies.

    Returns
    -------
    xarray.Dataset
        Capytaine's layout with complex values split on ``complex`` (exp(-i w t)), the
        hydrostatic stiffness and inertia matrix, the Kochin functions, and every setting in
        its attributes.

    """
    cpt = import_capytaine()
    import xarray as xr
    from capytaine.post_pro import compute_kochin

    depth = float(depth)
    if not (depth > 0):
        raise InputError(f"depth must be positive (m) or inf, got {depth!r}")
    rho = _positive(rho, "rho (kg/m^3)")
    g = _positive(g, "g (m/s^2)")
    if not math.isfinite(float(cog_z)):
        raise InputError(f"cog_z must be a finite height in m, got {cog_z!r}")
    if lid_z > 0:
        raise InputError(f"lid_z = {lid_z:g} m: the lid must lie at or below the waterline")
    headings = np.deg2rad(np.asarray(headings_deg, dtype=float).ravel())
    if headings.size == 0 or not np.isfinite(headings).all():
        raise InputError(f"headings_deg: give at least one finite heading, got {headings_deg!r}")
    theta = kochin_theta(int(n_theta))
    if radii_of_gyration is not None:
        k = np.asarray(radii_of_gyration, dtype=float).ravel()
        if k.shape != (3,) or not (np.isfinite(k).all() and (k > 0).all()):
            raise InputError(
                "radii_of_gyration: three positive radii (roll, pitch, yaw) in m, "
                f"got {radii_of_gyration!r}"
            )
    t_start = time.perf_counter()
    with _quiet_capytaine():
        geo = _geometry(cpt, hull, panel, name)
        if math.isfinite(depth) and geo.extent["draft"] >= depth:
            raise InputError(
                f"the hull reaches z = {-geo.extent['draft']:g} m, at or below the sea floor "
                f"(depth {depth:g} m)"
            )
        omegas, kh0 = _omega_grid(depth, g, omega_min, omega_max, int(n_omega))
        m_disp = rho * geo.volume if mass is None else _positive(mass, "mass (kg)")
        xb, yb = float(geo.center_of_buoyancy[0]), float(geo.center_of_buoyancy[1])
        cog = (xb, yb, float(cog_z))
        mesh = geo.mesh
        lid_mesh = None
        if lid:
            try:
                lid_mesh = mesh.generate_lid(z=lid_z)
            except Exception as exc:  # noqa: BLE001 - Capytaine's lid generation may fail
                raise InputError(
                    f"cannot close the waterplane with a lid ({type(exc).__name__}: {exc}); "
                    "solve without it (lid=False, fost bem --no-lid)"
                ) from None

        def body(with_lid: bool) -> Any:
            return cpt.FloatingBody(
                mesh=mesh,
                lid_mesh=lid_mesh if with_lid else None,
                dofs=cpt.rigid_body_dofs(rotation_center=(0.0, 0.0, 0.0)),
                center_of_mass=cog,
                mass=m_disp,
                name=name,
            )

        body_lid, body_nolid = body(lid_mesh is not None), body(False)
        omega_resolved = _resolution_warning([mesh, lid_mesh], omegas, depth, g)
        solver = cpt.BEMSolver(green_function=cpt.Delhommeau())
        n_h = headings.size
        kochin_rad = np.full((omegas.size + 1, len(DOFS), theta.size), complex(np.nan, np.nan))
        kochin_dif = np.full((omegas.size + 1, n_h, theta.size), complex(np.nan, np.nan))
        results: list[Any] = []
        tol_used: list[float] = []
        t0 = time.perf_counter()
        with (
            pit.TightProny() as prony,
            ProgressBar(omegas.size + 1, progress, "BEM", unit="frequency") as bar,
        ):
            for i, w in enumerate(omegas):
                n_before = len(prony.used)
                pbs = [
                    cpt.RadiationProblem(
                        body=body_lid, omega=w, water_depth=depth, rho=rho, g=g, radiating_dof=d
                    )
                    for d in DOFS
                ]
                pbs += [
                    cpt.DiffractionProblem(
                        body=body_lid, omega=w, water_depth=depth, rho=rho, g=g, wave_direction=b
                    )
                    for b in headings
                ]
                # keep_details: compute_kochin needs the source strengths; dropped right after
                solved = [solver.solve(p, keep_details=True) for p in pbs]
                for j, res in enumerate(solved):
                    h_theta = compute_kochin(res, theta)
                    if j < len(DOFS):
                        kochin_rad[i, j] = h_theta
                    else:
                        kochin_dif[i, j - len(DOFS)] = h_theta
                    res.sources = res.potential = res.pressure = None
                results += solved
                pit.clear_block_circulant_cache()
                tol_used.append(max((t for t, _ in prony.used[n_before:]), default=float("nan")))
                bar.update()
            n_before = len(prony.used)
            results += [
                solver.solve(
                    cpt.RadiationProblem(
                        body=body_nolid,
                        omega=np.inf,
                        water_depth=depth,
                        rho=rho,
                        g=g,
                        radiating_dof=d,
                    ),
                    keep_details=False,
                )
                for d in DOFS
            ]
            pit.clear_block_circulant_cache()
            bar.update()
            tol_inf = max((t for t, _ in prony.used[n_before:]), default=float("nan"))
        t_solve = time.perf_counter() - t0
        ds = cpt.assemble_dataset(results, hydrostatics=False)
        ds = ds.transpose("omega", ...)
        _add_kochin(ds, omegas, headings, theta, kochin_rad, kochin_dif)
        a_inf = (
            ds["added_mass"]
            .sel(omega=np.inf)
            .sel(influenced_dof=list(DOFS), radiating_dof=list(DOFS))
            .values
        )
        a_img = None
        if check_inf and math.isfinite(depth):
            a_img = pit.added_mass_inf_images(mesh, depth, rho=rho, n_images=n_images)
        c_capy = (
            body_nolid.compute_hydrostatic_stiffness(rho=rho, g=g)
            .sel(influenced_dof=list(DOFS), radiating_dof=list(DOFS))
            .values
        )
        weight = MassProperties(
            m_disp, center_of_gravity=cog, inertia=np.ones(3)
        ).gravity_restoring(g)
        if hydrostatics is not None:
            c = np.asarray(hydrostatics, dtype=float)
            c_source = "given by the caller"
        elif geo.hydrostatics_exact is not None:
            c = rho * g * geo.hydrostatics_exact + weight
            c_source = f"closed form of the {geo.shape} (fost.bem), m = {m_disp:.6g} kg at G"
        else:
            c = np.asarray(c_capy, dtype=float)
            c_source = "Capytaine's panel integrals (compute_hydrostatic_stiffness)"
        if inertia_matrix is not None:
            mm = np.asarray(inertia_matrix, dtype=float)
            m_source = "given by the caller"
        else:
            mm, m_source = _mass_matrix(
                cpt, mesh, m_disp, cog, geo.radii_uniform, radii_of_gyration, name
            )
        dims = ("influenced_dof", "radiating_dof")
        coords = {"influenced_dof": list(DOFS), "radiating_dof": list(DOFS)}
        ds["hydrostatic_stiffness"] = xr.DataArray(c, dims=dims, coords=coords)
        ds["inertia_matrix"] = xr.DataArray(mm, dims=dims, coords=coords)
        clipped = pit.clip_negative_damping(ds, negative_damping_tol)
    attrs: dict[str, Any] = {
        "title": f"{name}: Capytaine radiation and diffraction (fost.bem)",
        "generated_by": "fost.bem",
        "capytaine_version": cpt.__version__,
        "phase_convention_note": "Capytaine exp(-i omega t); fost.read_capytaine conjugates",
        "hull_shape": geo.shape,
        "hull_length": geo.extent["length"],
        "hull_breadth": geo.extent["breadth"],
        "hull_draft": geo.extent["draft"],
        "draft": geo.extent["draft"],
        "mesh_resolution": geo.resolution,
        "displaced_volume": geo.volume,
        "water_depth_m": depth,
        "rho_water": rho,
        "g_m_s2": g,
        "displacement_mass": m_disp,
        "center_of_mass_z": float(cog_z),
        "center_of_mass": json.dumps(list(cog)),
        "rotation_center": "0 0 0 (waterplane origin)",
        "hull_faces": int(mesh.nb_faces),
        "omega_above_which_panels_exceed_wavelength_over_8": omega_resolved,
        "lid_faces": int(lid_mesh.nb_faces) if lid_mesh is not None else 0,
        "lid_z": lid_z,
        "omega_inf_solved_without_lid": 1,
        "added_mass_zero_note": "not given"
        + (": A33 grows without bound as omega -> 0 at finite depth" if kh0 else ""),
        "green_function": "Delhommeau (capytaine default tabulation)",
        "prony_tolerances_tried": json.dumps(list(pit.PRONY_TOLERANCES)),
        "prony_seed": pit.PRONY_SEED,
        "prony_tolerance_used_per_omega": json.dumps(tol_used),
        "prony_tolerance_used_inf": tol_inf,
        "damping_clipped": json.dumps(clipped),
        "negative_damping_tolerance": negative_damping_tol,
        "hydrostatic_stiffness_source": c_source,
        "hydrostatic_stiffness_capytaine_diagonal": json.dumps(np.diag(c_capy).tolist()),
        "inertia_matrix_source": m_source,
        "kochin_theta_grid": f"{theta.size} directions 2 pi j / {theta.size}, j = 0 ... "
        f"{theta.size - 1} (rad, endpoint excluded); capytaine.post_pro.compute_kochin about "
        "(0, 0), Capytaine's normalisation and exp(-i omega t) convention; NaN at omega = inf",
        "solve_seconds": round(t_solve, 1),
        "total_seconds": round(time.perf_counter() - t_start, 1),
    }
    if kh0 is not None:
        attrs["omega_min_reason"] = (
            "Capytaine refuses kh <= 0.1 at finite depth and its Prony fit fails "
            "below the kh given in omega_min_kh; the grid starts there or above"
        )
        attrs["omega_min_kh"] = kh0
    if a_img is not None:
        check = {
            d: float(a_inf[k, k] / a_img[k, k] - 1)
            for k, d in enumerate(DOFS)
            if abs(a_img[k, k]) > 0
        }
        attrs["added_mass_inf_images"] = json.dumps(a_img.tolist())
        attrs["added_mass_inf_relative_difference_to_images"] = json.dumps(check)
    ds.attrs.update(attrs)
    return file_dataset(ds)


def _mass_matrix(
    cpt: Any,
    mesh: Any,
    mass: float,
    cog: tuple[float, float, float],
    radii_uniform: tuple[float, float, float] | None,
    radii: ArrayLike | None,
    name: str,
) -> tuple[NDArray[np.float64], str]:
    """6 x 6 mass matrix about the origin (Fossen 2011, eq. 3.44 via fost.MassProperties)."""
    if radii is not None:
        k = np.asarray(radii, dtype=float).ravel()  # checked by solve
        inertia = mass * k**2
        source = f"radii of gyration {', '.join(f'{x:g}' for x in k)} m about G (given)"
    elif radii_uniform is not None:
        inertia = mass * np.asarray(radii_uniform) ** 2
        source = "displaced volume filled uniformly, about its centroid, placed at G (default)"
    else:
        # about the centre of buoyancy, of a uniform solid filling the wetted hull (Capytaine)
        b = np.asarray(mesh.center_of_buoyancy, dtype=float)
        solid = cpt.FloatingBody(
            mesh=mesh,
            dofs=cpt.rigid_body_dofs(rotation_center=tuple(b)),
            center_of_mass=tuple(b),
            mass=mass,
            name=name,
        )
        full = solid.compute_rigid_body_inertia(output_type="rigid_dofs").values
        inertia = np.asarray(full, dtype=float)[3:, 3:]
        source = (
            "displaced volume filled uniformly, about its centroid, placed at G (default; "
            "Capytaine's compute_rigid_body_inertia)"
        )
    props = MassProperties(mass, center_of_gravity=cog, inertia=inertia)
    return props.matrix(), source


def _add_kochin(
    ds: Any,
    omegas: NDArray[np.float64],
    headings: NDArray[np.float64],
    theta: NDArray[np.float64],
    kochin_rad: NDArray[np.complex128],
    kochin_dif: NDArray[np.complex128],
) -> None:
    """Put the Kochin functions into ``ds`` under Capytaine's names, on ds's omega order.

    ``kochin_rad`` (n_omega + 1, 6, n_theta) and ``kochin_dif`` (n_omega + 1, n_heading, n_theta)
    are on ``omegas`` followed by omega = inf (NaN rows); they are reindexed onto ``ds.omega``.
    """
    import xarray as xr

    w_all = np.append(omegas, np.inf)
    rad = xr.DataArray(
        kochin_rad,
        dims=("omega", "radiating_dof", "theta"),
        coords={"omega": w_all, "radiating_dof": list(DOFS), "theta": theta},
    )
    dif = xr.DataArray(
        kochin_dif,
        dims=("omega", "wave_direction", "theta"),
        coords={"omega": w_all, "wave_direction": headings, "theta": theta},
    )
    ds["kochin_radiation"] = rad.reindex(
        omega=ds["omega"].values, radiating_dof=ds["radiating_dof"].values
    )
    ds["kochin_diffraction"] = dif.reindex(
        omega=ds["omega"].values, wave_direction=ds["wave_direction"].values
    )
    ds["theta"].attrs.update({"long_name": "Kochin function direction", "units": "rad"})


def file_dataset(ds: Any) -> Any:
    """``ds`` in Capytaine's NetCDF layout: complex split by ``separate_complex_values``."""
    from capytaine.io.xarray import separate_complex_values

    out = separate_complex_values(ds)
    for name in ("radiating_dof", "influenced_dof"):
        out[name] = out[name].astype(str)
    for name in list(out.coords):
        if out[name].dtype == object:
            out[name] = out[name].astype(str)
    return out


def write(ds: Any, path: str | PathLike[str]) -> Path:
    """Write a dataset of :func:`solve` to ``path`` (NetCDF, h5netcdf); return the path."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(p, engine="h5netcdf", invalid_netcdf=False)
    return p


def run_bem(
    hull: Hull, *, cog_z: float, out: str | PathLike[str] | None = None, **kw: Any
) -> HydroData:
    """Solve ``hull`` (see :func:`solve` for every option) and return its coefficients.

    ``out`` also writes the NetCDF file ``fost run`` takes. The result is what
    ``fost.load(out)`` gives: SI units, fost's exp(+i w t) convention, DOFs Surge ... Yaw,
    with hydrostatics, mass, A(inf) and the Kochin functions.
    """
    from .io.capytaine import read_capytaine

    ds = solve(hull, cog_z=cog_z, **kw)
    if out is not None:
        write(ds, out)
    return read_capytaine(ds)
