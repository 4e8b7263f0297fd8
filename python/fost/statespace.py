"""State-space realisation of the radiation memory force.

    x' = A x + B v,    mu = C x + D v    ~    mu(t) = int_0^t K(t - s) v(s) ds,

so that the radiation force is F_rad = -A_inf x'' - mu. Each non-zero DOF pair (i, j) has its
own small SISO block (input: velocity of DOF j; output: force in DOF i) in real modal form:
1x1 blocks [s] for real poles and 2x2 blocks [[sigma, w], [-w, sigma]] for complex pairs, so
that a time integrator costs O(number of states) per step. Method: Kung's Hankel-SVD
realisation for the poles (Kung 1978; Kristiansen, Egeland & Fossen 2005), least squares for the
amplitudes, order from tolerances on K(t), B(w) and A(w); stability by construction (poles
reflected into the left half-plane, Perez & Fossen 2009), passivity checked on the diagonal.
The numerics are in the Rust core (``fost_core::statespace``).
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from . import _validate as v
from ._exchange import implementation
from .errors import InputError
from .hydro import HydroData
from .kernel import Kernel, estimate_added_mass_inf, retardation
from .statespace_shared import SharedStateSpace, fit_shared

__all__ = ["PairBlock", "StateSpace", "fit_state_space"]


@dataclass(frozen=True)
class PairBlock:
    """The realisation of one DOF pair: mu_i += c . x, x' = a x + b v_j.

    Attributes
    ----------
    i, j
        Output DOF (force) and input DOF (velocity).
    offset
        Index of the block's first state in the assembled state vector.
    a, b, c
        Block matrices (r, r), (r,), (r,): 1x1 real poles and 2x2 [[s, w], [-w, s]] blocks.
    k_error, b_error, a_error
        max |fit - data| / max |data| of K(t), of B(w) and of A(w) - A_inf (NaN where the
        data were not given).
    min_damping
        min_w Re K_fit^(w) / max|B| on the diagonal (>= -1e-3: passive); NaN off the diagonal.
    converged
        All tolerances met within ``max_order``.
    reflected
        Number of right-half-plane poles reflected.

    """

    i: int
    j: int
    offset: int
    a: NDArray[np.float64]
    b: NDArray[np.float64]
    c: NDArray[np.float64]
    k_error: float
    b_error: float
    a_error: float
    min_damping: float
    converged: bool
    reflected: int

    @property
    def order(self) -> int:
        """Number of states of this block."""
        return int(self.b.size)


# the column layouts of the per-pair fit's tables, defined once in the binding
_STAT = {name: k for k, name in enumerate(_core.PAIR_STATS)}
_PARAM = {name: k for k, name in enumerate(_core.MODE_PARAMS)}
# the core realisation of each StateSpace (see StateSpace._realisation)
_REALISATIONS: weakref.WeakKeyDictionary[StateSpace, _core.ModalFit] = weakref.WeakKeyDictionary()


def stats_table(rows: list[dict[str, float]]) -> NDArray[np.float64]:
    """Return the ``stats`` table (p, 7) of :class:`StateSpace` from one dict per pair.

    Keys: ``order``, ``k_error``, ``b_error``, ``a_error``, ``min_damping``, ``converged``
    (1 or 0), ``reflected`` (``fost._core.PAIR_STATS``).
    """
    cols = _core.PAIR_STATS
    return np.array([[float(r[c]) for c in cols] for r in rows], dtype=float).reshape(-1, len(cols))


@dataclass(frozen=True, eq=False)
class StateSpace:
    """A fitted realisation of all DOF pairs of a radiation kernel.

    ``mode_pair`` (m, 2) and ``mode_params`` (m, 4) [Re s, Im s, p, q] list the modes: a real
    pole (Im s = 0) contributes p e^{s t}, a complex pair e^{Re s t} (p cos + q sin)(Im s t).
    ``stats`` (p, 7) holds each fitted pair's order, errors, minimum damping, convergence and
    reflected poles (columns ``fost._core.PAIR_STATS``; one by name: :meth:`stat`).
    """

    n_dof: int
    mode_pair: NDArray[np.int64]
    mode_params: NDArray[np.float64]
    stats: NDArray[np.float64]
    fitted_pairs: NDArray[np.int64]
    dropped: NDArray[np.int64]
    settings: dict[str, Any] = field(default_factory=dict)
    dof_names: tuple[str, ...] = ()

    def stat(self, name: str) -> NDArray[np.float64]:
        """Return one column of ``stats`` by name (p,): ``"order"``, ``"k_error"``, ..."""
        try:
            return self.stats[:, _STAT[name]]
        except KeyError:
            raise InputError(f"name: one of {_core.PAIR_STATS}, got {name!r}") from None

    def _param(self, name: str) -> NDArray[np.float64]:
        return self.mode_params[:, _PARAM[name]]

    def _realisation(self) -> _core.ModalFit:
        """Return the core's realisation of the modes table, made once (kept beside the fit)."""
        fit = _REALISATIONS.get(self)
        if fit is None:
            fit = _REALISATIONS[self] = _core.ModalFit(
                self.n_dof,
                np.ascontiguousarray(self.mode_pair),
                np.ascontiguousarray(self.mode_params),
            )
        return fit

    # ------------------------------------------------------------------ matrices
    def _abcd(self) -> tuple[NDArray[np.float64], ...]:
        cache = self.__dict__.get("_abcd_cache")
        if cache is None:
            cache = self._realisation().assemble()
            object.__setattr__(self, "_abcd_cache", cache)
        return cache

    @property
    def a(self) -> NDArray[np.float64]:
        """State matrix A (m, m), block diagonal (real modal form)."""
        return self._abcd()[0]

    @property
    def b(self) -> NDArray[np.float64]:
        """Input matrix B (m, n): velocity of DOF j drives the blocks of pairs (., j)."""
        return self._abcd()[1]

    @property
    def c(self) -> NDArray[np.float64]:
        """Output matrix C (n, m): the memory force mu_i = C[i] x."""
        return self._abcd()[2]

    @property
    def d(self) -> NDArray[np.float64]:
        """Feed-through D (n, n) = 0 (the kernel has no impulsive part)."""
        return self._abcd()[3]

    @property
    def order(self) -> int:
        """Total number of states."""
        return int(self.stat("order").sum()) if self.stats.size else 0

    @property
    def blocks(self) -> list[PairBlock]:
        """One :class:`PairBlock` per fitted pair, in state order."""
        a, b, c, _ = self._abcd()
        out = []
        k = 0
        for (i, j), s in zip(self.fitted_pairs, self.stats, strict=True):
            st = {name: s[k] for name, k in _STAT.items()}
            r = int(st["order"])
            out.append(
                PairBlock(
                    i=int(i),
                    j=int(j),
                    offset=k,
                    a=a[k : k + r, k : k + r].copy(),
                    b=b[k : k + r, int(j)].copy(),
                    c=c[int(i), k : k + r].copy(),
                    k_error=float(st["k_error"]),
                    b_error=float(st["b_error"]),
                    a_error=float(st["a_error"]),
                    min_damping=float(st["min_damping"]),
                    converged=bool(st["converged"]),
                    reflected=int(st["reflected"]),
                )
            )
            k += r
        return out

    @property
    def poles(self) -> NDArray[np.complex128]:
        """All eigenvalues of A (complex pairs listed once each sign)."""
        re, im = self._param("re_s"), self._param("im_s")
        pos = re + 1j * im
        return np.concatenate([pos, np.conj(pos[im > 0])])

    @property
    def stable(self) -> bool:
        """All eigenvalues of A in the open left half-plane."""
        return bool(self.mode_params.size == 0 or (self._param("re_s") < 0).all())

    @property
    def passive(self) -> bool:
        """Re K_fit^(w) >= -1e-3 max B on every diagonal pair (checked on a dense grid)."""
        diag = self.fitted_pairs[:, 0] == self.fitted_pairs[:, 1]
        return bool(np.all(self.stat("min_damping")[diag] >= -1e-3))

    @property
    def converged(self) -> bool:
        """Every pair met its tolerances."""
        return bool(np.all(self.stat("converged") == 1))

    # ------------------------------------------------------------------ responses
    def impulse(self, t: ArrayLike) -> NDArray[np.float64]:
        """Fitted kernel K_fit(t) = C e^{A t} B, (n_t, n, n)."""
        tt = v.real_array(t, "t", (None,))
        return self._realisation().impulse(tt)

    def frequency_response(self, omega: ArrayLike) -> NDArray[np.complex128]:
        """K_fit^(w) = C (i w I - A)^{-1} B, (n_w, n, n): Re = B(w), Im = w (A(w) - A_inf)."""
        w = v.real_array(omega, "omega", (None,))
        return self._realisation().frequency_response(w)

    def report(self) -> str:
        """Return a per-pair table of orders and errors."""
        names = self.dof_names or tuple(str(k) for k in range(self.n_dof))
        lines = [f"{'pair':<40} order  K err    B err    A err    passive"]
        for blk in self.blocks:
            passive = "" if blk.i != blk.j else ("yes" if blk.min_damping >= -1e-3 else "NO")
            lines.append(
                f"{names[blk.i] + ' <- ' + names[blk.j]:<40} {blk.order:>5}  {blk.k_error:7.2e}  "
                f"{blk.b_error:7.2e}  {blk.a_error:7.2e}  {passive}"
                + ("" if blk.converged else "  (not converged)")
            )
        return "\n".join(lines)

    # ------------------------------------------------------------------ persistence
    def save(self, path: str | Path) -> None:
        """Write to a ``.npz`` file (modes, statistics, settings)."""
        np.savez(
            Path(path),
            n_dof=self.n_dof,
            mode_pair=self.mode_pair,
            mode_params=self.mode_params,
            stats=self.stats,
            fitted_pairs=self.fitted_pairs,
            dropped=self.dropped,
            settings=np.array(repr(self.settings)),
            dof_names=np.array(self.dof_names, dtype=str),
        )

    @classmethod
    def load(cls, path: str | Path) -> StateSpace:
        """Read a file written by :meth:`save`."""
        import ast

        with np.load(Path(path), allow_pickle=False) as z:
            return cls(
                n_dof=int(z["n_dof"]),
                mode_pair=z["mode_pair"],
                mode_params=z["mode_params"],
                stats=z["stats"],
                fitted_pairs=z["fitted_pairs"],
                dropped=z["dropped"],
                settings=ast.literal_eval(str(z["settings"])),
                dof_names=tuple(str(s) for s in z["dof_names"]),
            )

    def to_netcdf(self, path: str | Path, time: ArrayLike | None = None) -> Path:
        """Write to NetCDF4: the modes exactly, and K_fit on ``time`` (default 0..60 s)."""
        t = None if time is None else np.asarray(time, float)
        return implementation("StateSpace.to_netcdf")(self, path, t)

    @classmethod
    def from_netcdf(cls, path: str | Path) -> StateSpace:
        """Read a file written by :meth:`to_netcdf` (exactly)."""
        return implementation("StateSpace.from_netcdf")(path)

    def to_hydrodyn(self, path: str | Path) -> Path:
        """Write an OpenFAST HydroDyn ``.ss`` file (RdtnMod = 2): :func:`fost.write_hydrodyn_ss`."""
        return implementation("StateSpace.to_hydrodyn")(self, path)

    def __repr__(self) -> str:
        return (
            f"StateSpace({self.n_dof} DOF, {len(self.fitted_pairs)} pairs, {self.order} states, "
            f"stable={self.stable}, passive={self.passive}, converged={self.converged})"
        )


def _default_times(hd: HydroData, duration: float) -> NDArray[np.float64]:
    dt = min(0.05, np.pi / (4.0 * float(hd.omega[-1])))
    n = int(np.ceil(duration / dt)) + 1
    return np.linspace(0.0, duration, n)


# where about a natural frequency w_n the response peak lies: the kernel's added mass
# A(w) - A_inf (mostly > 0 below the data) lowers it, the damping widens it
_ANCHOR_FACTORS = (0.6, 0.7, 0.8, 0.9, 1.0, 1.1)


def _anchors(body_matrices: tuple[NDArray[np.float64], ...], n: int) -> list[float]:
    """Return the per-pair fit's anchor frequencies (rad/s).

    About each undamped natural frequency of the hull block (the first ``n`` DOFs, those of the
    kernel) of the body's (M + A_inf, C): the generalised symmetric eigenproblem C v = w^2 M v.
    """
    import scipy.linalg

    mm, kk = body_matrices[0][:n, :n], body_matrices[2][:n, :n]
    ev = scipy.linalg.eigh(0.5 * (kk + kk.T), 0.5 * (mm + mm.T), eigvals_only=True)
    wn = np.unique(np.sqrt(ev[ev > 1e-12 * max(1.0, float(np.abs(ev).max()))]).round(10))
    return sorted({float(f * w) for w in wn for f in _ANCHOR_FACTORS})


def fit_state_space(
    source: Kernel | HydroData,
    *,
    hd: HydroData | None = None,
    tol: float = 0.01,
    freq_tol: float = 0.01,
    max_order: int | None = None,
    drop_tol: float = 1e-2,
    duration: float = 100.0,
    hankel_samples: int = 240,
    repair_passivity: bool = True,
    method: str = "auto",
    body_matrices: tuple[NDArray[np.float64], ...] | None = None,
    motion_tol: float = 0.002,
) -> StateSpace | SharedStateSpace:
    """Fit a stable state-space realisation of the radiation memory force.

    ``method="shared"`` realises the whole kernel matrix at once with shared poles
    (:class:`~fost.SharedStateSpace`: block-Hankel ERA or vector fitting, then balanced
    truncation to the smallest order that meets the tolerances); ``method="per_pair"`` fits each
    DOF pair on its own (:class:`StateSpace`); ``method="auto"`` (default) fits both and takes
    the one with fewer states among those that meet every tolerance and are passive (the shared
    one on a tie), else the per-pair fit. The shared
    poles come from ERA of the impulse response or, where that meets no tolerance (real BEM
    kernels, whose fast initial decays ERA drops), from vector fitting of the kernel's
    transform, weighted by the body's response when ``body_matrices`` are given; an accurate
    vector fit that is not passive has its residues perturbed until it is (least weighted
    change, Gustavsen & Semlyen 2001) and is kept if it still meets the tolerances. The
    shared realisation is smaller whenever pairs share modes
    (a fully coupled hull, several bodies, when it converges); the per-pair fit can be smaller
    for a kernel whose few non-zero pairs have unrelated poles, and repairs the passivity of a
    diagonal pair (the shared fit reports it).

    Parameters
    ----------
    source
        A :class:`~fost.Kernel` (uniformly sampled) or a :class:`~fost.HydroData` (its kernel is
        computed with :func:`~fost.retardation` defaults over ``duration``).
    hd
        Frequency-domain data to check the fit against (B(w), A(w) - A_inf); taken from
        ``source`` when that is a HydroData.
    tol
        Tolerance on max_t |K_fit - K| / max_t |K| per pair (shared: relative to
        sqrt(max|K_ii| max|K_jj|)).
    freq_tol
        Tolerance on max_w |Re K_fit^ - B| / max|B| and on the added mass, per pair (shared:
        relative to sqrt(max|B_ii| max|B_jj|)).
    max_order
        Largest number of states per pair (per_pair, default 48) or in all (shared, default
        160).
    drop_tol
        Pairs with max|K_ij| < drop_tol sqrt(max|K_ii| max|K_jj|) are dropped (zero). With
        ``hd``, DOFs without radiation damping to speak of (max_w |B_ii| < 1e-6 w_max
        max_w |A_ii|, e.g. the yaw of an axisymmetric body, whose kernel is numerical noise) are
        dropped with all their pairs.
    duration
        Kernel length (s) when ``source`` is a HydroData.
    hankel_samples
        Kernel samples in Kung's Hankel matrix (the kernel is decimated to about this many).
    repair_passivity
        Refit a diagonal pair whose damping Re K_fit^(w) goes negative with soft constraints
        Re K_fit^(w) = 0 there (kept when still within the tolerances); violations that remain,
        usually inherited from negative damping in the data, are reported (``min_damping``).
        Per-pair fit only.
    method
        ``"auto"``, ``"shared"`` or ``"per_pair"`` (above).
    body_matrices
        Shared fit: the body's (mass incl. A_inf, linear damping, stiffness), each (n + m,
        n + m) as :meth:`fost.Body.augmented_matrices` gives them; the fit then also meets
        ``motion_tol`` on the relative change of the body's response caused by the fit's error,
        max_w ||W Z^-1 i w (K_fit^ - K^) W^-1||_F over the data band and the body's natural
        frequencies (Z the impedance, W = diag(sqrt(M_ii)), K^ the transform of the sampled
        kernel). :class:`fost.Body` passes them when it fits its own realisation, with its lines
        and connectors linearised (:meth:`fost.Body.linearised_matrices`). Per-pair fit: each
        pair's transform is held to the kernel's at 0.6 to 1.1 times each undamped natural
        frequency (anchors, ``settings["anchors"]``): a lightly damped mode below the data (the
        FOST's 63 s surge on its lines) responds to the kernel's transform there, which the
        time-domain fit alone leaves free (22 % off in surge damping without them). A pair is
        refitted with its anchors only where its plain fit's miss there, w |dK^_ij| /
        sqrt(|Z_ii| |Z_jj|) with Z the body's diagonal impedance, exceeds ``tol``.
    motion_tol
        Tolerance on that motion-weighted error.

    Returns
    -------
    StateSpace or SharedStateSpace

    """
    if isinstance(source, HydroData):
        hd = source
        kernel = retardation(hd, _default_times(hd, float(duration)))
    elif isinstance(source, Kernel):
        kernel = source
    else:
        raise InputError(f"source: expected a Kernel or HydroData, got {type(source).__name__}")
    freq: dict[str, Any] = {}
    exclude: list[int] = []
    if hd is not None:
        bmax = np.abs(np.diagonal(hd.damping, axis1=1, axis2=2)).max(axis=0)
        amax = np.abs(np.diagonal(hd.added_mass, axis1=1, axis2=2)).max(axis=0)
        exclude = [int(i) for i in np.flatnonzero(bmax < 1e-6 * hd.omega[-1] * amax)]
        if hd.n_dof != kernel.n_dof:
            raise InputError(f"hd: {hd.n_dof} DOF but the kernel has {kernel.n_dof}")
        ainf = kernel.added_mass_inf if kernel.added_mass_inf is not None else hd.added_mass_inf
        if ainf is None:
            ainf, _ = estimate_added_mass_inf(hd)
        freq = {
            "omega": hd.omega,
            "damping": hd.damping,
            "excess_added_mass": np.ascontiguousarray(hd.added_mass - ainf[None]),
        }
    if method == "auto":
        shared = fit_state_space(
            kernel,
            hd=hd,
            tol=tol,
            freq_tol=freq_tol,
            max_order=max_order,
            hankel_samples=hankel_samples,
            method="shared",
            body_matrices=body_matrices,
            motion_tol=motion_tol,
        )
        per_pair = fit_state_space(
            kernel,
            hd=hd,
            tol=tol,
            freq_tol=freq_tol,
            max_order=max_order,
            drop_tol=drop_tol,
            hankel_samples=hankel_samples,
            repair_passivity=repair_passivity,
            method="per_pair",
            body_matrices=body_matrices,
        )
        # the smaller of the accurate passive models (the shared one on a tie); per pair when
        # neither is both
        good = [m for m in (shared, per_pair) if m.converged and m.passive]
        if good:
            return min(good, key=lambda m: m.order)
        return per_pair
    if method == "shared":
        mo = 160 if max_order is None else int(max_order)
        # a DOF whose own kernel is rounding noise (e.g. the yaw of an axisymmetric body, 1e-16
        # of the others) would be scaled up to the others' size in the realisation: leave it out
        peaks = np.abs(np.einsum("tii->ti", kernel.values)).max(axis=0)
        exclude = sorted(
            set(exclude) | {int(i) for i in np.flatnonzero(peaks <= 1e-10 * peaks.max())}
        )
        core_fit = fit_shared(
            kernel.t,
            kernel.values,
            freq=freq,
            body_matrices=body_matrices,
            motion_tol=motion_tol,
            tol=tol,
            freq_tol=freq_tol,
            max_order=mo,
            drop_tol=drop_tol,
            hankel_samples=hankel_samples,
            exclude=exclude,
        )
        settings_s = {
            "tol": tol,
            "freq_tol": freq_tol,
            "max_order": mo,
            "drop_tol": drop_tol,
            "hankel_samples": hankel_samples,
            "kernel": dict(kernel.settings),
            "excluded": exclude,
            "motion_tol": motion_tol if body_matrices is not None else None,
            "method": "shared poles: block-Hankel ERA (vector fitting where it fails) + balanced "
            "truncation, real modal form",
        }
        return SharedStateSpace._of(core_fit, settings_s, kernel.dof_names)
    if method != "per_pair":
        raise InputError(f"method: expected 'auto', 'shared' or 'per_pair', got {method!r}")
    max_order = 48 if max_order is None else max_order
    anchors = [] if body_matrices is None else _anchors(body_matrices, kernel.n_dof)
    n = kernel.n_dof
    anchor_body = None
    if body_matrices is not None:
        mass, damping, stiffness = (
            [float(x) for x in np.diag(m[:n, :n])] for m in body_matrices[:3]
        )
        anchor_body = (mass, damping, stiffness)
    fit = _core.fit_state_space(
        kernel.t,
        kernel.values,
        tol=float(tol),
        freq_tol=float(freq_tol),
        max_order=int(max_order),
        drop_tol=float(drop_tol),
        hankel_samples=int(hankel_samples),
        exclude=exclude,
        repair_passivity=bool(repair_passivity),
        anchors=anchors,
        anchor_body=anchor_body,
        **freq,
    )
    settings = {
        "tol": tol,
        "freq_tol": freq_tol,
        "max_order": max_order,
        "drop_tol": drop_tol,
        "hankel_samples": hankel_samples,
        "kernel": dict(kernel.settings),
        "excluded": exclude,
        "repair_passivity": repair_passivity,
        "anchors": anchors,
        "method": "Kung Hankel-SVD poles + least-squares amplitudes, real modal blocks per pair",
    }
    ss = StateSpace(
        n_dof=kernel.n_dof,
        mode_pair=fit.mode_pair,
        mode_params=fit.mode_params,
        stats=fit.stats,
        fitted_pairs=fit.fitted_pairs,
        dropped=fit.dropped,
        settings=settings,
        dof_names=kernel.dof_names,
    )
    _REALISATIONS[ss] = fit
    return ss
