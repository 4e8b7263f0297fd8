"""Methods of the data objects that a file format implements, registered by the format's module.

``HydroData.to_netcdf`` and its kin, ``Kernel.to_netcdf``, ``StateSpace.to_netcdf`` and
``StateSpace.to_hydrodyn`` (with their ``from_`` readers) are implemented by the readers and
writers in :mod:`fost.io`, which import the data objects; so that the data objects
import no file format (the flow runs one way: formats know the data, not the reverse), each
such method calls the function its format module registered here on import. ``import fost``
imports :mod:`fost.io`, so every one is registered before a user can call it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

__all__ = ["implementation", "register"]

_REGISTERED: dict[str, Callable[..., Any]] = {}


def register(method: str, function: Callable[..., Any]) -> None:
    """Register ``function`` as the implementation of ``method`` (``"HydroData.to_netcdf"``)."""
    _REGISTERED[method] = function


def implementation(method: str) -> Callable[..., Any]:
    """Return the function registered for ``method``."""
    try:
        return _REGISTERED[method]
    except KeyError:
        raise RuntimeError(
            f"{method} is implemented in fost.io, which is not imported (import fost.io)"
        ) from None
