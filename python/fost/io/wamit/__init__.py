"""WAMIT output: the ``.out`` listing and the numeric files ``.1 .2 .3 .4 .hst .mmx``.

SESAM HydroD runs that use WAMIT as their solver write the same files, so they are read here too.

Non-dimensionalisation (WAMIT User Manual v7, chapter 4, the definitions of the output
quantities), with L = ULEN, rho the water density, g gravity,
A the wave amplitude and ``nrot`` the number of rotational indices (modes 4-6 of each body)
of the entry:

- added mass ``A_ij = rho L^k Abar_ij``, damping ``B_ij = rho L^k w Bbar_ij``, ``k = 3 + nrot``
  (3 translation-translation, 4 translation-rotation, 5 rotation-rotation);
- exciting force ``X_i = rho g A L^m Xbar_i``, ``m = 2 + nrot`` (2 forces, 3 moments);
- hydrostatics ``C_ij = rho g L^m Cbar_ij``, ``m = 2 + nrot`` (2 heave, 3 heave-rotation,
  4 rotation-rotation);
- motion RAOs (``.4``) ``xi_i / A = Xibar_i / L^nrot``.

The numeric files have one row per (period, index) with the period in the first column
(IPEROUT = 1, the default; 2 = radian frequency, 3/4 = infinite/finite-depth wavenumber);
``PER = -1`` denotes the zero-frequency (infinite-period) limit and ``PER = 0`` the
infinite-frequency limit; these rows carry added mass only and go to
:attr:`HydroData.added_mass_zero` and :attr:`HydroData.added_mass_inf`. Complex values are in
WAMIT's phase convention ``Re[X e^{i w t}]``, which is fost's, so they are used as printed.

WAMIT never writes the water density into the numeric files; the ``.out`` of WAMIT v7.3 and
later prints it ("Water density:"). Where it is not printed, the ``rho`` argument is used
(default 1025 kg/m^3, sea water; WEC-Sim's BEMIO assumes 1000: pass ``rho=1000.0`` to compare).
"""

from __future__ import annotations

from .listing import is_wamit_out
from .numeric import NUMERIC_SUFFIXES, SECOND_ORDER_SUFFIXES
from .read import PrintedRAO, read_wamit, read_wamit_rao
from .write import write_wamit

__all__ = [
    "NUMERIC_SUFFIXES",
    "SECOND_ORDER_SUFFIXES",
    "PrintedRAO",
    "is_wamit_out",
    "read_wamit",
    "read_wamit_rao",
    "write_wamit",
]
