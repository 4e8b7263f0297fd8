"""Capytaine 3.0.0's pitfalls on a wall-sided hull, and their remedies (used by :mod:`fost.bem`).

Each is measured on the FOST hull (35 m square box, 12.9 m draft, 30 m of water):

1. The cached ``NestedBlockCirculantMatrix.to_BlockCirculantMatrix`` (an ``lru_cache``) keeps
   every frequency's matrices alive when both symmetry planes are used (20.7 GB with 1 m
   panels): frequencies are solved one at a time and that cache is cleared after each
   (:func:`clear_block_circulant_cache`).
2. The finite-depth Green function's Prony fit uses a loose tolerance (1e-4) and an unseeded
   random perturbation of its sampling (``capytaine.tools.prony_decomposition.RNG``): A33(inf)
   scattered by percents between runs and B33 went negative at high frequency.
   :class:`TightProny` substitutes the tightest tolerance of ``PRONY_TOLERANCES`` the fit
   reaches, reseeds the generator before every fit and records the tolerance used. A(inf) is
   cross-checked by an independent method of images (:func:`added_mass_inf_images`).
3. Capytaine refuses kh <= 0.1 at finite depth, and its fit fails at any tolerance up to about
   kh = 0.15: the grid starts at the lowest kh where the seeded fit works
   (:func:`lowest_fittable_kh`). A33 grows without bound (logarithmically) as w -> 0 at finite
   depth (shallow-water limit), so no A(0) is written.
4. w = inf is solved without the lid (a lid at z = 0 shifts A33(inf) by about -1 %).
5. With the lid, B_ii at the highest frequencies can come out slightly negative: values down to
   a tolerance of the DOF's peak are clipped to 0 and listed (:func:`clip_negative_damping`);
   anything more negative is refused.
6. FinGreen3D returns NaN with a lid at z = 0: the Delhommeau Green function is used.

Capytaine is imported inside the functions, never at module import.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .errors import NumericalError

__all__ = [
    "PRONY_SEED",
    "PRONY_TOLERANCES",
    "TightProny",
    "added_mass_inf_images",
    "clear_block_circulant_cache",
    "clip_negative_damping",
    "image_series",
    "lowest_fittable_kh",
    "omega_at_kh",
]

#: Prony-fit tolerances (mean-square error of the fitted kernel), tightest first.
PRONY_TOLERANCES = (1e-12, 1e-10, 1e-8, 1e-6, 1e-4)
PRONY_SEED = 20170601
DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")


def omega_at_kh(kh: float, depth: float, *, g: float = 9.81) -> float:
    """Frequency (rad/s) at which k h = ``kh`` at ``depth`` (dispersion w^2 = g k tanh(k h))."""
    k = kh / depth
    return math.sqrt(g * k * math.tanh(kh))


@functools.cache
def lowest_fittable_kh(*, start: float = 0.105, step: float = 0.005, stop: float = 1.0) -> float:
    """Smallest k h (from ``start`` by ``step``) at which the seeded Prony ladder succeeds.

    Capytaine 3.0 refuses k h <= 0.1 outright and, on this fit, fails at every tolerance up to
    k h of about 0.15 (measured); the frequency grid starts there (pitfall 3). Nemoh's Fortran
    fit accepts lower k h but gave A33 non-monotonic in omega there, so it is not used. The
    fit is seeded, so the answer is cached per process.
    """
    import capytaine as cpt
    from capytaine.green_functions.abstract_green_function import GreenFunctionEvaluationError

    gf = cpt.Delhommeau()
    with TightProny():
        for kh in np.arange(start, stop, step):
            try:
                gf.find_best_exponential_decomposition(float(kh))
            except (GreenFunctionEvaluationError, NotImplementedError):
                continue
            return float(kh)
    raise NumericalError(
        f"no Prony fit of the finite-depth Green function for kh in [{start}, {stop}]"
    )


def clear_block_circulant_cache() -> None:
    """Drop the matrices Capytaine 3.0 caches in ``to_BlockCirculantMatrix`` (pitfall 1)."""
    from capytaine.tools.block_circulant_matrices import NestedBlockCirculantMatrix

    NestedBlockCirculantMatrix.to_BlockCirculantMatrix.cache_clear()


class TightProny:
    """Patch Capytaine's finite-depth Prony fit: tightest working tolerance, fixed seed (pitfall 2).

    Capytaine's ``Delhommeau.find_best_exponential_decomposition`` calls the module-level
    ``find_best_exponential_decomposition`` of ``capytaine.green_functions.delhommeau`` with
    ``tol=1e-4``; while this context is active that name is replaced by a wrapper trying the
    tolerances of ``tolerances`` (tightest first) with the random sampling generator reseeded to
    ``seed`` before each try. ``used`` lists (tolerance, number of exponentials) per fit.
    """

    def __init__(self, tolerances: Sequence[float] = PRONY_TOLERANCES, seed: int = PRONY_SEED):
        self.tolerances = tuple(sorted(tolerances))
        self.seed = seed
        self.used: list[tuple[float, int]] = []

    def __enter__(self) -> TightProny:
        import capytaine.green_functions.delhommeau as dh
        import capytaine.tools.prony_decomposition as pd

        self._dh, self._pd = dh, pd
        self._orig_fit = dh.find_best_exponential_decomposition
        self._orig_rng = pd.RNG
        orig = self._orig_fit

        def fit(
            f: Any, x_min: float, x_max: float, n_exp_range: Any, *, tol: float = 1e-4, **kw: Any
        ) -> Any:
            last: Exception | None = None
            for t in self.tolerances:
                pd.RNG = np.random.default_rng(self.seed)
                try:
                    a, lamda = orig(f, x_min, x_max, n_exp_range, tol=t, **kw)
                except pd.PronyDecompositionFailure as exc:
                    last = exc
                    continue
                self.used.append((t, len(a)))
                return a, lamda
            raise pd.PronyDecompositionFailure(f"no fit at tolerances {self.tolerances}") from last

        dh.find_best_exponential_decomposition = fit
        dh.Delhommeau.find_best_exponential_decomposition.cache_clear()
        return self

    def __exit__(self, *exc: object) -> None:
        self._dh.find_best_exponential_decomposition = self._orig_fit
        self._pd.RNG = self._orig_rng
        self._dh.Delhommeau.find_best_exponential_decomposition.cache_clear()


def rigid_normal_velocities(centers: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Return n . (u + theta x r), unit rigid motions about (0, 0, 0), per face (n_faces, 6)."""
    r, n = centers, normals
    rxn = np.cross(r, n)  # n . (theta x r) = theta . (r x n)
    return np.column_stack([n, rxn])


def image_series(depth: float, n_images: int) -> list[tuple[float, bool, int]]:
    """Images of a Rankine source for w = inf at finite depth: (shift, mirrored, sign).

    At infinite frequency the free-surface condition is phi = 0 at z = 0 (odd reflection) and the
    bottom z = -h is a wall (even reflection). Composing both gives, for a source at zeta, images
    at zeta + 2 h n with sign (-1)^n and at -zeta + 2 h n with sign -(-1)^n, n in Z (the n = 0
    term of the first set is the source itself); pairs at equal n decay as n^-2.
    """
    out: list[tuple[float, bool, int]] = [(0.0, True, -1)]
    for k in range(-n_images, n_images + 1):
        if k:
            out.append((2 * depth * k, False, (-1) ** k))
            out.append((2 * depth * k, True, -((-1) ** k)))
    return out


def added_mass_inf_images(
    mesh: Any, depth: float, *, rho: float = 1025.0, n_images: int = 10
) -> np.ndarray:
    """Infinite-frequency added mass (6, 6) by a Rankine source method with explicit images.

    An estimate independent of Capytaine's finite-depth wave Green function (pitfall 2 check):
    the source strength solves (1/2 + K) sigma = V_n with K the Rankine normal-derivative
    influence of the body and its images (:func:`image_series`), phi = S sigma, and
    A_ij = -rho int phi_j V_n,i dS (Newman 1977, *Marine Hydrodynamics*, sec. 4.13). The panel
    integrals are Capytaine's Rankine ones (``Delhommeau.evaluate_rankine_only``); depth = inf
    keeps only the z = 0 image. The series is truncated at ``n_images`` periods and the last
    two partial sums averaged. Rigid motions are about (0, 0, 0).
    """
    import capytaine as cpt

    m = mesh.merged() if hasattr(mesh, "merged") else mesh
    gf = cpt.Delhommeau()

    def image(shift: float, mirrored: bool) -> Any:
        v = m.vertices.copy()
        if mirrored:
            v[:, 2] = -v[:, 2]
        v[:, 2] += shift
        return cpt.Mesh(vertices=v, faces=m.faces, auto_check=False)

    s0, k0 = gf.evaluate_rankine_only(m, m)
    s, k = np.array(s0, dtype=float), np.array(k0, dtype=float)
    series = [(0.0, True, -1)] if math.isinf(depth) else image_series(depth, n_images)
    last_pair = (np.zeros_like(s), np.zeros_like(k))
    for shift, mirrored, sign in series:
        si, ki = gf.evaluate_rankine_only(
            m, image(shift, mirrored), diagonal_term_in_double_layer=False
        )
        s += sign * si
        k += sign * ki
        if not math.isinf(depth) and abs(shift) == 2 * depth * n_images:
            last_pair = (last_pair[0] + sign * si, last_pair[1] + sign * ki)
    # average of the partial sums with and without the outermost period
    s -= 0.5 * last_pair[0]
    k -= 0.5 * last_pair[1]
    vn = rigid_normal_velocities(m.faces_centers, m.faces_normals)
    sigma = np.linalg.solve(k, vn)
    phi = s @ sigma
    return np.asarray(-rho * (vn * m.faces_areas[:, None]).T @ phi)


def clip_negative_damping(
    ds: Any, tol: float, dofs: Sequence[str] = DOFS
) -> list[dict[str, float | str]]:
    """Clip slightly negative diagonal damping of ``ds`` to 0 in place, return what was clipped.

    A value of B_ii below ``-tol`` times the DOF's peak |B_ii| raises :class:`NumericalError`
    (pitfall 5: a mesh or lid problem, not rounding).
    """
    notes: list[dict[str, float | str]] = []
    b = ds["radiation_damping"]
    finite = np.isfinite(ds["omega"].values)
    for dof in dofs:
        bii = b.sel(influenced_dof=dof, radiating_dof=dof).values
        peak = float(np.nanmax(np.abs(bii[finite])))
        neg = finite & (bii < 0)
        for idx in np.flatnonzero(neg):
            rel = float(-bii[idx] / peak)
            if rel > tol:
                raise NumericalError(
                    f"B[{dof},{dof}] = {bii[idx]:.4g} at omega = {ds['omega'].values[idx]:.4g} "
                    f"rad/s is {rel:.2%} of its peak below zero (> {tol:.2%}): not clipping; "
                    "refine the mesh or move the lid"
                )
            notes.append(
                {
                    "dof": dof,
                    "omega": float(ds["omega"].values[idx]),
                    "value": float(bii[idx]),
                    "fraction_of_peak": rel,
                }
            )
            b.loc[
                {"influenced_dof": dof, "radiating_dof": dof, "omega": ds["omega"].values[idx]}
            ] = 0.0
    return notes
