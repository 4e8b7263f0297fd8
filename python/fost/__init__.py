"""fost: time-domain motion of floating structures carrying sloshing internal liquid.

A Rust core (``fost._core``) does the numerics; this package reads coefficient files, validates
input, and wraps the core in typed classes. See ``docs/conventions.md`` for units, DOF order and
the phase convention (WAMIT's ``exp(+i w t)``).
"""

from __future__ import annotations

from ._core import __version__
from .errors import (
    FostError,
    InputError,
    NumericalError,
    OutOfMemoryError,
    ParseError,
    SingularSystemError,
    ValidityWarning,
)
from .hydro import DOF_NAMES, HydroData
from .rao import rao

# --- foundation: readers, writers ------------------------------------------
# isort: split
from .io import (
    PrintedRAO,
    load,
    read_any,
    read_aqwa,
    read_aqwa_rao,
    read_capytaine,
    read_wamit,
    read_wamit_rao,
    write_wamit,
)

# --- kernels -----------------------------------------------------------------
# isort: split
from .internal import InternalKernel, heave_correction, internal_retardation
from .kernel import (
    Kernel,
    KernelCheck,
    estimate_added_mass_inf,
    kramers_kronig,
    retardation,
)
from .statespace import PairBlock, StateSpace, fit_state_space
from .statespace_shared import SharedStateSpace

# --- simulator ---------------------------------------------------------------
# isort: split
from .body import Body, KernelLike, StateSpaceLike, TankLike
from .mooring import Connector, ConstantForce, MooringLine, MooringStiffness
from .postpro import DecayAnalysis, TimeDomainRAO, decay_test, rao_time_domain
from .result import Result
from .rigid import MassProperties, gravity_corrected_hydrostatics
from .simulate import simulate
from .waves import (
    ElevationRecord,
    Jonswap,
    PiersonMoskowitz,
    Realisation,
    RegularWave,
    WaveSpectrum,
)

# --- interoperability: BEMIO, Nemoh, HydroDyn, Wadam ---------------------------------
# isort: split
from .forced import excitation_force, radiation_force
from .io import (
    ExcitationStateSpace,
    read_bemio,
    read_hydrodyn_ss,
    read_nemoh,
    read_wadam,
    read_wadam_rao,
    write_bemio,
    write_hydrodyn_ss,
)

# --- sloshing ----------------------------------------------------------------
# isort: split
from .tanks import CylindricalTank, FrozenTank, RectangularTank, SloshModes, TabulatedTank

# --- ensembles, extremes and sweeps ----------------------------------------------------
# isort: split
from .ensemble import simulate_many, with_seed
from .extremes import (
    GumbelFit,
    RayleighMaximum,
    extreme_values,
    fit_gumbel,
    rayleigh_maximum,
    spectral_moments,
)
from .sweep import SeaStates, read_sea_states, sweep

# --- mooring lines ---------------------------------------------------------------------
# isort: split
from .catenary import CatenaryLine, LineSolution
from .line_types import LINE_MATERIALS, LineType, line_type
from .moordyn import MoorDyn

# isort: split
from .far_field import drift_coefficients

__all__ = [
    "DOF_NAMES",
    "FostError",
    "HydroData",
    "InputError",
    "NumericalError",
    "OutOfMemoryError",
    "ParseError",
    "SingularSystemError",
    "ValidityWarning",
    "__version__",
    "rao",
    # foundation
    "PrintedRAO",
    "load",
    "read_any",
    "read_aqwa",
    "read_aqwa_rao",
    "read_capytaine",
    "read_wamit",
    "read_wamit_rao",
    "write_wamit",
    "ExcitationStateSpace",
    "read_bemio",
    "read_hydrodyn_ss",
    "read_nemoh",
    "read_wadam",
    "read_wadam_rao",
    "write_bemio",
    "write_hydrodyn_ss",
    "excitation_force",
    "radiation_force",
    # kernels
    "Kernel",
    "KernelCheck",
    "estimate_added_mass_inf",
    "kramers_kronig",
    "retardation",
    "PairBlock",
    "SharedStateSpace",
    "StateSpace",
    "fit_state_space",
    "InternalKernel",
    "heave_correction",
    "internal_retardation",
    # simulator
    "Body",
    "ConstantForce",
    "Connector",
    "DecayAnalysis",
    "ElevationRecord",
    "Jonswap",
    "KernelLike",
    "MassProperties",
    "MooringLine",
    "MooringStiffness",
    "PiersonMoskowitz",
    "Realisation",
    "RegularWave",
    "Result",
    "StateSpaceLike",
    "TankLike",
    "TimeDomainRAO",
    "WaveSpectrum",
    "decay_test",
    "drift_coefficients",
    "gravity_corrected_hydrostatics",
    "rao_time_domain",
    "simulate",
    # sloshing
    "CylindricalTank",
    "FrozenTank",
    "RectangularTank",
    "SloshModes",
    "TabulatedTank",
    # ensembles, extremes and sweeps
    "GumbelFit",
    "RayleighMaximum",
    "SeaStates",
    "extreme_values",
    "fit_gumbel",
    "rayleigh_maximum",
    "read_sea_states",
    "simulate_many",
    "spectral_moments",
    "sweep",
    "with_seed",
    # mooring lines
    "CatenaryLine",
    "MoorDyn",
    "LINE_MATERIALS",
    "LineSolution",
    "LineType",
    "line_type",
]
