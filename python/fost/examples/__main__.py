"""``python -m fost.examples [fill]``: the derived FOST loading beside the thesis's numbers."""

from __future__ import annotations

import sys

from .fost_geometry import THESIS_VALUES, fost_mass_properties


def main(argv: list[str]) -> int:
    """Print the mass properties of the FOST at the fill given (default 0.4)."""
    fill = float(argv[0]) if argv else 0.4
    p = fost_mass_properties(fill=fill)
    print(f"FOST at fill {fill:g} (assumptions: fost.examples.FostGeometry())")
    for key, value in p.summary().items():
        thesis = THESIS_VALUES.get(key)
        beside = f"   thesis {thesis:g}" if thesis is not None else ""
        print(f"  {key:26s} {value:14.6g}{beside}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
