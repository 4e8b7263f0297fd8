"""Ready-made structures: the FOST of the seed thesis (geometry, mass properties, bodies)."""

from __future__ import annotations

from .fost_geometry import (
    THESIS_VALUES,
    FostGeometry,
    FostMassProperties,
    PartMass,
    fost_mass_properties,
)

__all__ = [
    "THESIS_VALUES",
    "FostGeometry",
    "FostMassProperties",
    "PartMass",
    "fost_mass_properties",
]
