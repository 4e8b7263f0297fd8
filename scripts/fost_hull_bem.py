"""Hull coefficients of the FOST (seed thesis, Table 3.1) computed with Capytaine, no licence.

Writes the NetCDF that fost ships as ``python/fost/data/fost_hull.nc``::

    pip install '.[bem]'
    python scripts/fost_hull_bem.py                     # design loading: fill 0.4, 1.5 m panels
    python scripts/fost_hull_bem.py --fill 0.6 --out hull60.nc

The wetted box (35 m square, draft from the equilibrium of ``fost.examples.fost_mass_properties``)
is meshed with about ``--panel`` m panels using both symmetry planes, closed by a lid in the
waterplane against irregular frequencies, in water ``--depth`` m deep. Radiation (6 DOFs about the
waterplane centre (0, 0, 0)) and diffraction (headings 0, 45, 90 deg) are solved at ``--n-omega``
frequencies up to ``--omega-max`` and at infinite frequency. The Kochin functions of every
diffraction and radiation problem are stored on ``--n-theta`` evenly spaced directions
theta = 2 pi j / n_theta, j = 0 ... n_theta - 1 (default 120, a 3 deg grid holding the headings),
under Capytaine's names ``kochin_diffraction`` (omega, wave_direction, theta) and
``kochin_radiation`` (omega, radiating_dof, theta), computed by
``capytaine.post_pro.compute_kochin`` (NaN at omega = inf, where no wave leaves the body);
fost's far-field mean drift (``fost.drift_coefficients``) uses them. The file keeps Capytaine's own layout
(``capytaine.io.xarray.separate_complex_values``; exp(-i w t) convention) so that
``fost.read_capytaine`` reads it; the settings are in its attributes.

The solve is :func:`fost.bem.solve` (``fost bem`` on the command line) with the FOST's exact
box hydrostatics and derived mass matrix; Capytaine 3.0.0's pitfalls and how each is handled
(block-circulant cache, finite-depth Prony fit, frequency floor, w = inf without the lid,
clipped negative damping, Delhommeau rather than FinGreen3D) are in ``fost._bem_pitfalls``
and tested in ``tests/test_bem.py`` and ``tests/test_fost_hull_data.py``.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from fost import bem
from fost._bem_pitfalls import (  # noqa: F401 - the helpers this script used to define
    PRONY_SEED,
    PRONY_TOLERANCES,
    TightProny,
    added_mass_inf_images,
    clear_block_circulant_cache,
    image_series,
    lowest_fittable_kh,
    omega_at_kh,
)

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_OUT = ROOT / "python" / "fost" / "data" / "fost_hull.nc"
DEFAULT_N_THETA = bem.DEFAULT_N_THETA


def compute(
    *,
    fill: float = 0.4,
    panel: float = 1.5,
    n_omega: int = 90,
    omega_max: float = 3.0,
    depth: float = 30.0,
    headings_deg: Sequence[float] = (0.0, 45.0, 90.0),
    lid_z: float = 0.0,
    negative_damping_tol: float = 0.01,
    n_images: int = 10,
    n_theta: int = DEFAULT_N_THETA,
    progress: bool = True,
) -> Any:
    """Solve the FOST hull; return the dataset in Capytaine's file layout, with attrs."""
    from fost.examples import fost_mass_properties

    props = fost_mass_properties(fill=fill)
    geo = props.geometry
    ds = bem.solve(
        bem.Box(geo.side, geo.side, props.draft),
        cog_z=props.z_g,
        panel=panel,
        depth=depth,
        rho=geo.water_density,
        g=geo.g,
        omega_max=omega_max,
        n_omega=n_omega,
        headings_deg=headings_deg,
        lid_z=lid_z,
        n_theta=n_theta,
        negative_damping_tol=negative_damping_tol,
        n_images=n_images,
        name="fost_hull",
        mass=props.mass,
        # exact box formulas (C33 = rho g A_wp, C44 = C55 = rho g V GM); Capytaine's panel
        # quadrature of int y^2 dS is low by (dy^2 / 12) A_wp, recorded for comparison
        hydrostatics=props.hydrostatic_matrix(),
        inertia_matrix=props.rigid_mass_matrix(include_liquid=True, reference_z=0.0),
        progress=progress,
    )
    n_side, _, n_draft = bem.box_resolution(geo.side, geo.side, props.draft, panel)
    ds.attrs.update(
        {
            "title": "FOST hull (seed thesis Table 3.1): Capytaine radiation and diffraction",
            "generated_by": "scripts/fost_hull_bem.py (fost.bem.solve)",
            "fill": fill,
            "side": geo.side,
            "mass_solid_case": props.mass,
            "rotation_center": "0 0 0 (waterplane centre)",
            "panel_size_target": panel,
            "panels_per_side": n_side,
            "panels_down_draft": n_draft,
            "omega_min_reason": "Capytaine refuses kh <= 0.1 at finite depth and its Prony fit "
            "fails below the kh given in omega_min_kh; the grid starts there",
            "hydrostatic_stiffness_source": "exact box formulas (fost.examples.fost_mass_properties)",
            "inertia_matrix_source": "fost.examples.fost_mass_properties: rigid_mass_matrix, "
            "oil frozen, about (0, 0, 0)",
        }
    )
    return ds


def write_netcdf(ds: Any, path: str | Path) -> Path:
    """Write ``ds`` (Capytaine's NetCDF layout) to ``path``."""
    return bem.write(ds, path)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fill", type=float, default=0.4, help="oil fill fraction (draft follows)")
    ap.add_argument("--panel", type=float, default=1.5, help="target panel size, m")
    ap.add_argument("--n-omega", type=int, default=90)
    ap.add_argument("--omega-max", type=float, default=3.0)
    ap.add_argument("--depth", type=float, default=30.0)
    ap.add_argument("--lid-z", type=float, default=0.0)
    ap.add_argument("--negative-damping-tol", type=float, default=0.01)
    ap.add_argument(
        "--n-theta",
        type=int,
        default=DEFAULT_N_THETA,
        help="Kochin directions, evenly spaced on [0, 2 pi)",
    )
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT)
    args = ap.parse_args(argv)
    ds = compute(
        fill=args.fill,
        panel=args.panel,
        n_omega=args.n_omega,
        omega_max=args.omega_max,
        depth=args.depth,
        lid_z=args.lid_z,
        negative_damping_tol=args.negative_damping_tol,
        n_theta=args.n_theta,
    )
    p = write_netcdf(ds, args.out)
    print(f"wrote {p} ({p.stat().st_size / 1024:.0f} kB) in {ds.attrs['solve_seconds']} s")
    print("A_inf / images - 1:", ds.attrs["added_mass_inf_relative_difference_to_images"])
    print("damping clipped:", ds.attrs["damping_clipped"])
    return 0


if __name__ == "__main__":
    sys.exit(main())
