"""One state-space realisation of the whole radiation kernel matrix, with shared poles.

    x' = A x + B v,    mu = C x    ~    mu(t) = int_0^t K(t - s) v(s) ds,

with A in real modal form (1x1 blocks [s], 2x2 blocks [[sigma, w], [-w, sigma]]) and B (r, n),
C (n, r) dense: every DOF pair shares the hull's radiation modes, so the order follows the
physics, not the number of pairs. Method (``fost_core::statespace::shared``): eigensystem
realisation of the block Hankel matrix of K(t) (ERA, Juang & Pappa 1985), stabilised and
refitted by least squares, then balanced truncation (Moore 1981, square-root method) to the
smallest order that meets the tolerances: on K(t), on B(w) where frequency data are given, and,
with the body's matrices, on the relative change of the body's response
max_w ||W Z(w)^-1 i w dK^(w) W^-1|| (Z: the body's impedance, W = diag(sqrt(M_ii))), which is
strict where the body responds (its natural frequencies, the wave band) and lenient elsewhere.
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
from .errors import InputError

__all__ = ["SharedStateSpace"]

# the fit's statistics, each a field of SharedStateSpace and a getter of fost._core.SharedFit
_STATS = (
    "k_error",
    "b_error",
    "a_error",
    "motion_error",
    "min_damping",
    "converged",
    "reflected",
    "era_order",
)
# how the poles were found, as a report names it
_POLE_METHODS = {"era": "ERA", "vector_fit": "vector fitting"}
# the core realisation of each SharedStateSpace, kept beside it (not in it, so that pickles and
# fingerprints see arrays): made from the fields on first use, or the fit itself
_REALISATIONS: weakref.WeakKeyDictionary[SharedStateSpace, _core.SharedFit] = (
    weakref.WeakKeyDictionary()
)


@dataclass(frozen=True, eq=False)
class SharedStateSpace:
    """A shared-pole (MIMO) realisation of a radiation kernel (see the module docs).

    Attributes
    ----------
    n_dof
        Number of DOFs n.
    pole_table
        (m, 2) [sigma, w]: a real pole sigma (w = 0) or the pair sigma +- i w (w > 0).
    b, c
        Input (r, n) and output (n, r) matrices.
    hankel_sv
        Singular values of the block Hankel matrix relative to the largest.
    k_error
        max |K_fit - K|_ij / sqrt(max|K_ii| max|K_jj|).
    b_error, a_error
        The same for B(w) and A(w) - A_inf (NaN without frequency data).
    motion_error
        The motion-weighted error (NaN without the body's matrices).
    min_damping
        The smallest eigenvalue of the fit's damping relative to the largest of the data
        (>= -1e-3: passive).
    converged
        Whether all tolerances were met.
    reflected
        Reflected (right-half-plane) poles.
    era_order
        The order before balanced truncation (ERA's, or the vector fit's).
    pole_method
        How the poles were found: ``"era"`` (eigensystem realisation of K(t)) or
        ``"vector_fit"`` (vector fitting of its transform, where ERA met no tolerance).
    settings, dof_names
        The options used and the DOF names.

    """

    n_dof: int
    pole_table: NDArray[np.float64]
    b: NDArray[np.float64]
    c: NDArray[np.float64]
    hankel_sv: NDArray[np.float64]
    k_error: float
    b_error: float
    a_error: float
    motion_error: float
    min_damping: float
    converged: bool
    reflected: int
    era_order: int
    pole_method: str = "era"
    settings: dict[str, Any] = field(default_factory=dict)
    dof_names: tuple[str, ...] = ()

    @classmethod
    def _of(
        cls, fit: _core.SharedFit, settings: dict[str, Any], dof_names: tuple[str, ...]
    ) -> SharedStateSpace:
        """Return the realisation of the core's fit ``fit`` (which it keeps)."""
        ss = cls(
            n_dof=fit.n,
            pole_table=fit.pole_table,
            b=fit.b,
            c=fit.c,
            hankel_sv=fit.hankel_sv,
            k_error=fit.k_error,
            b_error=fit.b_error,
            a_error=fit.a_error,
            motion_error=fit.motion_error,
            min_damping=fit.min_damping,
            converged=fit.converged,
            reflected=fit.reflected,
            era_order=fit.era_order,
            pole_method=fit.method,
            settings=settings,
            dof_names=dof_names,
        )
        _REALISATIONS[ss] = fit
        return ss

    def _realisation(self) -> _core.SharedFit:
        """Return the core's realisation of the fields, made once (kept beside the fit)."""
        fit = _REALISATIONS.get(self)
        if fit is None:
            fit = _REALISATIONS[self] = _core.SharedFit(
                np.ascontiguousarray(self.pole_table, dtype=float),
                np.ascontiguousarray(self.b, dtype=float),
                np.ascontiguousarray(self.c, dtype=float),
                **{name: getattr(self, name) for name in _STATS},
                method="vector_fit" if self.pole_method == "vector_fit" else "era",
                hankel_sv=[float(x) for x in self.hankel_sv],
            )
        return fit

    @property
    def a(self) -> NDArray[np.float64]:
        """State matrix A (r, r), block diagonal (real modal form)."""
        return self._realisation().assemble()[0]

    @property
    def d(self) -> NDArray[np.float64]:
        """Feed-through D (n, n) = 0 (the kernel has no impulsive part)."""
        return np.zeros((self.n_dof, self.n_dof))

    @property
    def order(self) -> int:
        """Total number of states."""
        return int(self.b.shape[0])

    @property
    def poles(self) -> NDArray[np.complex128]:
        """All eigenvalues of A (complex pairs listed once each sign)."""
        s, w = self.pole_table[:, 0], self.pole_table[:, 1]
        pos = s + 1j * w
        return np.concatenate([pos, np.conj(pos[w > 0])])

    def stat(self, name: str) -> float:
        """One statistic of the fit by name (``"k_error"``, ``"motion_error"``, ...)."""
        if name not in _STATS:
            raise InputError(f"name: one of {_STATS}, got {name!r}")
        return float(getattr(self, name))

    @property
    def stable(self) -> bool:
        """All eigenvalues of A in the open left half-plane."""
        return bool(self.pole_table.size == 0 or (self.pole_table[:, 0] < 0).all())

    @property
    def passive(self) -> bool:
        """Damping of the fit positive semi-definite (>= -1e-3 of the largest) on a dense grid."""
        m = self.min_damping
        return bool(np.isnan(m) or m >= -1e-3)

    def impulse(self, t: ArrayLike) -> NDArray[np.float64]:
        """Fitted kernel K_fit(t) = C e^{A t} B, (n_t, n, n)."""
        tt = v.real_array(t, "t", (None,))
        return self._realisation().impulse(tt)

    def frequency_response(self, omega: ArrayLike) -> NDArray[np.complex128]:
        """K_fit^(w) = C (i w I - A)^{-1} B, (n_w, n, n): Re = B(w), Im = w (A(w) - A_inf)."""
        w = v.real_array(omega, "omega", (None,))
        return self._realisation().frequency_response(w)

    def report(self) -> str:
        """Return a summary of the order and the errors."""
        names = ("K(t)", "B(w)", "A(w)", "motion")
        vals = [self.k_error, self.b_error, self.a_error, self.motion_error]
        errs = ", ".join(
            f"{n} {x:.2e}" for n, x in zip(names, vals, strict=True) if not np.isnan(x)
        )
        return (
            f"shared-pole realisation: {self.order} states ({self.era_order} from "
            f"{_POLE_METHODS.get(self.pole_method, self.pole_method)} before balanced "
            f"truncation), errors {errs}, "
            f"{'passive' if self.passive else 'NOT passive'}"
            + ("" if self.converged else " (tolerances not met)")
        )

    def save(self, path: str | Path) -> None:
        """Write to a ``.npz`` file (the realisation exactly, each statistic by name)."""
        arrays: dict[str, Any] = {
            "kind": np.array("shared"),
            "n_dof": self.n_dof,
            "pole_table": self.pole_table,
            "b": self.b,
            "c": self.c,
            "hankel_sv": self.hankel_sv,
            "settings": np.array(repr(self.settings)),
            "dof_names": np.array(self.dof_names, dtype=str),
        }
        arrays.update({name: np.array(getattr(self, name)) for name in _STATS})
        arrays["pole_method"] = np.array(self.pole_method)
        np.savez(Path(path), **arrays)

    @classmethod
    def load(cls, path: str | Path) -> SharedStateSpace:
        """Read a file written by :meth:`save`."""
        import ast

        with np.load(Path(path), allow_pickle=False) as z:
            if "stats" in z:  # a file written before the statistics were stored by name
                stats = dict(zip(_STATS, (x.item() for x in z["stats"]), strict=True))
            else:
                stats = {name: z[name].item() for name in _STATS}
            return cls(
                n_dof=int(z["n_dof"]),
                pole_table=z["pole_table"],
                b=z["b"],
                c=z["c"],
                hankel_sv=z["hankel_sv"],
                k_error=float(stats["k_error"]),
                b_error=float(stats["b_error"]),
                a_error=float(stats["a_error"]),
                motion_error=float(stats["motion_error"]),
                min_damping=float(stats["min_damping"]),
                converged=bool(stats["converged"]),
                reflected=int(stats["reflected"]),
                era_order=int(stats["era_order"]),
                pole_method=str(z["pole_method"]) if "pole_method" in z else "era",
                settings=ast.literal_eval(str(z["settings"])),
                dof_names=tuple(str(s) for s in z["dof_names"]),
            )

    def __repr__(self) -> str:
        return (
            f"SharedStateSpace({self.n_dof} DOF, {self.order} states, stable={self.stable}, "
            f"passive={self.passive}, converged={self.converged})"
        )


def fit_shared(
    t: NDArray[np.float64],
    values: NDArray[np.float64],
    *,
    freq: dict[str, Any],
    body_matrices: tuple[NDArray[np.float64], ...] | None,
    motion_tol: float,
    tol: float,
    freq_tol: float,
    max_order: int,
    drop_tol: float,
    hankel_samples: int,
    exclude: list[int],
) -> _core.SharedFit:
    """Call the Rust fit (arguments checked by :func:`fost.fit_state_space`)."""
    body: dict[str, Any] = {}
    if body_matrices is not None:
        mm, dd, kk = (np.ascontiguousarray(np.asarray(x, dtype=float)) for x in body_matrices)
        body = {"mass": mm, "linear_damping": dd, "stiffness": kk}
    return _core.fit_state_space_shared(
        t,
        values,
        tol=float(tol),
        freq_tol=float(freq_tol),
        max_order=int(max_order),
        drop_tol=float(drop_tol),
        hankel_samples=int(hankel_samples),
        exclude=exclude,
        motion_tol=float(motion_tol),
        **freq,
        **body,
    )
