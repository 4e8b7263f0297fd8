"""Type stubs of the compiled Rust extension ``fost._core`` (conversion layer only)."""

import numpy as np
from numpy.typing import NDArray

__version__: str

# --- rao -----------------------------------------------------------------------------------
def rao(
    omega: NDArray[np.float64],
    mass: NDArray[np.float64],
    added_mass: NDArray[np.float64],
    damping: NDArray[np.float64],
    linear_damping: NDArray[np.float64],
    stiffness: NDArray[np.float64],
    excitation: NDArray[np.complex128],
) -> NDArray[np.complex128]: ...


# (end)

# --- kernel ----------------------------------------------------------------------------------

# (end)

# --- waves -----------------------------------------------------------------------------------

# (end)

# --- cummins ---------------------------------------------------------------------------------

# (end)

# --- slosh -----------------------------------------------------------------------------------

# (end)

# --- stats -----------------------------------------------------------------------------------

# (end)
