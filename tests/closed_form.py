"""Closed-form test systems: kernels that are sums of damped cosines, with exact A(w), B(w),
A_inf and an exact state-space realisation (used by the simulator tests)."""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

import fost


@dataclass
class Term:
    """K_ij(t) += p e^{-beta t} cos(gamma t) + q e^{-beta t} sin(gamma t)."""

    i: int
    j: int
    p: float
    q: float
    beta: float
    gamma: float

    def kernel(self, t):
        return np.exp(-self.beta * t) * (
            self.p * np.cos(self.gamma * t) + self.q * np.sin(self.gamma * t)
        )

    def transform(self, w):
        """int_0^inf K(t) e^{-i w t} dt = B(w) + i w (A(w) - A_inf)."""
        lm = 1 / (self.beta + 1j * (w - self.gamma))
        lp = 1 / (self.beta + 1j * (w + self.gamma))
        return self.p * 0.5 * (lm + lp) + self.q * (lm - lp) / 2j


def coefficients(terms, n, omega, ainf):
    kh = np.zeros((omega.size, n, n), complex)
    for tm in terms:
        kh[:, tm.i, tm.j] += tm.transform(omega)
    b = kh.real
    a = ainf[None] + kh.imag / omega[:, None, None]
    return a, b


def kernel(terms, n, t):
    vals = np.zeros((t.size, n, n))
    for tm in terms:
        vals[:, tm.i, tm.j] += tm.kernel(t)
    return SimpleNamespace(t=t, values=vals)


def sampled_kernel(t, values):
    """A fost.Kernel of samples (n_t, n, n) on ``t``, exact (no error, no tail, every pair
    active): what ``fost.fit_state_space`` fits."""
    n = values.shape[1]
    z = np.zeros((n, n))
    return fost.Kernel(
        t=t,
        values=values,
        settings={},
        error=z,
        tail=z,
        tail_exponent=z,
        active=np.ones((n, n), bool),
    )


def state_space(terms, n):
    """Exact realisation: per term, z = (Re w, Im w), w' = (-beta + i gamma) w + v_j,
    mu_i += p Re w + q Im w."""
    nz = 2 * len(terms)
    a = np.zeros((nz, nz))
    b = np.zeros((nz, n))
    c = np.zeros((n, nz))
    for k, tm in enumerate(terms):
        r = slice(2 * k, 2 * k + 2)
        a[r, r] = [[-tm.beta, -tm.gamma], [tm.gamma, -tm.beta]]
        b[2 * k, tm.j] = 1.0
        c[tm.i, 2 * k] = tm.p
        c[tm.i, 2 * k + 1] = tm.q
    return SimpleNamespace(a=a, b=b, c=c, d=np.zeros((n, n)))


def hull6(omega=None, *, coupled=True):
    """A 6-DOF hull with surge-pitch and sway-roll coupled closed-form kernels."""
    n = 6
    omega = np.linspace(0.05, 4.0, 400) if omega is None else omega
    mass = np.diag([1e6, 1e6, 1e6, 4e8, 4e8, 6e8])
    ainf = np.diag([3e5, 3e5, 8e5, 1e8, 1e8, 1e7])
    diag = [
        (0, 2e5, 0.35, 0.9),
        (1, 2e5, 0.35, 0.9),
        (2, 6e5, 0.5, 1.2),
        (3, 3e7, 0.4, 1.0),
        (4, 3e7, 0.4, 1.0),
        (5, 1e6, 0.5, 1.0),
    ]
    terms = [Term(i, i, p, 0.0, b, g) for i, p, b, g in diag]
    if coupled:
        eps = 0.3
        for i, j in ((0, 4), (1, 3)):
            p = eps * np.sqrt(diag[i][1] * diag[j][1])
            terms += [Term(i, j, p, 0.0, 0.35, 0.9), Term(j, i, p, 0.0, 0.35, 0.9)]
            ainf[i, j] = ainf[j, i] = 0.2 * np.sqrt(ainf[i, i] * ainf[j, j])
    a, b = coefficients(terms, n, omega, ainf)
    # Smooth excitation per unit amplitude, complex (WAMIT convention).
    x = np.zeros((omega.size, 1, n), complex)
    amp = [2e5, 0.0, 3e6, 0.0, 4e7, 0.0]
    for i in range(n):
        x[:, 0, i] = amp[i] * np.exp(-0.3 * omega) * np.exp(-1j * (0.4 * omega + 0.1 * i))
    c = np.diag([0.0, 0.0, 4e6, 6e8, 6e8, 0.0])
    hd = fost.HydroData(
        omega=omega,
        added_mass=a,
        damping=b,
        excitation=x,
        added_mass_inf=ainf,
        hydrostatics=c,
        mass=mass,
    )
    return hd, terms


def one_dof_hydro(omega=None):
    """Heave-only closed-form system (n = 1)."""
    omega = np.linspace(0.05, 4.0, 400) if omega is None else omega
    terms = [Term(0, 0, 6e5, 1e5, 0.5, 1.2)]
    ainf = np.array([[8e5]])
    a, b = coefficients(terms, 1, omega, ainf)
    x = (3e6 * np.exp(-0.3 * omega) * np.exp(-0.4j * omega))[:, None, None]
    hd = fost.HydroData(
        omega=omega,
        added_mass=a,
        damping=b,
        excitation=x,
        added_mass_inf=ainf,
        hydrostatics=[[4e6]],
        mass=[[1e6]],
        dof_names=["heave"],
    )
    return hd, terms


def coupling_transform(angle=0.45, axis=(1.0, 2.0, 3.0), offset=(3.0, -2.0, 5.0)):
    """T (6, 6) with x_old = T x_new: the hull's DOFs about axes rotated by ``angle`` (rad) about
    ``axis`` and a reference point moved by ``offset`` (m). Congruence with T (X_new = T^T X T)
    turns a hull with few coupled pairs into the same physical hull with all 36 pairs coupled."""
    ax = np.asarray(axis, float) / np.linalg.norm(axis)
    kx = np.array([[0, -ax[2], ax[1]], [ax[2], 0, -ax[0]], [-ax[1], ax[0], 0]])
    rot = np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx  # Rodrigues
    r = np.asarray(offset, float)
    skew = np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
    shift = np.block([[np.eye(3), -skew], [np.zeros((3, 3)), np.eye(3)]])
    return np.block([[rot, np.zeros((3, 3))], [np.zeros((3, 3)), rot]]) @ shift


def hull6_full(omega=None):
    """:func:`hull6` seen through :func:`coupling_transform`: every one of the 36 kernel pairs
    non-zero (as for a ship in oblique seas or an asymmetric hull), still with exact A(w), B(w),
    A_inf and closed-form kernel terms. Returns (hd, terms, T)."""
    hd0, terms0 = hull6(omega)
    t = coupling_transform()
    n = 6
    merged: dict[tuple[int, int, float, float], list[float]] = {}
    for tm in terms0:
        for a in range(n):
            for b in range(n):
                w = t[tm.i, a] * t[tm.j, b]
                key = (a, b, tm.beta, tm.gamma)
                pq = merged.setdefault(key, [0.0, 0.0])
                pq[0] += w * tm.p
                pq[1] += w * tm.q
    terms = [
        Term(a, b, p, q, beta, gamma)
        for (a, b, beta, gamma), (p, q) in merged.items()
        if abs(p) + abs(q) > 0
    ]
    cong = lambda m: np.einsum("ia,...ij,jb->...ab", t, m, t)  # noqa: E731
    hd = fost.HydroData(
        omega=hd0.omega,
        added_mass=cong(hd0.added_mass),
        damping=cong(hd0.damping),
        excitation=hd0.excitation @ t,
        added_mass_inf=cong(hd0.added_mass_inf),
        hydrostatics=cong(hd0.hydrostatics),
        mass=cong(hd0.mass),
    )
    return hd, terms, t
