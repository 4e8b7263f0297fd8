"""Kernel stage: hull retardation functions, Kramers-Kronig, internal kernel, frequency steps.

The hull's kernels by three methods, their Kramers-Kronig rebuild, the internal (sloshing)
kernel of the filled case, and the frequency-step study (thesis ch. 4.1-4.3).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .config import StudyConfig
from .frequency_domain import dof_index
from .report import Report, Table

__all__ = ["run_kernels"]

_PAIRS = (("Surge", "Surge"), ("Heave", "Heave"), ("Pitch", "Pitch"), ("Surge", "Pitch"))
_METHODS = ("damping", "added_mass", "combined")


def _pair_index(body: Any, pair: tuple[str, str]) -> tuple[int, int]:
    return dof_index(body, pair[0]), dof_index(body, pair[1])


def _label(pair: tuple[str, str]) -> str:
    order = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
    return f"K{order.index(pair[0]) + 1}{order.index(pair[1]) + 1}"


def _hull_kernels(report: Report, body: Any, cfg: StudyConfig) -> dict[str, Any]:
    import matplotlib.pyplot as plt

    import fost

    hd = body.hydro
    t = np.arange(0.0, cfg.kernel_duration + 1e-9, cfg.kernel_dt)
    kernels = {m: fost.retardation(hd, t, method=m) for m in _METHODS}
    fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
    rows = []
    for ax, pair in zip(axes.ravel(), _PAIRS, strict=True):
        i, j = _pair_index(body, pair)
        for m, k in kernels.items():
            ax.plot(t, k.values[:, i, j], label=m, lw=1.0)
        ax.set_title(_label(pair))
        ax.grid(alpha=0.3)
        peak = np.abs(kernels["damping"].values[:, i, j]).max()
        diff = np.abs(kernels["added_mass"].values[:, i, j]
                      - kernels["damping"].values[:, i, j]).max()
        rows.append([_label(pair), peak, diff / peak if peak else float("nan"),
                     float(kernels["damping"].relative_error()[i, j])])
    axes[0, 0].legend()
    for ax in axes[1]:
        ax.set_xlabel("t (s)")
    report.figure(fig, "kernels_three_methods", "Retardation functions of the solid hull from "
                  "the damping, from the added mass, and their mean (thesis Fig. 4.3); N/m, "
                  "N/rad, N m/rad per s.")
    report.table(Table("kernel_methods", ["pair", "max |K| (damping)",
                                          "max |K_A - K_B| / max |K|", "error estimate / max |K|"],
                       rows, "Agreement of the damping and added-mass forms."))
    return kernels


def _kramers_kronig(report: Report, body: Any, kernel: Any) -> None:
    import matplotlib.pyplot as plt

    import fost

    hd = body.hydro
    a, b = fost.kramers_kronig(kernel, hd.omega, hd.added_mass_inf)
    chk = kernel.check(hd)
    fig, axes = plt.subplots(2, 3, figsize=(11, 6), sharex=True)
    rows = []
    for col, d in enumerate(("Surge", "Heave", "Pitch")):
        i = dof_index(body, d)
        axes[0, col].plot(hd.omega, hd.added_mass[:, i, i], "k.", ms=3, label="data")
        axes[0, col].plot(hd.omega, a[:, i, i], label="rebuilt")
        axes[1, col].plot(hd.omega, hd.damping[:, i, i], "k.", ms=3, label="data")
        axes[1, col].plot(hd.omega, b[:, i, i], label="rebuilt")
        axes[0, col].set_title(f"A {d}")
        axes[1, col].set_title(f"B {d}")
        axes[1, col].set_xlabel("omega (rad/s)")
        rows.append([d, float(chk.added_mass_error[i, i]), float(chk.damping_error[i, i])])
    axes[0, 0].legend()
    report.figure(fig, "kramers_kronig", "Added mass and damping rebuilt from the damping-form "
                  "kernel by Kramers-Kronig (thesis eqs. 2.49, 2.50, Fig. 4.4) against the data.")
    report.table(Table("kramers_kronig_errors", ["DOF", "A relative error", "B relative error"],
                       rows, "Kramers-Kronig consistency (Kernel.check)."))
    if chk.warnings:
        report.bullets([f"warning: {w}" for w in chk.warnings])


def _step_study(report: Report, body: Any, cfg: StudyConfig, exact: Any) -> None:
    """Hull kernels resampled at the thesis's steps against fost's exact (Filon) quadrature."""
    import matplotlib.pyplot as plt

    import fost

    hd = body.hydro
    t = exact.t
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.5), sharex=True)
    rows = []
    for ax, d in zip(axes, ("Heave", "Pitch"), strict=True):
        i = dof_index(body, d)
        ax.plot(t, exact.values[:, i, i], "k", lw=2, label="fost (Filon, data grid)")
        peak = np.abs(exact.values[:, i, i]).max()
        for dw in cfg.kernel_steps:
            k = fost.retardation(hd, t, domega=dw)
            ax.plot(t, k.values[:, i, i], lw=1, label=f"resampled dw = {dw:g}")
            rows.append([d, dw, float(np.abs(k.values[:, i, i] - exact.values[:, i, i]).max()
                                      / peak)])
        ax.set_title(f"{d} kernel")
        ax.set_xlabel("t (s)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    report.figure(fig, "kernel_frequency_step_hull", "Frequency-step study of the hull kernels "
                  "(thesis Figs. 4.7, 4.8): resampled trapezoid at the thesis's steps against "
                  "fost's quadrature, exact for the interpolant on the data's own grid.")
    report.table(Table("kernel_frequency_step_hull", ["DOF", "domega (rad/s)",
                                                      "max |K - K_exact| / max |K_exact|"], rows,
                       "Hull kernel error against the step."))


def _internal(report: Report, filled: Any, cfg: StudyConfig) -> dict[str, Any] | None:
    """Add the filled case's internal-liquid kernel from its added mass.

    Thesis eq. 2.53, Figs. 4.5, 4.6, 4.9, 4.10: fost's pole-aware transform against resampled
    quadrature.
    """
    import matplotlib.pyplot as plt

    import fost

    if not hasattr(fost, "internal_retardation"):
        report.text("Internal-liquid kernel: fost.internal_retardation is not available in "
                    "this build, so Figs. 4.5, 4.6, 4.9 and 4.10 are not produced.")
        return None
    tank, b = filled.tanks[0]
    ref = filled.reference_points[b]
    w = np.linspace(0.02, 3.0, 3000)
    a_int = tank.added_mass(w, reference_point=ref, g=filled.hydro.g)
    t = np.arange(0.0, cfg.kernel_duration + 1e-9, cfg.kernel_dt)
    k_exact = fost.internal_retardation(tank, t, reference_point=ref, g=filled.hydro.g)
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.5))
    i1, i5 = dof_index(filled, "Surge"), dof_index(filled, "Pitch")
    axes[0].plot(w, a_int[:, i1, i1], label="a11")
    axes[0].set_ylim(np.percentile(a_int[:, i1, i1], [2, 98]) * np.array([1.5, 1.5]))
    axes[0].set_xlabel("omega (rad/s)")
    axes[0].set_title("internal added mass a11 (kg)")
    axes[1].plot(k_exact.t, k_exact.values[:, i1, i1], "k", label="fost (poles exact)")
    rows = []
    peak = np.abs(k_exact.values[:, i1, i1]).max()
    for dw in cfg.kernel_steps:
        k = fost.internal_retardation(tank, t, reference_point=ref, g=filled.hydro.g, domega=dw)
        axes[1].plot(k.t, k.values[:, i1, i1], lw=1, label=f"resampled dw = {dw:g}")
        rows.append(["Surge", dw, float(np.abs(k.values[:, i1, i1]
                                               - k_exact.values[:, i1, i1]).max() / peak)])
    axes[1].set_title("internal kernel k11")
    axes[1].set_xlabel("t (s)")
    axes[1].legend(fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
    report.figure(fig, "internal_kernel", "Internal-liquid added mass and its kernel (thesis "
                  "Figs. 4.5, 4.9, 4.10), fost's transform against the resampled ones.")
    report.table(Table("internal_kernel_frequency_step", ["DOF", "domega (rad/s)",
                                                          "max |k - k_exact| / max |k_exact|"],
                       rows, "Internal kernel error against the step."))
    del i5
    return {"kernel": k_exact}


def run_kernels(report: Report, cases: dict[str, Any], cfg: StudyConfig) -> dict[str, Any]:
    """Run the kernel stage; returns the hull kernels."""
    solid = cases.get("solid", next(iter(cases.values())))
    report.section("Retardation kernels",
                   "K(t) by fost's Filon quadrature on the BEM frequencies with analytic tails "
                   "(fost.retardation), the Kramers-Kronig rebuild (fost.kramers_kronig), and "
                   "the frequency-step sensitivity study of the thesis.")
    kernels = _hull_kernels(report, solid, cfg)
    _kramers_kronig(report, solid, kernels["damping"])
    _step_study(report, solid, cfg, kernels["damping"])
    internal = _internal(report, cases["filled"], cfg) if "filled" in cases else None
    return {"kernels": kernels, "internal": internal}
