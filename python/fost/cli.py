"""The ``fost`` command line.

``fost info FILE`` summarises a coefficient file; ``fost demo`` runs the FOST study of the seed
thesis and writes a report; ``fost case --template`` prints a commented case file and
``fost run case.toml`` runs the same study for your structure; ``fost sweep`` gives statistics
over a table of sea states; ``fost bem`` computes a hull's coefficients with Capytaine.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import numpy as np

from . import __version__
from .hydro import HydroData

_DESCRIPTION = """\
fost: time-domain motion of floating structures with sloshing tanks.

  fost info FILE              summarise a coefficient file (WAMIT, Capytaine, AQWA)
  fost demo --out DIR         the FOST study of the seed thesis: report, figures, tables
  fost case --template        print a commented case file for your own structure
  fost run case.toml          the same study for your structure (hull file, mass, tanks, lines)
  fost sweep TABLE --body F   statistics over a table of sea states and seeds
  fost bem --box L B T ...    your hull's coefficients with Capytaine (box, cylinder, mesh)

Each command's own help: fost COMMAND --help. Documentation: README.md."""


def build_parser() -> argparse.ArgumentParser:
    """Return the argument parser of the ``fost`` command."""
    parser = argparse.ArgumentParser(
        prog="fost", description=_DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--version", action="version", version=f"fost {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    info = sub.add_parser(
        "info",
        help="summarise a coefficient file (WAMIT, Capytaine, AQWA)",
        description="Read a coefficient file and print what it holds: bodies, DOFs, "
        "frequencies, headings, A(inf), hydrostatics, mass, rho, g, depth. A file of no known "
        "format is reported as such.",
    )
    info.add_argument("path", help="the file (or a WAMIT prefix)")
    # --- study: fost demo, fost case, fost run ---
    demo = sub.add_parser(
        "demo",
        help="run the FOST study of the seed thesis and write a report",
        description="Run the whole study of the 2017 thesis on a floating oil storage tank "
        "(frequency domain, kernels, decay tests, regular and irregular waves, checks against "
        "the thesis) on coefficients shipped with fost, and write DIR/report.html with its "
        "figures, tables (CSV) and results (NetCDF). A few minutes; --quick well under one.",
    )
    demo.add_argument("--out", default="fost-demo", help="output folder (default: fost-demo)")
    demo.add_argument(
        "--fill",
        type=float,
        default=0.4,
        help="oil fill fraction (shipped hulls: 0.2, 0.4, 0.6, 0.8; the thesis studied 0.4)",
    )
    demo.add_argument(
        "--hull", default=None, help="hull coefficients for another fill (scripts/fost_hull_bem.py)"
    )
    demo.add_argument(
        "--quick", action="store_true", help="reduced study: 4 periods, 15-minute seas, 2 seeds"
    )
    demo.add_argument("--no-progress", action="store_true", help="no progress bars")
    case = sub.add_parser(
        "case",
        help="print a commented case-file template for fost run",
        description="Print a commented template of the case file that fost run takes (every "
        "section and key, with units and defaults): fost case --template > case.toml.",
    )
    case.add_argument(
        "--template",
        action="store_true",
        required=True,
        help="print the template to standard output",
    )
    run = sub.add_parser(
        "run",
        help="run the same study for your structure (case.toml)",
        description="Run the study of fost demo for your own structure, described by a TOML "
        "case file (hull coefficient file, dry mass, tanks, mooring lines, damping, wave "
        "cases; fost case --template prints one). The case is checked first: unknown keys, "
        "shapes, units and physical sense are reported with file and line.",
    )
    run.add_argument("case", help="TOML case file (fost case --template prints one)")
    run.add_argument("--out", default=None, help="output folder (default: beside the case)")
    run.add_argument("--quick", action="store_true", help="reduced study")
    run.add_argument("--no-progress", action="store_true", help="no progress bars")
    from .bem_cli import add_bem_parser
    from .sweep import add_sweep_parser

    add_sweep_parser(sub)
    add_bem_parser(sub)
    sub.choices["sweep"].description = (
        "Run a sea-state table (a list of Hs, Tp, ... or a scatter diagram) over several "
        "seeds for the body a Python file defines, and write the statistics per case and "
        "seed to a NetCDF file (an existing one is resumed)."
    )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``fost`` console script."""
    from .errors import FostError

    args = build_parser().parse_args(argv)
    if args.command == "info":
        from .io import read_any

        try:
            hd = read_any(args.path)
        except (FostError, OSError) as exc:
            print(f"fost info: {exc}", file=sys.stderr)
            return 1
        print(describe(hd))
        return 0
    if args.command == "case":
        from .study.case_template import TEMPLATE

        sys.stdout.write(TEMPLATE)
        return 0
    if args.command in ("demo", "run"):
        try:
            if args.command == "demo":
                from .study import run_demo

                path = run_demo(
                    args.out,
                    fill=args.fill,
                    quick=args.quick,
                    progress=not args.no_progress,
                    hull=args.hull,
                )
            else:
                from .study import run_case

                path = run_case(
                    args.case, args.out, quick=args.quick, progress=not args.no_progress
                )
        except (FostError, OSError) as exc:
            print(f"fost {args.command}: {exc}", file=sys.stderr)
            return 1
        print(f"report: {path}")
        return 0
    if args.command == "sweep":
        from .sweep import cli_sweep

        return cli_sweep(args)
    if args.command == "bem":
        from .bem_cli import cli_bem

        return cli_bem(args)
    return 2


def describe(hd: HydroData) -> str:
    """Return the human-readable summary that ``fost info`` prints."""
    w = hd.omega
    lines = [
        f"source       {hd.attrs.get('source', '-')} ({hd.attrs.get('code', '?')} "
        f"{hd.attrs.get('version', '')})".rstrip(),
        f"bodies       {hd.n_bodies}: "
        + ", ".join(
            f"{name} at ({', '.join(f'{c:g}' for c in ref)}) m"
            for name, ref in zip(hd.body_names, np.asarray(hd.reference_points), strict=False)
        ),
        f"DOFs         {hd.n_dof}: {', '.join(hd.dof_names)}",
        f"frequencies  {hd.n_omega}: {w[0]:.6g} .. {w[-1]:.6g} rad/s "
        f"(periods {2 * np.pi / w[-1]:.4g} .. {2 * np.pi / w[0]:.4g} s)",
    ]
    if hd.headings is None:
        lines.append("headings     none (no excitation)")
    else:
        deg = np.rad2deg(hd.headings)
        shown = (
            ", ".join(f"{d:g}" for d in deg) if deg.size <= 8 else (f"{deg[0]:g} .. {deg[-1]:g}")
        )
        lines.append(
            f"headings     {deg.size}: {shown} deg"
            + ("" if hd.excitation is not None else " (no excitation)")
        )
    lines.append(
        "A(inf)       "
        + ("yes" if hd.added_mass_inf is not None else "no")
        + (f" ({hd.attrs['added_mass_inf_source']})" if "added_mass_inf_source" in hd.attrs else "")
    )
    lines.append("A(0)         " + ("yes" if hd.added_mass_zero is not None else "no"))
    if hd.hydrostatics is None:
        lines.append("hydrostatics no")
    else:
        diag = ", ".join(f"{c:.4g}" for c in np.diag(hd.hydrostatics)[:6])
        lines.append(f"hydrostatics yes (diagonal of first body: {diag})")
    lines.append("mass         " + ("yes" if hd.mass is not None else "no"))
    lines += _second_order_lines(hd)
    lines.append(
        f"rho, g, depth {hd.rho:g} kg/m^3, {hd.g:g} m/s^2, "
        + ("infinite" if not np.isfinite(hd.depth) else f"{hd.depth:g} m")
        + (f" (rho: {hd.attrs['rho_source']})" if "rho_source" in hd.attrs else "")
    )
    return "\n".join(lines)


def _second_order_lines(hd: HydroData) -> list[str]:
    """Return the mean drift, QTF and Kochin lines of :func:`describe`."""
    src = hd.attrs.get("drift_source")
    drift = (
        "no"
        if hd.drift is None
        else "yes"
        + (
            " (" + "; ".join(f"{k}: modes {', '.join(map(str, v))}" for k, v in src.items()) + ")"
            if isinstance(src, dict)
            else ""
        )
    )
    if hd.qtf_omega is None:
        qtf = "no"
    else:
        kinds = " + ".join(
            k for k, q in (("difference", hd.qtf), ("sum", hd.qtf_sum)) if q is not None
        )
        wq = hd.qtf_omega
        qtf = f"{kinds}, {wq.size} x {wq.size} on {wq[0]:.4g} .. {wq[-1]:.4g} rad/s"
    kochin = "no" if hd.kochin_theta is None else f"yes, {hd.kochin_theta.size} angles"
    return [f"mean drift   {drift}", f"QTF          {qtf}", f"Kochin       {kochin}"]


if __name__ == "__main__":
    sys.exit(main())
