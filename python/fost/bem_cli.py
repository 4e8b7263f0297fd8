"""``fost bem``: hull coefficients from Capytaine on the command line (:mod:`fost.bem`)."""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

__all__ = ["add_bem_parser", "cli_bem"]

_DESCRIPTION = """\
Compute the hull's coefficients with Capytaine (pip install 'fost[bem]') and write the NetCDF
file that fost run case.toml takes ([hull] file = "hull.nc"): added mass, damping, excitation,
A(inf), hydrostatics, mass and the Kochin functions (far-field drift). The hull is a mesh file
(any format Capytaine reads, z up, z = 0 the waterline; panels above it are clipped) or a box
or vertical cylinder given by its dimensions. The waterplane is closed by a lid against
irregular frequencies, the finite-depth Green function is fitted at its tightest tolerance,
the frequency grid starts where that fit works, and w = inf is solved without the lid.

examples:
  fost bem --box 20 20 10 --cog-z -2 --depth 50 -o hull.nc
  fost bem --cylinder 8 12 --cog-z -4 --panel 1 --n-omega 60 --headings 0 -o spar.nc
  fost bem --mesh hull.stl --cog-z -3 --omega-max 2 -o hull.nc"""


def _depth(text: str) -> float:
    if text.strip().lower() in ("inf", "infinite", "deep"):
        return math.inf
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"a depth in m or 'inf', got {text!r}") from None


def add_bem_parser(sub: Any) -> None:
    """Register ``fost bem`` on the CLI's subparsers."""
    p = sub.add_parser(
        "bem",
        help="compute a hull's coefficients with Capytaine (box, cylinder, mesh file)",
        description=_DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    shape = p.add_mutually_exclusive_group(required=True)
    shape.add_argument(
        "--box",
        nargs=3,
        type=float,
        metavar=("LENGTH", "BREADTH", "DRAFT"),
        help="rectangular box, m (length along x, waves of heading 0 travel along x)",
    )
    shape.add_argument(
        "--cylinder",
        nargs=2,
        type=float,
        metavar=("RADIUS", "DRAFT"),
        help="vertical circular cylinder, m",
    )
    shape.add_argument("--mesh", metavar="FILE", help="mesh file Capytaine reads (.stl, .gdf, ...)")
    p.add_argument(
        "--cog-z",
        type=float,
        required=True,
        metavar="Z",
        help="height of the centre of gravity of the floating structure, liquid frozen, above "
        "the waterline, m (negative below); it sets the weight term of the roll and pitch "
        "restoring",
    )
    p.add_argument(
        "--radii",
        nargs=3,
        type=float,
        metavar=("KXX", "KYY", "KZZ"),
        help="radii of gyration about G for the file's mass matrix, m (default: the displaced "
        "volume filled uniformly); fost run takes the structure's own from its [mass]",
    )
    p.add_argument(
        "--panel",
        type=float,
        default=None,
        help="panel size of a box or cylinder, m (default: 8 panels over the smallest "
        "dimension); below an eighth of the shortest wavelength for accuracy up to omega-max",
    )
    p.add_argument(
        "--depth", type=_depth, default=math.inf, help="water depth, m, or inf (default inf)"
    )
    p.add_argument("--rho", type=float, default=1025.0, help="water density, kg/m^3 (1025)")
    p.add_argument("--g", type=float, default=9.81, help="gravity, m/s^2 (9.81)")
    p.add_argument(
        "--omega-min",
        type=float,
        default=None,
        help="lowest frequency, rad/s (default 0.05, raised at finite depth to the lowest one "
        "Capytaine's Green function can be fitted at)",
    )
    p.add_argument("--omega-max", type=float, default=3.0, help="highest frequency, rad/s (3)")
    p.add_argument("--n-omega", type=int, default=40, help="number of frequencies (40)")
    p.add_argument(
        "--headings",
        nargs="+",
        type=float,
        default=[0.0, 45.0, 90.0],
        metavar="DEG",
        help="wave headings, deg (default 0 45 90)",
    )
    p.add_argument("--no-lid", action="store_true", help="no waterplane lid")
    p.add_argument(
        "--n-theta",
        type=int,
        default=120,
        help="Kochin directions on [0, 2 pi) for the far-field drift (120)",
    )
    p.add_argument("-o", "--out", default="hull.nc", help="output NetCDF file (hull.nc)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def _show_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: Any = None,
    line: str | None = None,
) -> None:
    """Print a warning as ``warning: Category: message``, above the progress bar."""
    from tqdm import tqdm

    tqdm.write(f"warning: {category.__name__}: {message}", file=sys.stderr)


def cli_bem(args: argparse.Namespace) -> int:
    """Run ``fost bem`` from parsed arguments; return the exit status."""
    import warnings

    from . import bem
    from .errors import FostError

    if args.box is not None:
        hull: bem.Hull = bem.Box(*args.box)
    elif args.cylinder is not None:
        hull = bem.VerticalCylinder(*args.cylinder)
    else:
        hull = bem.MeshFile(args.mesh)
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning
            ds = bem.solve(
                hull,
                cog_z=args.cog_z,
                panel=args.panel,
                depth=args.depth,
                rho=args.rho,
                g=args.g,
                omega_min=args.omega_min,
                omega_max=args.omega_max,
                n_omega=args.n_omega,
                headings_deg=args.headings,
                radii_of_gyration=args.radii,
                lid=not args.no_lid,
                n_theta=args.n_theta,
                progress=not args.no_progress,
            )
        path = bem.write(ds, args.out)
    except (FostError, OSError) as exc:
        print(f"fost bem: {exc}", file=sys.stderr)
        return 1
    a = ds.attrs
    w = ds["omega"].values
    fin = w[w < math.inf]
    print(
        f"wrote {path}: {a['hull_shape']}, {a['hull_faces']} panels + {a['lid_faces']} lid, "
        f"{fin.size} frequencies {fin[0]:.4g} .. {fin[-1]:.4g} rad/s and inf, "
        f"{ds['wave_direction'].size} headings, depth "
        + ("inf" if math.isinf(a["water_depth_m"]) else f"{a['water_depth_m']:g} m")
        + f", {a['total_seconds']} s"
    )
    print(f"displacement {a['displacement_mass']:.6g} kg, G at z = {a['center_of_mass_z']:g} m")
    if "added_mass_inf_relative_difference_to_images" in a:
        print("A(inf) / method of images - 1:", a["added_mass_inf_relative_difference_to_images"])
    if a["damping_clipped"] != "[]":
        print("negative damping clipped to 0:", a["damping_clipped"])
    return 0
