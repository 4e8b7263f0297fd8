"""The FOST model and checks sections of the demo report.

The derived loading beside the thesis's numbers, and each number the thesis reports beside
fost's, with the difference and the reason.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..examples.fost_geometry import THESIS_VALUES
from .frequency_domain import dof_index
from .report import Report, Table

__all__ = ["model_section", "run_checks"]


def model_section(report: Report, solid: Any, *, thesis: bool = True) -> None:
    """Add the assumptions and the derived loading of the FOST (beside the thesis's numbers).

    ``thesis=False`` (a fill the thesis did not study) leaves the thesis's column out.
    """
    props = solid.fost_properties
    opts = solid.fost_options
    geo = props.geometry
    report.section(
        "The model",
        "Geometry of the thesis's Table 3.1; everything the copy of the thesis lost is derived "
        "here from stated assumptions (fost.examples.FostGeometry and FostOptions, each "
        "overridable), never tuned to the thesis's identified periods.",
    )
    report.bullets(
        [
            f"Concrete density {geo.concrete_density:g} kg/m^3 (reinforced normal-weight concrete, "
            "25 kN/m^3 in EN 1991-1-1:2002 Annex A Table A.1).",
            f"Walls {geo.wall_external:g} m (box) and {geo.wall_internal:g} m (cylinder) from the "
            f"slab to the roof zone; slab {geo.bottom_slab:g} m; roof zone {geo.roof_height:g} m "
            f"high, {geo.roof_mass:.4g} kg, uniform.",
            f"Oil {geo.oil_density:g} kg/m^3 at fill {geo.fill:g} ({geo.fill_height:.3g} m) in "
            f"the R = {geo.tank_radius:g} m cylinder; no ballast (none needed: GM > 0 with "
            f"{props.freeboard:.2f} m freeboard).",
            "Draft from the equilibrium m = rho A_wp T; centre of gravity and inertia from the "
            "parts (oil frozen for the radii of gyration).",
            f"Hull coefficients: Capytaine {solid.hydro.attrs.get('version', '')} run at this "
            "draft (scripts/fost_hull_bem.py), water depth 30 m.",
            f"Moorings: four linear springs {opts.mooring_stiffness:g} N/m, pretension "
            f"{opts.mooring_pretension:g} N, from the deck corners at the waterline along the "
            f"diagonals (45 deg), anchors {opts.anchor_distance:g} m away; they push as well as "
            "pull (linear springs).",
            "Viscous damping (assumed; the thesis's values were lost): "
            + ", ".join(
                f"{d} {100 * r:g} %"
                for d, r in zip(
                    ("surge", "sway", "heave", "roll", "pitch", "yaw"),
                    opts.damping_ratio,
                    strict=True,
                )
            )
            + " of critical (thesis eq. 4.12), the same damping coefficients in both cases.",
            f"Sloshing: {opts.n_modes} modes per direction, modal damping "
            f"{100 * opts.slosh_damping_ratio:g} % (assumed).",
        ]
    )
    s = props.summary()
    t = THESIS_VALUES
    rows = [
        ["structure mass (kg)", s["structure_mass"], "lost", ""],
        [
            "oil mass (kg)",
            s["liquid_mass"],
            "",
            f"{geo.oil_density:g} kg/m^3, {geo.fill_height:.3g} m in R {geo.tank_radius:g} m",
        ],
        ["total mass (kg)", s["mass"], "lost", ""],
        ["draft (m)", s["draft"], "lost", "equilibrium"],
        ["KG above keel (m)", s["KG"], "lost", ""],
        ["GM solid (m)", s["GM_solid"], "", "KB + BM - KG"],
        [
            "free-surface reduction (m)",
            s["free_surface_correction"],
            "",
            "rho_oil I_fs / (rho V), not applied: the tank model holds it",
        ],
        [
            "radius of gyration roll (m)",
            s["radius_of_gyration_roll"],
            t["radius_of_gyration_roll"],
            "about G, oil frozen",
        ],
        [
            "radius of gyration pitch (m)",
            s["radius_of_gyration_pitch"],
            t["radius_of_gyration_pitch"],
            "about G, oil frozen",
        ],
        [
            "radius of gyration yaw (m)",
            s["radius_of_gyration_yaw"],
            t["radius_of_gyration_yaw"],
            "",
        ],
        ["C33 (N/m)", s["C33"], "", "rho g A_wp"],
        ["C55 solid (N m/rad)", s["C55"], "", "rho g V GM"],
    ]
    if not thesis:
        rows = [[q, v, "", n] for q, v, _, n in rows]
        report.text(
            f"The thesis studied 40 % fill only; at fill {geo.fill:g} nothing is compared with it."
        )
    report.table(
        Table(
            "loading",
            ["quantity", "fost (derived)", "thesis (40 % fill)", "note"],
            rows,
            "Derived loading of the FOST beside the thesis's Table 3.1.",
        )
    )


def _kg_empty(props: Any) -> float:
    """Height of the centre of gravity of the structure without its oil above the keel (m)."""
    parts = [p for p in props.parts if p.name != "oil"]
    return sum(p.mass * p.z_keel for p in parts) / sum(p.mass for p in parts)


def _seven_seconds(results: dict[str, Any], add: Any) -> None:
    """Add the thesis's statement on the 7 s regular wave beside fost's amplitudes."""
    amps = results.get("regular", {}).get("history_amplitudes", {})
    if "solid" not in amps or "filled" not in amps:
        return
    w1 = results.get("frequency", {}).get("findings", {}).get("first_sloshing_frequency")
    pf = results.get("frequency", {}).get("findings", {}).get("pitch_peak_filled_2_omega")
    for d, unit in (("Surge", "m"), ("Pitch", "deg")):
        if d not in amps["solid"]:
            continue
        r = amps["filled"][d] / amps["solid"][d]
        why = (
            f"Thesis: surge and pitch are suppressed by sloshing at T = 7 s. fost at 7 s "
            f"({2 * math.pi / 7:.3f} rad/s): {d.lower()} {amps['solid'][d]:.3g} {unit} "
            f"solid, {amps['filled'][d]:.3g} {unit} filled. "
        )
        if d == "Surge" and w1:
            why += (
                f"The surge dip sits at the first sloshing frequency {w1:.4f} rad/s "
                f"({2 * math.pi / w1:.2f} s), not at 7 s; above it the liquid's surge "
                "inertia is negative (it moves against the hull), which lowers the "
                "surge inertia and raises the response."
            )
        elif d == "Pitch" and pf:
            why += (
                f"7 s lies near the filled case's upper coupled pitch mode ({pf:.3f} "
                "rad/s): pitch is raised there, and suppressed only between the two "
                "coupled peaks."
            )
        add(f"{d.lower()} amplitude filled / solid at T = 7 s", "below 1", r, why)


def _irregular_rows(results: dict[str, Any], cases: dict[str, Any], add: Any) -> None:
    """Every number the thesis gives for the irregular sea beside fost's (mean over seeds)."""
    irr = results.get("irregular")
    if not irr:
        return
    t = THESIS_VALUES
    dofs = list(irr.get("dofs", ()))
    stats = irr["stats"]
    window = irr.get("duration", 10800.0)
    short = (
        f" fost's window is {window / 60:g} min (--quick), so its maxima are lower than over 3 h."
        if window < 10800.0
        else ""
    )

    def stat(case: str, dof: str, which: int) -> float | None:
        if case not in stats or dof not in dofs:
            return None
        return float(stats[case][:, dofs.index(dof), which].mean())

    no_drift = (
        "First-order waves only (no mean or slow drift): the soft surge mode (about "
        "72 s) is driven mainly by the difference-frequency drift, so fost's first-"
        "order surge is non-conservative."
    )
    for case, key in (
        ("solid", "irregular_surge_max_solid"),
        ("filled", "irregular_surge_max_filled"),
    ):
        add(f"irregular surge max, {case} (m)", t[key], stat(case, "Surge", 0), no_drift + short)
    add(
        "irregular surge mean (m)",
        t["irregular_surge_mean"],
        stat("solid", "Surge", 2),
        "The thesis's 'mean drift'. fost: no mean drift force in first-order runs, so the mean "
        "surge is the numerical zero of a zero-mean sea.",
    )
    for case, key in (
        ("solid", "irregular_heave_max_solid"),
        ("filled", "irregular_heave_max_filled"),
    ):
        add(
            f"irregular heave max, {case} (m)",
            t[key],
            stat(case, "Heave", 0),
            "fost's heave period is 9.61 s against the thesis's 6.75 s (the loading, see the "
            "natural periods), so its heave response to a Tp 7 s sea differs. The thesis's "
            "filled 1.09 m against solid 0.82 m contradicts its own finding that heave is "
            "unchanged; fost's filled and solid heave agree (the liquid moves rigidly in "
            "heave)." + short,
        )
    for case in ("solid", "filled"):
        add(
            f"irregular pitch max, {case} (deg)",
            t["irregular_pitch_max"],
            stat(case, "Pitch", 0),
            "Thesis: 'about 3 deg'." + short,
        )
    drift = irr.get("drift", {})
    dstats = drift.get("stats", {})

    def dstat(case: str, dof: str, which: int) -> Any:
        if case not in dstats or dof not in dofs:
            return "not computed"
        return float(dstats[case][:, dofs.index(dof), which].mean())

    used = ", ".join(f"{n} {u}" for n, u in drift.get("used", {}).items())
    why = (
        f"With mean and slow drift (fost.simulate second_order, model used: {used}); "
        if dstats
        else "Drift not computed: " + str(drift.get("reason", "")) + ". "
    )
    k11 = float(cases["solid"].total_stiffness[0, 0]) if "solid" in cases else float("nan")
    mean_solid = dstat("solid", "Surge", 2)
    explain = ""
    if dstats and isinstance(mean_solid, float) and mean_solid > 0:
        # The thesis's mean offset implies its mean drift force (same surge stiffness); Newman's
        # slow-drift force spectrum scales with D^2, so its response std with the force.
        ratio = t["irregular_surge_mean"] / mean_solid
        std_s = dstat("solid", "Surge", 3)
        max_s = dstat("solid", "Surge", 0)
        peak = (max_s - mean_solid) / std_s if isinstance(std_s, float) and std_s > 0 else 0.0
        estimate = t["irregular_surge_mean"] + ratio * float(std_s) * peak
        explain = (
            f" The thesis's mean offset {t['irregular_surge_mean']:g} m implies a mean drift "
            f"force of {t['irregular_surge_mean'] * k11 / 1e3:.0f} kN at this surge stiffness "
            f"({k11:.3g} N/m), {ratio:.2f} of fost's {mean_solid * k11 / 1e3:.0f} kN: the thesis's "
            "natural periods point to a shallower draft than the derived loading's 12.9 m "
            "(see the natural periods), and a shallower box lets more of a 7 s wave (76 m "
            "long) pass beneath it, so it reflects, and drifts, less. Newman's slow-drift force "
            "spectrum scales with D^2, so scaling fost's slow-drift std by the same ratio gives "
            f"a maximum of about {estimate:.2f} m (fost's peak factor {peak:.2f}; thesis "
            f"{t['irregular_surge_max_solid']:g} m"
            + (", close" if abs(estimate / t["irregular_surge_max_solid"] - 1) < 0.25 else "")
            + "). The rest is the surge period (fost 72 s, thesis 47 s) and the assumed 2 % "
            "surge damping (the thesis's is lost); Aranha's wave-drift damping "
            "(wave_drift_damping=True, off here) adds about 40 % to it in the thesis's sea (Hs 2 "
            "m, Tp 7 s) and lowers the surge std by about 14 % (3 seeds, measured on this model)."
        )
    for case, key in (
        ("solid", "irregular_surge_max_solid"),
        ("filled", "irregular_surge_max_filled"),
    ):
        add(
            f"irregular surge max with drift, {case} (m)",
            t[key],
            dstat(case, "Surge", 0),
            why
            + (
                "the thesis's maxima include its drift (SIMO with its drift coefficients)."
                + explain
                if dstats
                else ""
            )
            + short,
        )
    add(
        "irregular surge mean with drift, solid (m)",
        t["irregular_surge_mean"],
        mean_solid,
        why
        + (
            "mean offset = mean drift force 2 int S D dw / surge mooring stiffness; the drift "
            "coefficients are fost's far-field drift of the body's own motions (Fig. 3.8)."
            + explain
            if dstats
            else ""
        ),
    )
    for case, key in (
        ("solid", "irregular_heave_max_solid"),
        ("filled", "irregular_heave_max_filled"),
    ):
        add(
            f"irregular heave max with drift, {case} (m)",
            t[key],
            dstat(case, "Heave", 0),
            why
            + (
                "the far-field drift has no heave component and the slow surge barely couples "
                "into heave, so heave is as in the first-order runs (reason above)."
                if dstats
                else ""
            )
            + short,
        )
    for case in ("solid", "filled"):
        add(
            f"irregular pitch max with drift, {case} (deg)",
            t["irregular_pitch_max"],
            dstat(case, "Pitch", 0),
            why
            + (
                "the slow surge couples into pitch only through the moorings' small lever "
                "arm, so pitch is nearly as in the first-order runs. Thesis: 'about 3 deg'."
                if dstats
                else ""
            )
            + short,
        )


def _implied_inertia(period: float, stiffness: float) -> float:
    return stiffness * (period / (2 * math.pi)) ** 2


def run_checks(
    report: Report, cases: dict[str, Any], results: dict[str, Any], *, thesis: bool = True
) -> Table | None:
    """Each number the thesis reports beside fost's, with the difference and the reason.

    With ``thesis=False`` (a fill other than the thesis's 40 %) nothing is compared: the
    section says so and no table is written.
    """
    if not thesis:
        report.section(
            "Checks against the thesis",
            "The thesis studied 40 % fill only; its "
            "numbers do not apply to this fill, so none is compared here. Run "
            "fost demo (fill 0.4) for the checks.",
        )
        return None
    solid, filled = cases["solid"], cases.get("filled")
    decay = results["decay"]["solid"]
    t = THESIS_VALUES
    props = solid.fost_properties
    k11 = float(solid.total_stiffness[0, 0])
    c33 = float(solid.total_stiffness[2, 2])
    c55 = float((solid.total_stiffness + solid._tank_restoring())[4, 4])
    rows: list[list[Any]] = []

    def add(q: str, thesis: Any, value: Any, why: str) -> None:
        try:
            diff = f"{100 * (float(value) / float(thesis) - 1):+.1f} %"
        except (TypeError, ValueError, ZeroDivisionError):
            diff = ""
        rows.append([q, thesis, value, diff, why])

    i1, i3, i5 = (dof_index(solid, d) for d in ("Surge", "Heave", "Pitch"))
    m = props.mass
    a11 = float(solid.hydro.added_mass[0, i1, i1])
    a33 = float(
        np.interp(
            2 * math.pi / decay["Heave"].period,
            solid.hydro.omega,
            solid.hydro.added_mass[:, i3, i3],
        )
    )
    add(
        "surge natural period (s)",
        t["natural_period_surge"],
        decay["Surge"].period,
        f"T = 2 pi sqrt((m + A11) / k): fost has m = {m:.3g} kg, A11(0.08 rad/s) = {a11:.3g} "
        f"kg, k = {k11:.3g} N/m; the thesis's 47.16 s implies m + A11 = "
        f"{_implied_inertia(t['natural_period_surge'], k11):.3g} kg, a much lighter loading.",
    )
    add(
        "heave natural period (s)",
        t["natural_period_heave"],
        decay["Heave"].period,
        f"C33 = {c33:.4g} N/m is fixed by the waterplane; the thesis's 6.75 s implies m + A33 "
        f"= {_implied_inertia(t['natural_period_heave'], c33):.3g} kg against fost's "
        f"{m + a33:.3g} kg. Capytaine runs of this box (2 m panels, z_G = -1 m) give 6.76 s "
        "only at a draft near 3 m, "
        "which the concrete's own weight (1.25e7 kg, a 10 m draft) rules out.",
    )
    add(
        "pitch natural period (s)",
        t["natural_period_pitch"],
        decay["Pitch"].period,
        f"With C55 = {c55:.3g} N m/rad. The same Capytaine runs give 9.75 s near a draft of "
        "7.5 m; the "
        "derived loading's pitch lands close to it while heave and surge cannot: no single "
        "draft reproduces all three thesis periods.",
    )
    for d, key in (("Surge", "surge"), ("Heave", "heave"), ("Pitch", "pitch")):
        add(
            f"{key} damping ratio",
            t[f"damping_ratio_{key}"],
            decay[d].damping_ratio,
            "Radiation damping at fost's natural frequency plus the assumed viscous "
            "damping (2 % surge and pitch, 0 heave); the thesis's viscous values were lost.",
        )
    if filled is not None:
        tank = filled.tanks[0][0]
        wx = np.asarray(tank.natural_frequencies(2)["x"], float)
        w1 = float(wx[0])
        add(
            "first sloshing period (s)",
            t["sloshing_resonance_stated"],
            2 * math.pi / w1,
            "Thesis: 'resonant frequency at about 8.3' (sic: no unit; as a period in s it is "
            "the first mode). fost: w1^2 = g (xi_1 / R) tanh(xi_1 h / R), xi_1 = 1.8412, R = "
            "16 m, h = 5.28 m (Abramson 1966).",
        )
        add(
            "sloshing period stated in the text (s)",
            t["sloshing_period_stated"],
            2 * math.pi / w1,
            "Thesis: 'sloshing period around 5 s'. Contradicted by the thesis's own 8.3 and by "
            f"the tank: its first mode is {2 * math.pi / w1:.2f} s, its second "
            f"{2 * math.pi / float(wx[1]):.2f} s; no mode of this tank is near 5 s.",
        )
    kx, ky, kz = props.radii_of_gyration
    add(
        "radius of gyration roll/pitch (m)",
        t["radius_of_gyration_pitch"],
        ky,
        "From the parts about G with the oil frozen; the thesis's reference point and its "
        "treatment of the oil are not stated.",
    )
    add("radius of gyration yaw (m)", t["radius_of_gyration_yaw"], kz, "From the parts.")
    kg_empty = _kg_empty(props)
    roof = props.part("roof")
    kg_roof_top = (
        kg_empty * props.structure_mass + roof.mass * (props.geometry.height - roof.z_keel)
    ) / props.structure_mass
    add(
        "VCG of the empty structure above the keel (m)",
        t["vcg_empty_structure"],
        kg_empty,
        "Not adopted: from the parts of Table 3.1 (slab at 0.75 m, walls at 8.1 m, roof at "
        f"{roof.z_keel:.2f} m); even the roof's whole mass at the top (20 m) gives only "
        f"{kg_roof_top:.2f} m, so 7.82 m needs mass that Table 3.1 does not list (or another "
        "reference). Adopting it would move the derived KG away from the stated geometry.",
    )
    add(
        "surge mooring stiffness (N/m)",
        2e5,
        k11,
        "Four 1e5 N/m springs at 45 deg: 4 k cos^2 45 = 2e5, plus the pretension's T0 / L.",
    )
    fd = results.get("frequency", {}).get("findings", {})
    if fd:
        add(
            "filled/solid surge RAO at w1",
            "nearly 0",
            fd.get("surge_ratio_at_sloshing"),
            "The hinge point of mode 1 stands still at w1 (docs/sloshing.md sec. 10).",
        )
        add("pitch resonance peaks, solid", 1, fd.get("pitch_peaks_solid"), "")
        add(
            "pitch resonance peaks, filled",
            2,
            fd.get("pitch_peaks_filled"),
            "Hull pitch and the first sloshing mode form two coupled modes.",
        )
        add(
            "heave max relative difference filled/solid",
            "unchanged",
            fd.get("heave_max_relative_difference"),
            "A centred upright tank's liquid moves rigidly in heave (no linear sloshing).",
        )
    reg = results.get("regular", {})
    if "solid" in reg:
        worst = max(float(np.abs(e).max()) for e in reg["solid"]["relative"].values())
        add(
            "solid TD vs FD RAO, largest |diff| (all periods, DOFs)",
            "within 2 % (goal)",
            worst,
            "Same linear body in both domains; the residual is the transient and the time step.",
        )
    if "filled" in reg:
        worst = max(float(np.abs(e).max()) for e in reg["filled"]["relative"].values())
        add(
            "filled TD vs FD RAO, largest |diff|",
            "",
            worst,
            "Causal modal tank model against the frequency-domain tank load.",
        )
    _seven_seconds(results, add)
    _irregular_rows(results, cases, add)
    table = Table(
        "checks",
        ["quantity", "thesis", "fost", "difference", "why"],
        rows,
        "Each number the thesis reports beside fost's.",
    )
    report.section(
        "Checks against the thesis",
        "Differences in the natural periods follow "
        "from the loading: the thesis's own periods imply a much lighter structure "
        "than its concrete geometry weighs, and cannot all hold for this hull at "
        "any one draft, so fost reports its physically consistent loading instead "
        "of tuning to them.",
    )
    report.table(table)
    return table
