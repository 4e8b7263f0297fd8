"""Plots (matplotlib) of coefficients, kernels, fits, time histories and RAOs.

Every function takes an optional ``ax`` (or ``fig``) and returns the matplotlib objects it drew
on, so that scripts and the demo report can compose them.
"""

from __future__ import annotations

# --- kernels (issue 3) ---
# (end kernels)
# --- simulator (issue 4) ---
from .simulation import (  # noqa: F401
    plot_decay,
    plot_rao_comparison,
    plot_response_spectrum,
    plot_time_history,
)

# (end simulator)

# --- sloshing (issue 5) ---
# (end sloshing)

# --- study (issue 6) ---
# (end study)
