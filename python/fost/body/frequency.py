"""The frequency domain of a body: RAOs, excitation and mean drift tables at a heading."""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from .. import _validate as v
from .._interp import interp_omega
from ..errors import InputError
from .assembly import BodyAssembly

__all__ = ["BodyFrequencyDomain"]


class BodyFrequencyDomain(BodyAssembly):
    """The frequency-domain response of a :class:`~fost.body.Body` (RAO, excitation, drift)."""

    # ------------------------------------------------------------------ frequency domain
    def rao(
        self,
        omega: ArrayLike | None = None,
        heading: float = 0.0,
        *,
        mean_offset: ArrayLike | None = None,
    ) -> NDArray[np.complex128]:
        """Frequency-domain RAO (n_omega, n) with moorings, linear damping and tanks.

        Solves ``[-w^2 (M + A(w) + a_tank(w)) + i w (B(w) + D1) + C + K_moor + C_tank] x = X``
        (thesis eq. 2.40; Faltinsen 1990 eq. 2.88), with ``K_moor`` the exact linearisation of
        the mooring lines (springs and catenaries: :meth:`mooring_stiffness_at`) about the
        reference position, or about ``mean_offset`` when given (e.g. the drift-displaced
        mean position, :meth:`mean_offset`), plus any mooring matrices, and ``D1`` the
        linear damping including ``damping_ratio``. Quadratic damping is not included.

        Parameters
        ----------
        omega
            Frequencies in rad/s (within the data's range, any order); the data's own by
            default.
        heading
            Wave heading in radians (interpolated between the data's headings).
        mean_offset
            Displacement (n,) (m, rad) about which the mooring lines are linearised; the
            reference position by default.

        Returns
        -------
        numpy.ndarray
            Complex motion per unit wave amplitude (m/m, rad/m), ``x(t) = Re[RAO a e^{iwt}]``.

        """
        hd = self.hydro
        if hd.excitation is None:
            raise InputError("excitation: the HydroData has no excitation force; RAOs need one")
        if omega is not None:
            w_in = v.real_array(np.atleast_1d(omega), "omega", (None,))
            order = np.argsort(w_in)
            if np.unique(w_in).size == w_in.size and (np.diff(w_in) < 0).any():
                out = np.empty((w_in.size, self.n), complex)
                out[order] = self.rao(w_in[order], heading, mean_offset=mean_offset)
                return out
        if omega is None:
            w = hd.omega
            a, b = hd.added_mass, hd.damping
        else:
            w = v.frequencies(np.atleast_1d(omega), "omega")
            if w[0] < hd.omega[0] or w[-1] > hd.omega[-1]:
                raise InputError(
                    f"omega: {w[0]:.4g}..{w[-1]:.4g} rad/s leaves the data's range "
                    f"{hd.omega[0]:.4g}..{hd.omega[-1]:.4g} rad/s"
                )
            a, b = interp_omega(w, hd.omega, hd.added_mass), interp_omega(w, hd.omega, hd.damping)
        x = self.excitation_at(w, heading)
        at = self._tank_added_mass(w)
        # A complex tank added mass: w^2 (a_r + i a_i) x = w^2 a_r x - i w (-w a_i) x.
        a = a + at.real
        b = b - w[:, None, None] * at.imag
        c = self.total_stiffness + self._tank_restoring()
        if mean_offset is not None:
            c = c - self.line_stiffness + self.mooring_stiffness_at(mean_offset)
        d = self.linear_damping + self.connector_linearisation[1]
        return _core.rao(
            np.ascontiguousarray(w),
            self.mass,
            np.ascontiguousarray(a),
            np.ascontiguousarray(b),
            d,
            np.ascontiguousarray(c),
            np.ascontiguousarray(x),
        )

    def excitation_table(self, heading: float) -> NDArray[np.complex128]:
        """Excitation X(w) (n_w, n) at ``heading`` (rad), linear between the data's headings."""
        hd = self.hydro
        if hd.excitation is None or hd.headings is None:
            raise InputError("excitation: the HydroData has no excitation force")
        return _heading_interp(hd.headings, hd.excitation, heading, "excitation")

    def drift_source(self) -> str | None:
        """Where :meth:`drift_table` takes the drift from: ``"own"``, ``"file"`` or None."""
        from ..far_field import has_kochin

        if self.drift == "own" or (self.drift == "auto" and has_kochin(self.hydro)):
            return "own"
        return "file" if self.hydro.drift is not None else None

    def differences_from_bem(self) -> list[str]:
        """List what makes this body's motions differ from those of its data's BEM run.

        The data's ``drift`` (near- or far-field, from the code that wrote it) assumes the
        motions of a free hull with the data's mass and hydrostatics; each item names one thing
        this body adds (empty when it adds none, or when the data give no mass to compare).
        """
        hd = self.hydro
        out = []
        if self.tanks:
            out.append(f"{len(self.tanks)} tank(s)")
        if self.mooring_lines or self.mooring_matrix.any() or self.extra_stiffness.any():
            out.append("moorings or extra stiffness")
        if self.connectors:
            out.append("connectors")
        if self.linear_damping.any():
            out.append("linear or ratio damping")
        if hd.mass is not None and not np.allclose(self.mass, hd.mass, rtol=1e-6, atol=0):
            out.append("a mass matrix other than the data's")
        if hd.hydrostatics is not None and not np.allclose(
            self.hydrostatics, hd.hydrostatics, rtol=1e-6, atol=0
        ):
            out.append("hydrostatics other than the data's")
        return out

    def drift_table(self, heading: float) -> NDArray[np.float64] | None:
        """Mean drift force per amplitude squared (n_w, n) at ``heading`` on ``hydro.omega``.

        From :meth:`drift_source`: the body's own far-field drift (surge, sway and yaw columns,
        equal to :func:`fost.drift_coefficients`; heave, roll and pitch 0, the far field gives
        none), computed once per heading; or the data's ``drift`` (linear between headings);
        None when neither exists. A regular wave of amplitude A gives the mean load ``A^2 D``.
        """
        hd = self.hydro
        source = self.drift_source()
        if source == "own":
            key = round(float(heading), 12)
            if key not in self._drift_cache:
                from ..far_field import FAR_FIELD_DOFS, far_field_drift_table

                table = np.zeros((hd.omega.size, self.n))
                table[:, list(FAR_FIELD_DOFS)] = far_field_drift_table(self, heading)
                self._drift_cache[key] = table
            return self._drift_cache[key].copy()
        if source is None or hd.headings is None or hd.drift is None:
            return None
        if self.drift == "auto" and not self._drift_warned:
            diff = self.differences_from_bem()
            if diff:
                self._drift_warned = True
                warnings.warn(
                    "drift: the data hold no Kochin functions, so the mean drift is the file's, "
                    "which assumes the motions of the BEM run that wrote it; this body adds "
                    + ", ".join(diff)
                    + ". Regenerate the data with Kochin functions for the "
                    "body's own drift, or pass drift='file' to accept the file's",
                    stacklevel=2,
                )
        return _heading_interp(hd.headings, hd.drift, heading, "drift").real

    def excitation_at(self, w: NDArray[np.float64], heading: float) -> NDArray[np.complex128]:
        """Excitation (n_w', n) interpolated to frequencies ``w`` (zero above the data)."""
        x = self.excitation_table(heading)
        return _core.interpolate_transfer(
            self.hydro.omega, np.ascontiguousarray(x), np.ascontiguousarray(w, dtype=float)
        )


def _heading_interp(
    headings: NDArray[np.float64], table: NDArray[Any], heading: float, field: str
) -> NDArray[np.complex128]:
    """Linear interpolation of table (n_w, n_h, n) in heading (periodic over 2 pi)."""
    heading = v.angle(heading, "heading")
    h = np.asarray(headings, dtype=float)
    d = np.angle(np.exp(1j * (h - heading)))
    k = int(np.argmin(np.abs(d)))
    if abs(d[k]) < 1e-9 or h.size == 1:
        if abs(d[k]) > 1e-6:
            raise InputError(
                f"heading: {heading} rad is not covered by the {field} data "
                f"(headings {np.round(h, 6).tolist()} rad)"
            )
        return np.asarray(table[:, k, :], dtype=complex)
    order = np.argsort(h)
    hs = h[order]
    x = (heading - hs[0]) % (2 * np.pi) + hs[0]
    j = int(np.searchsorted(hs, x))
    if j == 0 or j == hs.size:
        raise InputError(
            f"heading: {heading} rad lies outside the {field} data's headings "
            f"{np.round(hs, 6).tolist()} rad"
        )
    f = (x - hs[j - 1]) / (hs[j] - hs[j - 1])
    return np.asarray(
        table[:, order[j - 1], :] * (1 - f) + table[:, order[j], :] * f, dtype=complex
    )
