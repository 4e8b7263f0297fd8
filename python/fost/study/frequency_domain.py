"""Frequency-domain stage: RAOs solid against filled, added mass and damping (thesis 3.5-3.10)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from .config import StudyConfig
from .report import Report, Table

__all__ = ["dof_index", "first_sloshing_frequency", "rao_findings", "run_frequency_domain"]

_UNITS = {"Surge": "m/m", "Sway": "m/m", "Heave": "m/m", "Roll": "deg/m", "Pitch": "deg/m",
          "Yaw": "deg/m"}


def dof_index(body: Any, name: str) -> int:
    """Index of the DOF called ``name`` (or ``<body>__<name>``) in ``body``."""
    names = [str(d) for d in body.hydro.dof_names]
    for k, d in enumerate(names):
        if d == name or d.endswith("__" + name):
            return k
    raise KeyError(f"{name} not among {names}")


def scale(name: str) -> float:
    """Factor to the printed unit: rotations in degrees."""
    return 180.0 / np.pi if name in ("Roll", "Pitch", "Yaw") else 1.0


def first_sloshing_frequency(body: Any) -> float | None:
    """Lowest sloshing natural frequency (rad/s) of the body's tanks, or None."""
    freqs = []
    for tank, _ in getattr(body, "tanks", ()):
        nf = getattr(tank, "natural_frequencies", None)
        if nf is None:
            continue
        for v in nf(1, g=body.hydro.g).values():
            freqs.extend(np.atleast_1d(v).tolist())
    return min(freqs) if freqs else None


def rao_grid(body: Any, cfg: StudyConfig) -> NDArray[np.float64]:
    """Return the frequency grid of the RAO plots, inside the data's range."""
    w = body.hydro.omega
    lo = max(cfg.omega_min, float(w[0]))
    hi = min(cfg.omega_max, float(w[-1]))
    return np.linspace(lo, hi, cfg.n_omega)


def _peaks(y: NDArray[np.float64], w: NDArray[np.float64], lo: float) -> NDArray[np.float64]:
    from scipy.signal import find_peaks

    sel = w >= lo
    idx, _ = find_peaks(y[sel], prominence=0.1 * y[sel].max())
    return w[sel][idx]


def rao_findings(w: NDArray[np.float64], raos: dict[str, NDArray[np.complex128]],
                 body: Any, w_slosh: float | None) -> dict[str, float]:
    """Return the thesis's three frequency-domain findings in numbers (solid vs filled).

    - surge: |RAO_filled| / |RAO_solid| at the first sloshing frequency, and where the filled
      surge RAO is smallest within 15 % of it;
    - pitch: number of resonance peaks (prominence above 10 % of the maximum, above the surge
      resonance) of each case, and their frequencies;
    - heave: max |RAO3_filled - RAO3_solid| / max |RAO3_solid|.
    """
    i1, i3, i5 = (dof_index(body, d) for d in ("Surge", "Heave", "Pitch"))
    s, f = raos["solid"], raos["filled"]
    out: dict[str, float] = {}
    if w_slosh is not None:
        k = int(np.argmin(np.abs(w - w_slosh)))
        out["first_sloshing_frequency"] = w_slosh
        out["surge_ratio_at_sloshing"] = float(abs(f[k, i1]) / abs(s[k, i1]))
        near = np.abs(w - w_slosh) <= 0.15 * w_slosh
        j = np.flatnonzero(near)[np.argmin(np.abs(f[near, i1]))]
        out["surge_filled_min_omega"] = float(w[j])
        out["surge_filled_min"] = float(abs(f[j, i1]))
        out["surge_solid_at_min"] = float(abs(s[j, i1]))
    lo = 0.25  # above the surge resonance (about 0.1 rad/s), whose pitch coupling is small
    ps, pf = _peaks(np.abs(s[:, i5]), w, lo), _peaks(np.abs(f[:, i5]), w, lo)
    out["pitch_peaks_solid"] = float(ps.size)
    out["pitch_peaks_filled"] = float(pf.size)
    for k, wp in enumerate(ps):
        out[f"pitch_peak_solid_{k + 1}_omega"] = float(wp)
    for k, wp in enumerate(pf):
        out[f"pitch_peak_filled_{k + 1}_omega"] = float(wp)
    out["heave_max_relative_difference"] = float(
        np.abs(f[:, i3] - s[:, i3]).max() / np.abs(s[:, i3]).max())
    return out


def run_frequency_domain(report: Report, cases: dict[str, Any],
                         cfg: StudyConfig) -> dict[str, Any]:
    """RAO, added-mass and damping figures and tables; returns the RAOs and the findings."""
    import matplotlib.pyplot as plt
    import xarray as xr

    first = next(iter(cases.values()))
    w = rao_grid(first, cfg)
    raos = {name: body.rao(w, heading=cfg.heading) for name, body in cases.items()}
    report.section(
        "Frequency domain",
        "Motion RAOs at the reference point per unit wave amplitude, heading "
        f"{np.rad2deg(cfg.heading):g} deg, from [-w^2 (M + A + a_tank) + i w (B + B_visc) + C "
        "+ K_moor + C_tank] x = X (thesis eq. 2.40), solid (frozen liquid) against filled "
        "(sloshing liquid).",
    )
    fig, axes = plt.subplots(len(cfg.dofs), 1, figsize=(8, 2.6 * len(cfg.dofs)), sharex=True)
    for ax, d in zip(np.atleast_1d(axes), cfg.dofs, strict=True):
        i = dof_index(first, d)
        for name, r in raos.items():
            ax.plot(w, np.abs(r[:, i]) * scale(d), label=name)
        ax.set_ylabel(f"{d} ({_UNITS[d]})")
        if d in ("Surge", "Sway"):
            ax.set_yscale("log")  # the mooring resonance near 0.09 rad/s dwarfs the rest
        ax.grid(alpha=0.3)
        ax.legend()
    np.atleast_1d(axes)[-1].set_xlabel("omega (rad/s)")
    report.figure(fig, "rao_solid_filled", "RAOs of surge, heave and pitch, solid against "
                  "filled (thesis Figs. 3.5-3.7).")

    hd = first.hydro
    fig, axes = plt.subplots(2, 3, figsize=(11, 6), sharex=True)
    for col, (i, j, lab) in enumerate(((0, 0, "11"), (2, 2, "33"), (4, 4, "55"))):
        axes[0, col].plot(hd.omega, hd.added_mass[:, i, j])
        if hd.added_mass_inf is not None:
            axes[0, col].axhline(hd.added_mass_inf[i, j], ls="--", c="k", lw=0.8,
                                 label="A(inf)")
            axes[0, col].legend()
        axes[0, col].set_title(f"A{lab}")
        axes[1, col].plot(hd.omega, hd.damping[:, i, j])
        axes[1, col].set_title(f"B{lab}")
        axes[1, col].set_xlabel("omega (rad/s)")
        for a in axes[:, col]:
            a.grid(alpha=0.3)
    report.figure(fig, "added_mass_damping", "Hull added mass and radiation damping (thesis "
                  "Figs. 3.9, 3.10); kg, kg m^2; N s/m, N m s.")
    if hd.drift is None:
        report.text("Mean drift force (thesis Fig. 3.8): not in the hull data, so not shown, "
                    "and the time-domain runs carry no mean drift (mean surge near 0). The "
                    "drift depends on the motions, which differ between solid and filled, so a "
                    "single coefficient set in the hull file would be wrong for one of them; "
                    "the Capytaine run stores no Kochin functions to compute it per case.")

    findings: dict[str, Any] = {}
    if "solid" in raos and "filled" in raos:
        findings = rao_findings(w, raos, first, first_sloshing_frequency(cases["filled"]))
        rows = [[k, v] for k, v in findings.items()]
        report.table(Table("rao_findings", ["quantity", "value"], rows,
                           "Frequency-domain findings (rad/s; ratios)."))
    ds = xr.Dataset(
        {f"rao_{name}": (("omega", "dof"), np.abs(r)) for name, r in raos.items()}
        | {f"rao_phase_{name}": (("omega", "dof"), np.angle(r)) for name, r in raos.items()},
        coords={"omega": w, "dof": [str(d) for d in hd.dof_names]},
        attrs={"units": "m/m and rad/m; phase rad, WAMIT convention"},
    )
    ds.to_netcdf(report.results_dir / "frequency_domain_rao.nc", engine="h5netcdf")
    rows = []
    for k in range(0, w.size, max(1, w.size // 60)):
        rows.append([w[k]] + [abs(raos[n][k, dof_index(first, d)]) * scale(d)
                              for n in raos for d in cfg.dofs])
    report.table(Table("rao_table", ["omega"] + [f"{d} {n}" for n in raos for d in cfg.dofs],
                       rows, "RAO amplitudes (m/m, deg/m), every few frequencies; full grid "
                       "in results/frequency_domain_rao.nc."), show=False)
    return {"omega": w, "rao": raos, "findings": findings}
